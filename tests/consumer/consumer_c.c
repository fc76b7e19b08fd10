/* The same job through the C API: a cube as index buffers, segmented, decimated to a tenth keeping the
 * region boundaries. */
#include <basin.h>
#include <stdio.h>

#include "cube_mesh.h"

int main(void) {
  cube_mesh cube;
  basin_mesh mesh = {0};
  basin_segment_report seg;
  basin_decimate_options options;
  basin_decimate_result out;
  int32_t* labels;
  if (cube_mesh_make(16, &cube) != 0) return 1;
  mesh.positions = cube.positions;
  mesh.position_type = BASIN_FLOAT64;
  mesh.vertex_count = cube.vertex_count;
  mesh.indices = cube.indices;
  mesh.face_count = cube.face_count;
  labels = (int32_t*)malloc(cube.face_count * sizeof *labels);
  if (!labels || basin_segment(&mesh, NULL, BASIN_LABELS_PER_FACE, labels, &seg) != BASIN_OK) {
    fprintf(stderr, "consumer_c: %s\n", basin_last_error());
    return 1;
  }
  basin_decimate_options_default(&options);
  options.ratio = 0.1;
  options.policy = BASIN_POLICY_PRESERVE;
  if (basin_decimate(&mesh, labels, BASIN_LABELS_PER_FACE, &options, NULL, &out) != BASIN_OK) {
    fprintf(stderr, "consumer_c: %s\n", basin_last_error());
    return 1;
  }
  printf("basin %s\n", basin_version());
  printf("regions %zu\n", seg.region_count);
  printf("faces %zu -> %zu (target %zu)\n", out.report.faces_before, out.face_count, out.report.target_faces);
  printf("vertices %zu -> %zu\n", out.report.vertices_before, out.vertex_count);
  basin_decimate_result_free(&out);
  free(labels);
  cube_mesh_free(&cube);
  return 0;
}
