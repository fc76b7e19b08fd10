/* The C API (basin.h) tested from C: compiled as C99, linked against the shared libbasin_c. Each check prints
 * its line and what it expected when it fails; the exit status is the number of failed checks (capped). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "basin.h"
#include "consumer/cube_mesh.h"

static int failures = 0;

#define CHECK(cond, ...)                                                       \
  do {                                                                         \
    if (!(cond)) {                                                             \
      ++failures;                                                              \
      fprintf(stderr, "%s:%d: CHECK(%s) failed: ", __FILE__, __LINE__, #cond); \
      fprintf(stderr, __VA_ARGS__);                                            \
      fprintf(stderr, "\n");                                                   \
    }                                                                          \
  } while (0)

/* Tightly packed buffers as a basin_mesh. */
static basin_mesh mesh_of(const void* positions, basin_scalar type, size_t vertex_count, const uint32_t* indices,
                          size_t face_count) {
  basin_mesh m;
  memset(&m, 0, sizeof m);
  m.positions = positions;
  m.position_type = type;
  m.vertex_count = vertex_count;
  m.indices = indices;
  m.face_count = face_count;
  return m;
}

static basin_mesh view_of(const cube_mesh* c) {
  return mesh_of(c->positions, BASIN_FLOAT64, c->vertex_count, c->indices, c->face_count);
}

/* Distinct values among n labels (values in -1..max_label). */
static int distinct_labels(const int32_t* labels, size_t n, int max_label) {
  static unsigned char seen[4096];
  int count = 0;
  size_t i;
  memset(seen, 0, sizeof seen);
  for (i = 0; i < n; ++i) {
    const int32_t l = labels[i];
    if (l >= 0 && l <= max_label && l < 4096 && !seen[l]) {
      seen[l] = 1;
      ++count;
    }
  }
  return count;
}

/* Whether a point of the cube lies on one of its edges (two coordinates at +-1). */
static int on_cube_edge(const double* p) {
  return (fabs(fabs(p[0]) - 1) < 1e-12) + (fabs(fabs(p[1]) - 1) < 1e-12) + (fabs(fabs(p[2]) - 1) < 1e-12) >=
         2;
}

/* An allocator that counts what it is asked for, and can be told to fail from the k-th call on. */
typedef struct counting_allocator {
  size_t allocs, frees, live_bytes, fail_from;
  size_t sizes[64];
  void* pointers[64];
} counting_allocator;

static void* counting_alloc(size_t size, void* user) {
  counting_allocator* c = (counting_allocator*)user;
  void* p;
  if (c->fail_from != 0 && c->allocs + 1 >= c->fail_from) return NULL;
  p = malloc(size);
  if (p && c->allocs < 64) {
    c->sizes[c->allocs] = size;
    c->pointers[c->allocs] = p;
  }
  ++c->allocs;
  c->live_bytes += size;
  return p;
}

static void counting_free(void* p, void* user) {
  counting_allocator* c = (counting_allocator*)user;
  size_t i;
  for (i = 0; i < c->allocs && i < 64; ++i) {
    if (c->pointers[i] == p) {
      c->live_bytes -= c->sizes[i];
      c->pointers[i] = NULL;
      break;
    }
  }
  ++c->frees;
  free(p);
}

static int cancel_at_half(double fraction, void* user) {
  int* calls = (int*)user;
  ++*calls;
  return fraction < 0.5;
}

static void test_version(void) {
  CHECK(strcmp(basin_version(), BASIN_VERSION_STRING) == 0, "library %s, header %s", basin_version(),
        BASIN_VERSION_STRING);
  CHECK(basin_version_number() == BASIN_VERSION_NUMBER, "%u", (unsigned)basin_version_number());
  CHECK(strcmp(basin_status_string(BASIN_ERROR_INVALID_MESH), "invalid mesh") == 0, "%s",
        basin_status_string(BASIN_ERROR_INVALID_MESH));
}

static void test_segment_cube(void) {
  cube_mesh cube;
  basin_mesh mesh;
  basin_segment_options options;
  basin_segment_report report;
  int32_t* face_labels;
  int32_t* vertex_labels;
  int side, majority_of[6];
  size_t f, agree = 0;
  basin_status s;
  CHECK(cube_mesh_make(8, &cube) == 0, "cube");
  mesh = view_of(&cube);
  basin_segment_options_default(&options);
  CHECK(options.struct_size == sizeof options, "%zu", options.struct_size);
  CHECK(
      options.threshold == 0.03 && options.graph == BASIN_GRAPH_AUTO && options.height == BASIN_HEIGHT_AUTO,
      "defaults");

  face_labels = (int32_t*)malloc(cube.face_count * sizeof *face_labels);
  vertex_labels = (int32_t*)malloc(cube.vertex_count * sizeof *vertex_labels);
  s = basin_segment(&mesh, &options, BASIN_LABELS_PER_FACE, face_labels, &report);
  CHECK(s == BASIN_OK, "status %d: %s", (int)s, basin_last_error());
  CHECK(strcmp(basin_last_error(), "") == 0, "'%s' after success", basin_last_error());
  CHECK(report.region_count == 6, "%zu regions", report.region_count);
  CHECK(report.skipped_faces == 0 && report.unused_vertices == 0, "%zu %zu", report.skipped_faces,
        report.unused_vertices);
  CHECK(report.graph == BASIN_GRAPH_VERTEX, "graph %d", (int)report.graph);
  CHECK(distinct_labels(face_labels, cube.face_count, 5) == 6, "labels are not 0..5");
  /* Each side of the cube is one region, and the six regions are the six sides. */
  for (side = 0; side < 6; ++side) {
    int counts[6] = {0, 0, 0, 0, 0, 0}, k, best = 0;
    for (f = 0; f < cube.face_count; ++f) {
      if (cube.side[f] == side && face_labels[f] >= 0 && face_labels[f] < 6) ++counts[face_labels[f]];
    }
    for (k = 1; k < 6; ++k) best = counts[k] > counts[best] ? k : best;
    majority_of[side] = best;
  }
  /* A face with a vertex off the cube's edges carries its side's label. A face whose three vertices all lie
   * on creases (one at each corner of the cube where the diagonal runs into the corner) may take a
   * neighbour's: the lowest-height vertex rule cannot tell. */
  {
    size_t ambiguous = 0, wrong = 0;
    for (f = 0; f < cube.face_count; ++f) {
      int k, on_edges = 0;
      for (k = 0; k < 3; ++k) on_edges += on_cube_edge(cube.positions + 3 * cube.indices[3 * f + k]);
      if (face_labels[f] == majority_of[cube.side[f]]) {
        ++agree;
      } else if (on_edges == 3) {
        ++ambiguous;
      } else {
        ++wrong;
      }
    }
    CHECK(wrong == 0, "%zu faces off the creases carry another side's label", wrong);
    CHECK(ambiguous <= 8, "%zu corner faces carry another side's label", ambiguous);
    CHECK(agree + ambiguous == cube.face_count, "%zu of %zu", agree, cube.face_count);
  }
  CHECK(distinct_labels(majority_of, 6, 5) == 6, "two sides share a region");

  s = basin_segment(&mesh, NULL, BASIN_LABELS_PER_VERTEX, vertex_labels, &report);
  CHECK(s == BASIN_OK, "%s", basin_last_error());
  CHECK(distinct_labels(vertex_labels, cube.vertex_count, 5) == 6, "vertex labels");
  for (f = 0; f < cube.vertex_count; ++f) CHECK(vertex_labels[f] >= 0, "vertex %zu unlabelled", f);

  /* float32 positions interleaved with other attributes: the same regions. */
  {
    typedef struct vertex {
      float p[3];
      float uv[2];
    } vertex;
    vertex* vertices = (vertex*)malloc(cube.vertex_count * sizeof *vertices);
    int32_t* labels32 = (int32_t*)malloc(cube.face_count * sizeof *labels32);
    size_t v, same = 0;
    basin_mesh interleaved = mesh;
    for (v = 0; v < cube.vertex_count; ++v) {
      int k;
      for (k = 0; k < 3; ++k) vertices[v].p[k] = (float)cube.positions[3 * v + k];
      vertices[v].uv[0] = vertices[v].uv[1] = NAN; /* never read */
    }
    interleaved.positions = vertices;
    interleaved.position_type = BASIN_FLOAT32;
    interleaved.position_stride = sizeof(vertex);
    s = basin_segment(&interleaved, NULL, BASIN_LABELS_PER_FACE, labels32, &report);
    CHECK(s == BASIN_OK, "%s", basin_last_error());
    for (f = 0; f < cube.face_count; ++f) same += labels32[f] == face_labels[f];
    CHECK(same == cube.face_count, "%zu of %zu labels as with doubles", same, cube.face_count);
    free(vertices);
    free(labels32);
  }

  /* A degenerate face is skipped, labelled -1 and counted. */
  {
    uint32_t* indices = (uint32_t*)malloc((cube.face_count + 1) * 3 * sizeof *indices);
    int32_t* labels = (int32_t*)malloc((cube.face_count + 1) * sizeof *labels);
    basin_mesh with_degenerate = mesh;
    memcpy(indices, cube.indices, cube.face_count * 3 * sizeof *indices);
    indices[3 * cube.face_count] = indices[3 * cube.face_count + 1] = 0;
    indices[3 * cube.face_count + 2] = 1;
    with_degenerate.indices = indices;
    with_degenerate.face_count = cube.face_count + 1;
    s = basin_segment(&with_degenerate, NULL, BASIN_LABELS_PER_FACE, labels, &report);
    CHECK(s == BASIN_OK, "%s", basin_last_error());
    CHECK(report.skipped_faces == 1, "%zu skipped", report.skipped_faces);
    CHECK(labels[cube.face_count] == -1, "label %d", labels[cube.face_count]);
    CHECK(report.region_count == 6, "%zu regions", report.region_count);
    free(indices);
    free(labels);
  }
  free(face_labels);
  free(vertex_labels);
  cube_mesh_free(&cube);
}

static void test_decimate_cube(void) {
  cube_mesh cube;
  basin_mesh mesh;
  basin_decimate_options options;
  basin_decimate_result result;
  counting_allocator counter;
  basin_allocator allocator;
  int32_t* labels;
  size_t i;
  basin_status s;
  CHECK(cube_mesh_make(16, &cube) == 0, "cube");
  mesh = view_of(&cube);
  labels = (int32_t*)malloc(cube.face_count * sizeof *labels);
  CHECK(basin_segment(&mesh, NULL, BASIN_LABELS_PER_FACE, labels, NULL) == BASIN_OK, "%s",
        basin_last_error());

  basin_decimate_options_default(&options);
  CHECK(options.ratio == 0.5 && isinf(options.max_error) && options.keep_borders == 1 && options.remove_parts == 1,
        "defaults");
  options.ratio = 0.1;
  options.policy = BASIN_POLICY_PRESERVE;
  memset(&counter, 0, sizeof counter);
  allocator.alloc = counting_alloc;
  allocator.free = counting_free;
  allocator.user_data = &counter;
  s = basin_decimate(&mesh, labels, BASIN_LABELS_PER_FACE, &options, &allocator, &result);
  CHECK(s == BASIN_OK, "status %d: %s", (int)s, basin_last_error());
  CHECK(result.report.faces_before == cube.face_count, "%zu", result.report.faces_before);
  CHECK(result.report.target_faces == (cube.face_count + 9) / 10, "target %zu", result.report.target_faces);
  CHECK(result.report.stop == BASIN_STOP_TARGET_REACHED, "stop %d", (int)result.report.stop);
  CHECK(result.face_count <= result.report.target_faces && result.face_count == result.report.faces_after,
        "%zu faces", result.face_count);
  /* One piece: nothing to remove. */
  CHECK(result.report.parts_removed == 0 && result.report.part_faces_removed == 0, "%zu parts removed",
        result.report.parts_removed);
  CHECK(result.vertex_count == result.report.vertices_after && result.vertex_count < cube.vertex_count, "%zu",
        result.vertex_count);
  CHECK(result.position_type == BASIN_FLOAT64, "type");
  CHECK(result.report.seconds >= result.report.seconds_decimate && result.report.seconds_decimate > 0,
        "%g %g", result.report.seconds, result.report.seconds_decimate);
  /* The cube's sides are planes: the error of every collapse is zero but for rounding. */
  CHECK(result.report.max_error_relative < 1e-6, "max error %g", result.report.max_error_relative);
  /* Four buffers from the caller's allocator, sized for what they hold. */
  CHECK(counter.allocs == 4, "%zu allocations", counter.allocs);
  CHECK(counter.live_bytes == result.vertex_count * (3 * sizeof(double) + sizeof(uint32_t)) +
                                  result.face_count * (3 * sizeof(uint32_t) + sizeof(int32_t)),
        "%zu bytes live", counter.live_bytes);
  CHECK(result.labels != NULL && distinct_labels(result.labels, result.face_count, 5) == 6,
        "the six regions survive");
  for (i = 0; i < 3 * result.face_count; ++i) {
    CHECK(result.indices[i] < result.vertex_count, "index %u", result.indices[i]);
  }
  for (i = 0; i < result.vertex_count; ++i) {
    const double* p = (const double*)result.positions + 3 * i;
    const uint32_t src = result.source_vertex[i];
    CHECK(src < cube.vertex_count, "source %u", src);
    CHECK(fabs(p[0]) <= 1 + 1e-9 && fabs(p[1]) <= 1 + 1e-9 && fabs(p[2]) <= 1 + 1e-9,
          "vertex %zu off the cube", i);
  }
  basin_decimate_result_free(&result);
  CHECK(counter.frees == 4 && counter.live_bytes == 0, "%zu frees, %zu bytes live", counter.frees,
        counter.live_bytes);
  CHECK(result.positions == NULL && result.indices == NULL, "freed result keeps pointers");
  basin_decimate_result_free(&result); /* twice is harmless */

  /* A face count target, float32 in and out, malloc by default, no labels. */
  {
    float* positions = (float*)malloc(cube.vertex_count * 3 * sizeof(float));
    basin_mesh mesh32 = mesh;
    for (i = 0; i < 3 * cube.vertex_count; ++i) positions[i] = (float)cube.positions[i];
    mesh32.positions = positions;
    mesh32.position_type = BASIN_FLOAT32;
    basin_decimate_options_default(&options);
    options.target_faces = 100;
    s = basin_decimate(&mesh32, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
    CHECK(s == BASIN_OK, "%s", basin_last_error());
    CHECK(result.face_count <= 100 && result.report.target_faces == 100, "%zu faces", result.face_count);
    CHECK(result.position_type == BASIN_FLOAT32 && result.labels == NULL, "float out, no labels");
    basin_decimate_result_free(&result);
    free(positions);
  }

  /* The allocator fails on its third call: out of memory, nothing leaks, the result holds nothing. */
  memset(&counter, 0, sizeof counter);
  counter.fail_from = 3;
  basin_decimate_options_default(&options);
  options.ratio = 0.2;
  s = basin_decimate(&mesh, labels, BASIN_LABELS_PER_FACE, &options, &allocator, &result);
  CHECK(s == BASIN_ERROR_OUT_OF_MEMORY, "status %d", (int)s);
  CHECK(strstr(basin_last_error(), "allocator returned NULL") != NULL, "'%s'", basin_last_error());
  CHECK(counter.allocs == 2 && counter.frees == 2 && counter.live_bytes == 0, "%zu allocs, %zu frees",
        counter.allocs, counter.frees);
  CHECK(result.positions == NULL && result.indices == NULL && result.labels == NULL, "result not empty");

  /* Cancelled from the progress callback. */
  {
    int calls = 0;
    basin_decimate_options_default(&options);
    options.ratio = 0.05;
    options.progress = cancel_at_half;
    options.progress_user_data = &calls;
    s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
    CHECK(s == BASIN_ERROR_CANCELLED && calls > 0, "status %d after %d calls", (int)s, calls);
    CHECK(strstr(basin_last_error(), "cancelled") != NULL, "'%s'", basin_last_error());
  }

  /* Lock and preserve need labels. */
  basin_decimate_options_default(&options);
  options.policy = BASIN_POLICY_LOCK;
  s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT, "status %d", (int)s);
  CHECK(strstr(basin_last_error(), "basin_decimate: ") == basin_last_error(), "'%s'", basin_last_error());
  free(labels);
  cube_mesh_free(&cube);
}

/* What preserve gave up (issue 14). The cube's sides as labels: their boundaries are its straight edges, so
 * removing boundary vertices moves no boundary, and nothing else is given up. Diagonal stripes as labels:
 * their boundaries are staircases of mesh edges, which a far decimation replaces by chords beyond the
 * tolerance. */
static void test_decimate_gives_up(void) {
  cube_mesh cube;
  basin_mesh mesh;
  basin_decimate_options options;
  basin_decimate_result result;
  counting_allocator counter;
  basin_allocator allocator;
  int32_t* stripes;
  size_t f, i;
  basin_status s;
  CHECK(cube_mesh_make(16, &cube) == 0, "cube");
  mesh = view_of(&cube);
  basin_decimate_options_default(&options);
  options.policy = BASIN_POLICY_PRESERVE;
  options.ratio = 0.05;
  s = basin_decimate(&mesh, cube.side, BASIN_LABELS_PER_FACE, &options, NULL, &result);
  CHECK(s == BASIN_OK, "%s", basin_last_error());
  CHECK(result.report.stop == BASIN_STOP_TARGET_REACHED, "stop %d", (int)result.report.stop);
  CHECK(result.report.relaxation == BASIN_RELAXATION_NONE, "relaxation %d", (int)result.report.relaxation);
  CHECK(result.report.regions_merged == 0 && result.report.corners_removed == 0, "%zu merged, %zu corners",
        result.report.regions_merged, result.report.corners_removed);
  CHECK(result.report.boundary_vertices_removed > 0, "%zu", result.report.boundary_vertices_removed);
  CHECK(result.report.boundary_deviation < 1e-12, "deviation %g", result.report.boundary_deviation);
  CHECK(result.report.regions_beyond_tolerance == 0 && result.regions_beyond_tolerance == NULL, "%zu regions",
        result.report.regions_beyond_tolerance);
  basin_decimate_result_free(&result);

  stripes = (int32_t*)malloc(cube.face_count * sizeof *stripes);
  for (f = 0; f < cube.face_count; ++f) {
    double sum = 0;
    for (i = 0; i < 3; ++i) {
      const double* p = cube.positions + 3 * cube.indices[3 * f + i];
      sum += (p[0] + p[1] + p[2]) / 3;
    }
    stripes[f] = (int32_t)floor((sum + 3) * 1.5); /* 0..8 across the cube */
  }
  memset(&counter, 0, sizeof counter);
  allocator.alloc = counting_alloc;
  allocator.free = counting_free;
  allocator.user_data = &counter;
  options.ratio = 0.02;
  s = basin_decimate(&mesh, stripes, BASIN_LABELS_PER_FACE, &options, &allocator, &result);
  CHECK(s == BASIN_OK, "%s", basin_last_error());
  if (s == BASIN_OK) {
    const basin_decimate_report* r = &result.report;
    printf(
        "stripes at 2%%: %zu faces, relaxation %d, %zu merged, %zu corners and %zu boundary vertices "
        "removed, deviation %g, %zu regions beyond the tolerance\n",
        result.face_count, (int)r->relaxation, r->regions_merged, r->corners_removed,
        r->boundary_vertices_removed, r->boundary_deviation, r->regions_beyond_tolerance);
    CHECK(r->boundary_vertices_removed > 0, "%zu", r->boundary_vertices_removed);
    CHECK(r->boundary_deviation > options.curve_tolerance, "deviation %g", r->boundary_deviation);
    CHECK(r->regions_beyond_tolerance > 0 && result.regions_beyond_tolerance != NULL, "%zu regions",
          r->regions_beyond_tolerance);
    /* The labels, ascending, each of a region the output has; one buffer more from the allocator. */
    for (i = 0; i < r->regions_beyond_tolerance; ++i) {
      const int32_t l = result.regions_beyond_tolerance[i];
      int found = 0;
      CHECK(i == 0 || result.regions_beyond_tolerance[i - 1] < l, "not ascending at %zu", i);
      for (f = 0; f < result.face_count; ++f) found |= result.labels[f] == l;
      CHECK(found, "region %d is not in the output", (int)l);
    }
    CHECK(counter.allocs == 5, "%zu allocations", counter.allocs);
    basin_decimate_result_free(&result);
    CHECK(counter.frees == 5 && counter.live_bytes == 0, "%zu frees, %zu bytes live", counter.frees,
          counter.live_bytes);
    CHECK(result.regions_beyond_tolerance == NULL, "freed result keeps its regions");
  }
  free(stripes);
  cube_mesh_free(&cube);
}

/* Every bad input gives its status and a message naming the problem; nothing crashes. */
static void test_invalid_input(void) {
  cube_mesh cube;
  basin_mesh mesh, bad;
  int32_t labels[12 * 4];
  basin_decimate_options options;
  basin_segment_options seg_options;
  basin_decimate_result result;
  basin_status s;
  double* positions;
  uint32_t* indices;
  CHECK(cube_mesh_make(2, &cube) == 0, "cube");
  mesh = view_of(&cube);
  positions = (double*)malloc(cube.vertex_count * 3 * sizeof(double));
  indices = (uint32_t*)malloc(cube.face_count * 3 * sizeof(uint32_t));
  memcpy(positions, cube.positions, cube.vertex_count * 3 * sizeof(double));
  memcpy(indices, cube.indices, cube.face_count * 3 * sizeof(uint32_t));

  /* NaN coordinate. */
  bad = mesh;
  positions[3 * 3 + 1] = NAN;
  bad.positions = positions;
  s = basin_segment(&bad, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_MESH, "status %d", (int)s);
  CHECK(strstr(basin_last_error(), "vertex 3") && strstr(basin_last_error(), "NaN"), "'%s'",
        basin_last_error());
  s = basin_decimate(&bad, NULL, BASIN_LABELS_PER_FACE, NULL, NULL, &result);
  CHECK(s == BASIN_ERROR_INVALID_MESH, "status %d", (int)s);
  positions[3 * 3 + 1] = INFINITY;
  s = basin_segment(&bad, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_MESH, "status %d for Inf", (int)s);

  /* Index out of range. */
  bad = mesh;
  indices[3 * 5 + 2] = (uint32_t)cube.vertex_count;
  bad.indices = indices;
  s = basin_segment(&bad, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_MESH, "status %d", (int)s);
  CHECK(strstr(basin_last_error(), "face 5") && strstr(basin_last_error(), "out of range"), "'%s'",
        basin_last_error());
  indices[3 * 5 + 2] = UINT32_MAX;
  s = basin_decimate(&bad, NULL, BASIN_LABELS_PER_FACE, NULL, NULL, &result);
  CHECK(s == BASIN_ERROR_INVALID_MESH && strstr(basin_last_error(), "4294967295"), "status %d '%s'", (int)s,
        basin_last_error());

  /* Null pointers. */
  s = basin_segment(NULL, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "mesh is NULL"), "'%s'",
        basin_last_error());
  s = basin_segment(&mesh, NULL, BASIN_LABELS_PER_FACE, NULL, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "labels is NULL"), "'%s'",
        basin_last_error());
  bad = mesh;
  bad.indices = NULL;
  s = basin_segment(&bad, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "indices is NULL"), "'%s'",
        basin_last_error());
  bad = mesh;
  bad.positions = NULL;
  s = basin_decimate(&bad, NULL, BASIN_LABELS_PER_FACE, NULL, NULL, &result);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "positions is NULL"), "'%s'",
        basin_last_error());
  s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, NULL, NULL, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "result is NULL"), "'%s'",
        basin_last_error());

  /* Zero faces; and faces that are all degenerate. */
  bad = mesh;
  bad.face_count = 0;
  s = basin_segment(&bad, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_MESH && strstr(basin_last_error(), "no faces"), "status %d '%s'", (int)s,
        basin_last_error());
  s = basin_decimate(&bad, NULL, BASIN_LABELS_PER_FACE, NULL, NULL, &result);
  CHECK(s == BASIN_ERROR_INVALID_MESH, "status %d", (int)s);
  {
    const uint32_t degenerate[6] = {0, 0, 1, 2, 2, 2};
    bad = mesh;
    bad.indices = degenerate;
    bad.face_count = 2;
    s = basin_segment(&bad, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
    CHECK(s == BASIN_ERROR_INVALID_MESH && strstr(basin_last_error(), "no face is left"), "status %d '%s'",
          (int)s, basin_last_error());
  }

  /* Options out of range, uninitialised or unknown. */
  basin_decimate_options_default(&options);
  options.ratio = 2;
  s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "ratio"), "'%s'", basin_last_error());
  basin_decimate_options_default(&options);
  options.policy = (basin_policy)7;
  s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "policy 7"), "'%s'",
        basin_last_error());
  memset(&seg_options, 0, sizeof seg_options);
  s = basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "basin_segment_options_default"),
        "'%s'", basin_last_error());
  basin_segment_options_default(&seg_options);
  seg_options.threshold = -1;
  s = basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT, "status %d '%s'", (int)s, basin_last_error());
  /* An options struct from an older header: only the first fields are the caller's, the rest are defaults. */
  basin_segment_options_default(&seg_options);
  seg_options.struct_size = offsetof(basin_segment_options, min_depth);
  seg_options.min_depth = NAN; /* beyond struct_size: not read */
  s = basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_OK, "older options struct: %s", basin_last_error());
  {
    basin_allocator half = {NULL, NULL, NULL};
    s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, NULL, &half, &result);
    CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "allocator"), "'%s'",
          basin_last_error());
  }
  /* A later success clears the message. */
  s = basin_segment(&mesh, NULL, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_OK && basin_last_error()[0] == '\0', "'%s'", basin_last_error());
  free(positions);
  free(indices);
  cube_mesh_free(&cube);
}

/* The option table's rows that basin.h once lacked (crease_weight, curve_tolerance, cost, curvature_weight,
 * threads; noise, noise_seed): their defaults as documented, each refused out of its range with its name, and
 * a caller built before them (a smaller struct_size) gets the defaults. */
static void test_option_table_fields(void) {
  cube_mesh cube;
  basin_mesh mesh;
  basin_decimate_options options;
  basin_segment_options seg_options;
  basin_decimate_result result;
  int32_t* labels;
  basin_status s;
  CHECK(cube_mesh_make(8, &cube) == 0, "cube");
  mesh = view_of(&cube);
  labels = (int32_t*)malloc(cube.face_count * sizeof *labels);

  basin_decimate_options_default(&options);
  CHECK(options.curve_weight == 8 && options.crease_weight == 3 && options.curve_tolerance == 0.001 &&
            options.cost == BASIN_COST_QUADRIC && options.curvature_weight == 4 && options.threads == 0,
        "decimate defaults: curve %g crease %g tolerance %g cost %d curvature %g threads %d",
        options.curve_weight, options.crease_weight, options.curve_tolerance, (int)options.cost,
        options.curvature_weight, (int)options.threads);
  basin_segment_options_default(&seg_options);
  CHECK(seg_options.noise == 0 && seg_options.noise_seed == 1, "segment defaults: noise %g seed %u",
        seg_options.noise, (unsigned)seg_options.noise_seed);

  {
    const char* names[] = {"crease_weight",    "curve_tolerance", "cost 9",
                           "curvature_weight", "threads",         "corner_angle_deg"};
    int k;
    for (k = 0; k < 6; ++k) {
      basin_decimate_options_default(&options);
      if (k == 0) options.crease_weight = -1;
      if (k == 1) options.curve_tolerance = 5;
      if (k == 2) options.cost = (basin_cost)9;
      if (k == 3) options.curvature_weight = NAN;
      if (k == 4) options.threads = -1;
      if (k == 5) options.corner_angle_deg = 200;
      s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
      CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), names[k]), "%s: status %d '%s'",
            names[k], (int)s, basin_last_error());
    }
  }
  basin_segment_options_default(&seg_options);
  seg_options.noise = 11;
  s = basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "noise"), "'%s'", basin_last_error());
  basin_segment_options_default(&seg_options);
  seg_options.smooth = -1;
  s = basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "smooth"), "'%s'",
        basin_last_error());

  /* An older caller: the appended fields are past its struct_size, so whatever lies there is not read. */
  basin_decimate_options_default(&options);
  options.struct_size = offsetof(basin_decimate_options, crease_weight);
  options.crease_weight = -1;
  options.threads = -5;
  s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
  CHECK(s == BASIN_OK, "older struct_size: %d '%s'", (int)s, basin_last_error());
  basin_decimate_result_free(&result);
  basin_segment_options_default(&seg_options);
  seg_options.struct_size = offsetof(basin_segment_options, noise);
  seg_options.noise = -3;
  s = basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, labels, NULL);
  CHECK(s == BASIN_OK, "older struct_size: %d '%s'", (int)s, basin_last_error());

  /* The new fields reach the library: noise changes the segmentation of a cube (it was never read before). */
  {
    int32_t* noisy = (int32_t*)malloc(cube.face_count * sizeof *noisy);
    size_t i, differ = 0;
    basin_segment_options_default(&seg_options);
    seg_options.min_depth = 0;
    seg_options.threshold = 0;
    CHECK(basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, labels, NULL) == BASIN_OK, "%s",
          basin_last_error());
    seg_options.noise = 2;
    CHECK(basin_segment(&mesh, &seg_options, BASIN_LABELS_PER_FACE, noisy, NULL) == BASIN_OK, "%s",
          basin_last_error());
    for (i = 0; i < cube.face_count; ++i) differ += labels[i] != noisy[i];
    CHECK(differ > 0, "noise = 2 changed no label");
    free(noisy);
  }
  free(labels);
  cube_mesh_free(&cube);
}

/* A face wound against its neighbours is kept on copies of its vertices (see basin.h): the report's
 * vertices_before counted those copies, not the caller's vertices, as the textured path does. */
static void test_report_counts_the_callers_vertices(void) {
  cube_mesh cube;
  basin_mesh mesh;
  basin_decimate_options options;
  basin_decimate_result result;
  basin_status s;
  uint32_t t;
  CHECK(cube_mesh_make(4, &cube) == 0, "cube");
  t = cube.indices[1], cube.indices[1] = cube.indices[2], cube.indices[2] = t; /* face 0 turned over */
  mesh = view_of(&cube);
  basin_decimate_options_default(&options);
  s = basin_decimate(&mesh, NULL, BASIN_LABELS_PER_FACE, &options, NULL, &result);
  CHECK(s == BASIN_OK, "%s", basin_last_error());
  if (s == BASIN_OK) {
    CHECK(result.report.vertices_before == cube.vertex_count, "vertices_before %zu for the caller's %zu",
          result.report.vertices_before, cube.vertex_count);
    CHECK(result.report.faces_before == cube.face_count, "faces_before %zu for %zu", result.report.faces_before,
          cube.face_count);
    CHECK(result.report.vertices_after == result.vertex_count, "vertices_after %zu, buffers %zu",
          result.report.vertices_after, result.vertex_count);
    basin_decimate_result_free(&result);
  }
  cube_mesh_free(&cube);
}

/* A sheet of n x n cells in z = 0 split by the line x = 1/2 into two UV islands, as a GPU buffer holds it: the
 * seam's vertices come twice, with u = x on the left and u = x + 10 on the right, v = y. */
typedef struct sheet {
  float* positions; /* x, y, z */
  float* uv;
  uint32_t* indices;
  size_t vertex_count, face_count;
} sheet;

static int sheet_make(int n, sheet* s) {
  const int half = n / 2;
  size_t v = 0, f = 0;
  int i, j, side;
  s->vertex_count = (size_t)(n + 1) * (size_t)(n + 1) + (size_t)(n + 1);
  s->face_count = 2 * (size_t)n * (size_t)n;
  s->positions = malloc(3 * sizeof(float) * s->vertex_count);
  s->uv = malloc(2 * sizeof(float) * s->vertex_count);
  s->indices = malloc(3 * sizeof(uint32_t) * s->face_count);
  if (!s->positions || !s->uv || !s->indices) return -1;
  /* Left vertices (columns 0..half), then right vertices (columns half..n). */
  for (side = 0; side < 2; ++side) {
    for (j = 0; j <= n; ++j) {
      for (i = side ? half : 0; i <= (side ? n : half); ++i) {
        s->positions[3 * v] = (float)i / (float)n;
        s->positions[3 * v + 1] = (float)j / (float)n;
        s->positions[3 * v + 2] = 0.05f * (float)((i * 7 + j * 3) % 5) / 5.0f;
        s->uv[2 * v] = (float)i / (float)n + (side ? 10.0f : 0.0f);
        s->uv[2 * v + 1] = (float)j / (float)n;
        ++v;
      }
    }
  }
  s->vertex_count = v;
  for (j = 0; j < n; ++j) {
    for (i = 0; i < n; ++i) {
      const int right = i >= half;
      const int width = right ? n - half + 1 : half + 1;
      const uint32_t base = right ? (uint32_t)((n + 1) * (half + 1)) : 0;
      const int c = right ? i - half : i;
      const uint32_t a = base + (uint32_t)(j * width + c), b = a + 1, d = a + (uint32_t)width, e = d + 1;
      s->indices[3 * f] = a, s->indices[3 * f + 1] = b, s->indices[3 * f + 2] = e, ++f;
      s->indices[3 * f] = a, s->indices[3 * f + 1] = e, s->indices[3 * f + 2] = d, ++f;
    }
  }
  return 0;
}

static void sheet_free(sheet* s) {
  free(s->positions);
  free(s->uv);
  free(s->indices);
}

/* The sheet as the API takes it, and its texture coordinates as an attribute in `uv`. */
static basin_mesh sheet_view(const sheet* s, basin_attribute* uv) {
  uv->data = s->uv;
  uv->stride = 0;
  uv->width = 2;
  uv->kind = BASIN_ATTRIBUTE_TEXCOORD;
  return mesh_of(s->positions, BASIN_FLOAT32, s->vertex_count, s->indices, s->face_count);
}

/* Every output vertex's u is its x on its island (x < 1/2 with u < 5, else u - 10); no face spans both. */
static size_t torn(const basin_textured_result* r) {
  size_t bad = 0, f, k;
  const float* p = (const float*)r->mesh.positions;
  for (f = 0; f < r->mesh.face_count; ++f) {
    int right = 0;
    for (k = 0; k < 3; ++k) {
      const uint32_t v = r->mesh.indices[3 * f + k];
      const float u = r->attributes[v * r->attribute_width];
      const int side = u > 5.0f;
      right += side;
      if (fabsf(u - (side ? 10.0f : 0.0f) - p[3 * v]) > 2e-3f) ++bad;
    }
    if (right != 0 && right != 3) ++bad;
  }
  return bad;
}

static void test_textured(void) {
  sheet s;
  basin_mesh m;
  basin_attribute uv;
  basin_decimate_options o;
  basin_textured_result r, lods[2];
  const double ratios[2] = {0.5, 0.1};
  basin_status st;
  CHECK(sheet_make(24, &s) == 0, "sheet");
  m = sheet_view(&s, &uv);
  basin_decimate_options_default(&o);
  o.ratio = 0.1;
  o.keep_borders = 0;
  st = basin_decimate_textured(&m, &uv, 1, NULL, &o, NULL, &r);
  CHECK(st == BASIN_OK, "%s", basin_last_error());
  if (st == BASIN_OK) {
    CHECK(r.mesh.report.stop == BASIN_STOP_TARGET_REACHED, "stop %d", (int)r.mesh.report.stop);
    CHECK(r.mesh.face_count <= (s.face_count + 9) / 10, "%zu faces", r.mesh.face_count);
    CHECK(r.attribute_width == 2, "%zu", r.attribute_width);
    /* The report counts the vertices as the buffers do, split at the seams. */
    CHECK(r.mesh.report.vertices_after == r.mesh.vertex_count && r.mesh.report.vertices_before == s.vertex_count,
          "report %zu -> %zu vertices, buffers %zu -> %zu", r.mesh.report.vertices_before,
          r.mesh.report.vertices_after, s.vertex_count, r.mesh.vertex_count);
    CHECK(r.seam_edges >= 1, "%zu seam edges", r.seam_edges);
    CHECK(torn(&r) == 0, "%zu torn corners", torn(&r));
    basin_textured_result_free(&r);
    CHECK(r.attributes == NULL && r.mesh.positions == NULL, "freed");
  }
  st = basin_decimate_lods(&m, &uv, 1, NULL, &o, ratios, 2, NULL, lods);
  CHECK(st == BASIN_OK, "%s", basin_last_error());
  if (st == BASIN_OK) {
    CHECK(lods[0].mesh.face_count > lods[1].mesh.face_count, "%zu %zu", lods[0].mesh.face_count,
          lods[1].mesh.face_count);
    CHECK(torn(&lods[0]) == 0 && torn(&lods[1]) == 0, "torn LOD");
    basin_textured_result_free(&lods[0]);
    basin_textured_result_free(&lods[1]);
  }
  /* An allocator that fails part way through the levels: out of memory, nothing leaks, and no level points at
     a buffer (each was freed; freeing the results again was a double free). */
  {
    counting_allocator counter;
    basin_allocator allocator;
    size_t k;
    allocator.alloc = counting_alloc;
    allocator.free = counting_free;
    allocator.user_data = &counter;
    for (k = 1; k <= 12; ++k) {
      memset(&counter, 0, sizeof counter);
      counter.fail_from = k;
      st = basin_decimate_lods(&m, &uv, 1, NULL, &o, ratios, 2, &allocator, lods);
      if (st == BASIN_OK) {
        basin_textured_result_free(&lods[0]);
        basin_textured_result_free(&lods[1]);
        break;
      }
      CHECK(st == BASIN_ERROR_OUT_OF_MEMORY, "status %d at %zu", (int)st, k);
      CHECK(lods[0].mesh.positions == NULL && lods[0].attributes == NULL && lods[1].mesh.positions == NULL &&
                lods[1].mesh.source_vertex == NULL,
            "a level holds a freed buffer (allocation %zu failed)", k);
      CHECK(counter.live_bytes == 0, "%zu bytes leaked (allocation %zu failed)", counter.live_bytes, k);
      basin_textured_result_free(&lods[0]);
      basin_textured_result_free(&lods[1]);
    }
    CHECK(k > 6, "the levels took %zu allocations", k);
  }

  /* Bad attributes fail with a message, and the result holds nothing. */
  uv.width = 3;
  st = basin_decimate_textured(&m, &uv, 1, NULL, &o, NULL, &r);
  CHECK(st == BASIN_ERROR_INVALID_ARGUMENT, "status %d", (int)st);
  CHECK(strstr(basin_last_error(), "width") != NULL, "%s", basin_last_error());
  CHECK(r.attributes == NULL && r.mesh.positions == NULL, "buffers after a failure");
  uv.width = 2;
  s.uv[5] = NAN;
  st = basin_decimate_textured(&m, &uv, 1, NULL, &o, NULL, &r);
  CHECK(st == BASIN_ERROR_INVALID_MESH, "status %d", (int)st);
  st = basin_decimate_lods(&m, &uv, 1, NULL, &o, NULL, 0, NULL, lods);
  CHECK(st == BASIN_ERROR_INVALID_ARGUMENT, "status %d", (int)st);
  /* A level count no results array could hold is refused before the results are touched. */
  st = basin_decimate_lods(&m, &uv, 1, NULL, &o, ratios, (size_t)1 << 40, NULL, lods);
  CHECK(st == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "lod_count") != NULL, "%s",
        basin_last_error());
  /* So is a stride whose span over the vertices is past any buffer. */
  m.position_stride = (size_t)1 << 62;
  st = basin_decimate_lods(&m, &uv, 1, NULL, &o, ratios, 2, NULL, lods);
  CHECK(st == BASIN_ERROR_INVALID_ARGUMENT && strstr(basin_last_error(), "beyond any buffer") != NULL, "%s",
        basin_last_error());
  m.position_stride = 0;
  sheet_free(&s);
}

/* The attributes that join the cost hold at most 16 floats a vertex: 8 texture coordinate sets fit, a 9th is
 * an invalid argument whose message names the limit and the weights (it said "corner values: 18 values a
 * corner", options this API has none of), and with uv_weight 0 they join no cost and fit again. */
static void test_cost_values_limit(void) {
  sheet s;
  basin_mesh m;
  basin_attribute uv[9];
  basin_decimate_options o;
  basin_textured_result r;
  basin_status st;
  size_t i;
  CHECK(sheet_make(8, &s) == 0, "sheet");
  m = sheet_view(&s, &uv[0]);
  for (i = 1; i < 9; ++i) uv[i] = uv[0];
  basin_decimate_options_default(&o);
  o.ratio = 0.5;
  st = basin_decimate_textured(&m, uv, 8, NULL, &o, NULL, &r);
  CHECK(st == BASIN_OK, "8 UV sets: %s", basin_last_error());
  if (st == BASIN_OK) basin_textured_result_free(&r);
  st = basin_decimate_textured(&m, uv, 9, NULL, &o, NULL, &r);
  CHECK(st == BASIN_ERROR_INVALID_ARGUMENT, "9 UV sets: status %d", (int)st);
  CHECK(strstr(basin_last_error(), "at most 16") != NULL && strstr(basin_last_error(), "uv_weight") != NULL, "%s",
        basin_last_error());
  CHECK(r.mesh.positions == NULL && r.attributes == NULL, "buffers after a failure");
  o.uv_weight = 0;
  st = basin_decimate_textured(&m, uv, 9, NULL, &o, NULL, &r);
  CHECK(st == BASIN_OK, "9 UV sets out of the cost: %s", basin_last_error());
  if (st == BASIN_OK) basin_textured_result_free(&r);
  sheet_free(&s);
}

/* What a progress callback was told: how many calls, how many went back, how many said 1, the last. */
typedef struct progress_log {
  int calls, backwards, ones;
  double last;
} progress_log;

static int log_progress(double fraction, void* user) {
  progress_log* p = (progress_log*)user;
  if (p->calls > 0 && fraction < p->last) ++p->backwards;
  p->ones += fraction >= 1.0;
  p->last = fraction;
  ++p->calls;
  return 1;
}

/* A LOD chain's progress runs from 0 to 1 once over the whole chain: it restarted at 0 for each level, and said
 * 1 at the end of each, so a caller's bar went back. Without a policy (one run, stopping at each level) and
 * under PRESERVE (a run per level), with levels of more collapses than a report's interval. */
static void test_lod_progress_runs_once(void) {
  sheet s;
  basin_mesh m;
  basin_attribute uv;
  basin_decimate_options o;
  basin_textured_result lods[3];
  const double ratios[3] = {0.5, 0.25, 0.05};
  int32_t* labels;
  size_t f, k;
  int policy;
  CHECK(sheet_make(128, &s) == 0, "sheet");
  m = sheet_view(&s, &uv);
  labels = (int32_t*)malloc(s.face_count * sizeof *labels);
  for (f = 0; f < s.face_count; ++f) labels[f] = s.positions[3 * s.indices[3 * f]] < 0.25f;
  for (policy = 0; policy < 2; ++policy) {
    progress_log log;
    basin_status st;
    memset(&log, 0, sizeof log);
    basin_decimate_options_default(&o);
    o.keep_borders = 0;
    o.policy = policy ? BASIN_POLICY_PRESERVE : BASIN_POLICY_NONE;
    o.progress = log_progress;
    o.progress_user_data = &log;
    st = basin_decimate_lods(&m, &uv, 1, policy ? labels : NULL, &o, ratios, 3, NULL, lods);
    CHECK(st == BASIN_OK, "policy %d: %s", policy, basin_last_error());
    CHECK(log.calls >= 4 && log.backwards == 0 && log.ones == 1 && log.last == 1.0,
          "policy %d: %d calls, %d went back, %d said 1, the last %g", policy, log.calls, log.backwards, log.ones,
          log.last);
    if (st == BASIN_OK) {
      for (k = 0; k < 3; ++k) basin_textured_result_free(&lods[k]);
    }
  }
  free(labels);
  sheet_free(&s);
}

int main(void) {
  test_version();
  test_segment_cube();
  test_decimate_cube();
  test_decimate_gives_up();
  test_report_counts_the_callers_vertices();
  test_invalid_input();
  test_option_table_fields();
  test_textured();
  test_cost_values_limit();
  test_lod_progress_runs_once();
  if (failures)
    fprintf(stderr, "%d check(s) failed\n", failures);
  else
    printf("c_api_test: all checks passed\n");
  return failures > 100 ? 100 : failures;
}
