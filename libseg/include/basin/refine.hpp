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
  size_t strips = 0;   ///< regions split off by split_crease_strips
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

/// The crease angle of segment()'s crease strips (split_crease_strips), in degrees: the sharp angle of
/// crease_agreement (score.hpp), an edge that is a crease on its own. Two such edges side by side turn the
/// surface by more than 120 degrees. A marching-cubes surface bevels a box's 90-degree edge into two
/// 45-degree edges one strip apart, and that strip is one crease drawn on two edges, not a face of the shape:
/// a first version of this step at the 40-degree feature angle gave the isosurface cubes of
/// tests/volume_test.cpp 19-137 regions instead of 6.
constexpr double kStripCreaseDeg = 60.0;

/// The regions the vertex graph cannot make. A patch of faces every vertex of which lies on a region boundary
/// or on a crease has no node of the vertex graph inside it, so no basin forms there and the lowest-corner
/// rule gives its faces to the regions around it. A bevel one face wide between a crease the watershed found
/// (a region boundary) and a crease beside it is such a patch: the boundary can lie on only one of the two
/// creases, and refine_boundaries, which moves boundaries, cannot separate both. This makes each such patch a
/// region of its own. A crease is an interior edge sharper than `crease_angle` (radians); a ridge vertex lies
/// on a crease or on a region boundary (of the labels as given); a hollow face has three ridge corners.
///   1. Candidates, creases taken in edge order: for a crease inside a region a, the hollow faces of a joined
///      across edges that are no creases to a face on one side of it, when the face on the other side is not
///      among them, every edge between them and the rest of a is sharper than every edge among them (the
///      cut follows no flatter edge than those it leaves inside), and the faces of a around them stay
///      connected to each other without them (a local test, as in refine_boundaries). Each face is weighed in
///      one candidate at most, and a candidate leaves a at once.
///   2. Candidates that meet across an edge that is no crease are one strip: a bevel the labels had split
///      between the regions on its two sides gives a candidate in each.
///   3. A strip is kept when it borders another region across a crease (the one the watershed found) and
///      spans at least 5 vertices: one or two triangles between sharp edges are a point defect (the floor
///      the crease heights spare, curvature.cpp), not a face of the shape. The faces of the others go back.
/// Deterministic. The kept strips take the labels max(face_labels) + 1, + 2, ... in the order found; returns,
/// for each in that order, the label of the region its first candidate came from. `sharpness` and the
/// exceptions are those of refine_boundaries; `crease_angle` must lie in [0, pi] (OptionError otherwise).
std::vector<int32_t> split_crease_strips(const Topology& topo, const std::vector<double>& sharpness,
                                         double crease_angle, std::vector<int32_t>& face_labels);

}  // namespace basin
