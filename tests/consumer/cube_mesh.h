/* A cube [-1,1]^3 with n x n cells on each side as index buffers (C99): closed, manifold, outward-facing,
 * vertices shared along the edges. 6 n^2 + 2 vertices, 12 n^2 triangles; side[f] in 0..5 tells which side of
 * the cube triangle f lies on (the six regions a crease-aware segmentation should find). Shared by the C API
 * test and the installed-package consumer, which has no access to the C++ shape generators' headers. */
#ifndef BASIN_TEST_CUBE_MESH_H
#define BASIN_TEST_CUBE_MESH_H

#include <stdint.h>
#include <stdlib.h>

typedef struct cube_mesh {
  double* positions; /* 3 per vertex */
  uint32_t* indices; /* 3 per triangle */
  int32_t* side;     /* 1 per triangle */
  size_t vertex_count, face_count;
} cube_mesh;

static void cube_mesh_free(cube_mesh* m) {
  free(m->positions);
  free(m->indices);
  free(m->side);
  m->positions = NULL;
  m->indices = NULL;
  m->side = NULL;
}

/* Returns 0 on success, -1 when out of memory or n < 1. */
static int cube_mesh_make(int n, cube_mesh* m) {
  const size_t g = (size_t)n + 1; /* lattice points along an edge */
  uint32_t* lattice;              /* lattice point -> vertex index, UINT32_MAX if not made yet */
  size_t i, nv = 0, nf = 0;
  int axis, sign, a, b;
  m->positions = NULL;
  m->indices = NULL;
  m->side = NULL;
  m->vertex_count = m->face_count = 0;
  if (n < 1) return -1;
  lattice = (uint32_t*)malloc(g * g * g * sizeof *lattice);
  m->positions = (double*)malloc((6 * (size_t)n * n + 2) * 3 * sizeof(double));
  m->indices = (uint32_t*)malloc(12 * (size_t)n * n * 3 * sizeof(uint32_t));
  m->side = (int32_t*)malloc(12 * (size_t)n * n * sizeof(int32_t));
  if (!lattice || !m->positions || !m->indices || !m->side) {
    free(lattice);
    cube_mesh_free(m);
    return -1;
  }
  for (i = 0; i < g * g * g; ++i) lattice[i] = UINT32_MAX;
  for (axis = 0; axis < 3; ++axis) {
    for (sign = 0; sign < 2; ++sign) {
      /* The side where coordinate `axis` is -1 (sign 0) or +1 (sign 1); u, v are the next axes in cyclic
       * order, so e_u x e_v = e_axis and (u, v) counter-clockwise faces +axis. */
      const int u = (axis + 1) % 3, w = (axis + 2) % 3;
      uint32_t corner[2][2];
      for (a = 0; a < n; ++a) {
        for (b = 0; b < n; ++b) {
          int da, db;
          for (da = 0; da < 2; ++da) {
            for (db = 0; db < 2; ++db) {
              size_t c[3], key;
              c[axis] = sign ? (size_t)n : 0;
              c[u] = (size_t)(a + da);
              c[w] = (size_t)(b + db);
              key = (c[0] * g + c[1]) * g + c[2];
              if (lattice[key] == UINT32_MAX) {
                int k;
                for (k = 0; k < 3; ++k) m->positions[3 * nv + k] = -1.0 + 2.0 * (double)c[k] / n;
                lattice[key] = (uint32_t)nv++;
              }
              corner[da][db] = lattice[key];
            }
          }
          {
            /* Quad p00 p10 p11 p01 counter-clockwise about +axis; reversed on the -axis side. */
            const uint32_t q[4] = {corner[0][0], corner[1][0], corner[1][1], corner[0][1]};
            const int order[2][6] = {{0, 3, 2, 0, 2, 1}, {0, 1, 2, 0, 2, 3}};
            int t;
            for (t = 0; t < 6; ++t) m->indices[3 * nf + t] = q[order[sign][t]];
            m->side[nf] = m->side[nf + 1] = axis * 2 + sign;
            nf += 2;
          }
        }
      }
    }
  }
  free(lattice);
  m->vertex_count = nv;
  m->face_count = nf;
  return 0;
}

#endif
