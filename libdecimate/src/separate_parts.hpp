#pragma once
// The decimator's last resort (DecimateOptions::remove_parts): where no collapse is legal above the target,
// whole separate parts of the mesh go, smallest first, each only where what remains still covers it.
#include <cstddef>

#include "collapse_mesh.hpp"

namespace basin::detail {

struct PartsRemoved {
  size_t parts = 0, faces = 0;
};

/// Removes separate parts of `mesh` (pieces joined by no vertex) while it has more than `target` live faces,
/// smallest bounding-box diagonal first (ties: the lowest face index): a part goes only if each of its
/// corners, edge midpoints and centroids lies within `bound` of a live face of another part, and the largest
/// part always stays. A part passed over is not looked at again. Once the parts are chosen each is checked
/// again against the parts that stay, and put back if one it rested on went too, so every part removed lies
/// within `bound` of the mesh left (at the points checked).
PartsRemoved remove_separate_parts(CollapseMesh& mesh, size_t target, double bound);

}  // namespace basin::detail
