#pragma once
// Regions for decimation: the decimator keeps every region boundary (the paper's 5.6), but a boundary that
// runs through smooth surface (a curvature change on a blend, a crease that fades out, a corner cut beside a
// crease) costs vertices the budget needs for the creases, and each place where three regions meet is a
// vertex that never moves. This step first snaps boundaries onto nearby creases by relabelling single faces,
// then merges neighbouring regions whose shared boundary is mostly not a crease, so what the decimator keeps
// is the creases and the region borders that follow them: on fandisk decimated with `preserve`
// (tests/decimate_test.cpp) the crease length kept rises to what the decimator reaches from its own feature
// edges with no labels at all (figures in bench/README.md, Decimation).
#include <cstdint>
#include <vector>

#include "basin/mesh.hpp"

namespace basin {

struct CreaseMergeOptions {
  /// An interior edge whose two face normals differ by more than this (degrees) is a crease; in (0, 180).
  double crease_angle_deg = 30.0;
  /// Two neighbouring regions merge while the crease part of their shared boundary (by length) is below this
  /// fraction; in [0, 1]. 0 merges nothing, 1 merges every pair whose boundary is not all crease.
  double min_crease_fraction = 0.8;
};

struct CreaseMergeReport {
  size_t regions_before = 0, regions_after = 0;
  size_t merges = 0;
};

/// Merges neighbouring regions of `face_labels` (one per face, any integers) greedily: the pair with the
/// smallest crease fraction first, statistics summed after each merge (so one merge never drags in a region
/// whose own border with the group is a crease), until every shared boundary is at least
/// `min_crease_fraction` crease. Returns new labels numbered 0.. by smallest face index. Deterministic.
/// Throws MeshError when the label count differs from the face count, OptionError for an option out of range.
std::vector<int32_t> merge_smooth_boundaries(const Mesh& mesh, const std::vector<int32_t>& face_labels,
                                             const CreaseMergeOptions& options = {},
                                             CreaseMergeReport* report = nullptr);

}  // namespace basin
