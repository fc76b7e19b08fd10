#pragma once
// Decimation of a mesh with per-corner attributes (basin/attributes.hpp): the seams, where a face's corner
// attributes differ from its neighbour's, are kept as constraint curves (simplified along themselves, both
// sides together, so the attributes never tear), and the output's attributes are interpolated from the input
// surface on the same side of every seam.
#include <cstdint>
#include <vector>


#include "basin/attributes.hpp"
#include "basin/decimate.hpp"
#include "basin/mesh.hpp"

namespace basin {

/// The seam bits of `mesh` (DecimateOptions::seam_edges): an interior edge is a seam where either end's corner
/// on one face has other attribute values than on the face across. Throws OptionError for attributes that do
/// not fit the mesh (corners not 3 per face, a wedge index out of range).
std::vector<uint8_t> seam_edges_of(const Mesh& mesh, const CornerAttributes& attributes);

/// The seam edges a face mask of seam bits (seam_edges_of, DecimateReport::seam_edges) marks: each is seen
/// from both its faces.
size_t seam_edge_count(const std::vector<uint8_t>& seam_edges);

/// The attributes of `output`, the decimated `input` (`report` is its DecimateReport, with source_face and,
/// where the input had seams, seam_edges). Each corner's values are those of the input surface's closest
/// point to it, searched from the face the output face was, across edges that are not seams, so a corner
/// takes its values from its own side of every seam, and from input faces turned the way of the corner's
/// face (their face and shading normals) where one lies within that face's extent, so the two sides of a
/// thin part keep their own values; the corners of a vertex between the same seams share one wedge (their
/// mean). Normals and tangents are made unit length again. `input_seams` is
/// seam_edges_of(input, in).
CornerAttributes transfer_attributes(const Mesh& input, const CornerAttributes& in,
                                     const std::vector<uint8_t>& input_seams, const Mesh& output,
                                     const DecimateReport& report);

/// decimate() with attributes: the seams of `attributes` join options.seam_edges, and `attributes` becomes
/// the output's. Where the run stops short of its target with every hard normal edge kept, it runs again
/// from the input with the texture and colour seams alone (DecimateReport::hard_edges_given_up); where it
/// reaches the target with a largest error above 0.5% of the diagonal it runs again too, and keeps that run
/// if its largest error is under half. The texture coordinates, normals and colours count in the cost
/// (DecimateOptions::uv_weight, normal_weight, color_weight). Without attributes (empty) it is decimate()
/// itself.
DecimateReport decimate(Mesh& mesh, CornerAttributes& attributes, const DecimateOptions& options);

/// One level of a LOD chain: its mesh, its attributes (empty when the input had none) and its report.
struct Lod {
  Mesh mesh;
  CornerAttributes attributes;
  DecimateReport report;
};

/// A LOD chain in one run (decimate_chain): one level per ratio (of the input's faces, decreasing, in (0, 1)),
/// each continuing the collapses of the one before, with the attributes carried to every level as decimate()
/// carries them. Throws as decimate_chain, and OptionError for ratios that are not decreasing in (0, 1).
std::vector<Lod> decimate_lods(const Mesh& mesh, const CornerAttributes& attributes, const DecimateOptions& options,
                               const std::vector<double>& ratios);

}  // namespace basin
