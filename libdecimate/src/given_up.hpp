#pragma once
// What preserve gave up to reach its target, measured after the run and never read by it: the input's corners
// and region boundaries are recorded before the first collapse, and the output is compared with them at the
// end (DecimateReport::corners_removed, boundary_vertices_removed, boundary_deviation,
// regions_beyond_tolerance). Nothing here changes a decision of the decimator.
#include <cstdint>
#include <map>
#include <vector>

#include "basin/decimate.hpp"
#include "basin/mesh.hpp"

namespace basin::detail {

/// The input of a preserve run, as far as the report measures the output against it.
struct InputRecord {
  std::vector<int32_t> corners;  ///< input vertices of VertexKind::kCorner
  /// Input vertices on a region boundary (an edge between faces of two labels), ascending, and their
  /// positions.
  std::vector<int32_t> boundary_vertex;
  std::vector<Vec3> boundary_position;
  /// The boundary edges: indices into boundary_vertex and the labels of their two faces, label_a < label_b.
  struct Edge {
    int32_t u, v, label_a, label_b;
  };
  std::vector<Edge> boundary_edges;
};

/// Fills `record`'s boundaries from `mesh` and its per-face labels (the labels preserve works on).
void record_boundaries(const Mesh& mesh, const std::vector<int32_t>& face_label, InputRecord& record);

/// Labels merged away by a relaxation step -> the label they went into (followed to the end).
using Renamed = std::map<int32_t, int32_t>;

/// `renamed` followed by `next` (a later step's renaming of the labels `renamed` gave).
void compose_renamed(Renamed& renamed, const Renamed& next);

/// Fills r's corners_removed, boundary_vertices_removed, boundary_deviation and regions_beyond_tolerance for
/// `out`, the output of a run over the recorded input: r.source_vertex names input vertices, r.face_labels
/// are out's, `renamed` says which input labels were merged into which, and `tolerance` is in mesh units.
void measure_given_up(const InputRecord& record, const Mesh& out, const Renamed& renamed, double tolerance,
                      DecimateReport& r);

}  // namespace basin::detail
