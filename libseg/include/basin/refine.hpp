#pragma once
// The last stage of segment(): region boundaries moved onto the sharpest edges nearby, one face at a time.
//
// The watershed labels graph nodes, and the face labels follow from them (segment.hpp). On the vertex graph a
// face whose three corners all lie on ridges, such as the face at a cube's corner whose other two corners sit
// on the two cube edges, has no corner inside any region: the lowest-corner rule then gives it the region of
// a ridge vertex, which may be the region across a crease, and the boundary cuts across the face's flat edge
// instead of following the crease. This stage corrects such faces from the mesh's own edge angles.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "basin/topology.hpp"

namespace basin {

struct RefineReport {
  size_t moved = 0;    ///< face relabellings made (a face can move more than once)
  size_t refused = 0;  ///< moves not made because the region would lose its last face or come apart
};

/// Relabels faces next to a region boundary with a neighbour's region while that moves the boundary from
/// flatter edges onto sharper ones. A face f of region a may take the region b of a face across one of its
/// edges when
///   - every edge of f that stops being a boundary (those to b) is flatter than every edge that becomes one
///     (those to a): the boundary moves onto sharper edges only, and
///   - the boundary's weighted length, the sum over boundary edges of length x max(0, cos(sharpness)), goes
///     down: a flat edge counts its length, an edge of 90 degrees or more counts nothing, so on a smooth
///     surface (every angle small) the boundary never grows longer, and
///   - region a keeps at least one face and stays connected around f (a local test, so a connected region
///     stays connected; no region is created or removed).
/// Among the regions f may take, the one that lowers the weighted length most wins (ties: the smaller label).
/// Moves are made largest decrease first (ties: the smaller face), each on the labels as the moves before it
/// left them, until none is left; each lowers the weighted length, so this ends. Deterministic.
///
/// `sharpness` is one angle per edge in radians, in [0, pi] (e.g. topo.edge_angles, or the concave part of
/// each angle for a segmentation by concave folds); border edges are never boundaries. Labels are any values
/// >= 0, one per face. Throws OptionError when a size differs or a label is negative.
RefineReport refine_boundaries(const Topology& topo, const std::vector<double>& sharpness,
                               std::vector<int32_t>& face_labels);

}  // namespace basin
