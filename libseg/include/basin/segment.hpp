#pragma once
// The whole segmentation (paper 3.2, steps 1-6): heights, graph, watershed, merging, face labels, regions.
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "basin/curvature.hpp"
#include "basin/graph.hpp"
#include "basin/merge.hpp"
#include "basin/mesh.hpp"
#include "basin/refine.hpp"
#include "basin/topology.hpp"
#include "basin/watershed.hpp"

namespace basin {

enum class GraphKind {
  kVertex,  ///< nodes are vertices (dense meshes)
  kEdge,    ///< nodes are edges: the edge-node dual of 4.3 (sparse meshes)
  /// kEdge when the mesh is sparse, else kVertex. Sparse means fewer than 64 vertices, or fewer than a quarter
  /// of the vertices are away from every sharp edge (exterior angle above 30 degrees): then most vertices sit on
  /// creases and the faces between them hold too few vertices to form basins of their own; or at least half
  /// the area lies in planar patches (flat to 0.05 degrees) of three or more faces with no vertex inside (a CAD
  /// export's planar faces, triangulated from their outlines).
  kAuto,
};

/// Called between stages with the fraction done (0..1) and the stage's name; return false to cancel
/// (segment then throws basin::Cancelled).
using ProgressCallback = std::function<bool(double fraction, const char* stage)>;

struct SegmentOptions {
  HeightKind height = HeightKind::kAuto;
  GraphKind graph = GraphKind::kAuto;
  /// Merge threshold T as a fraction of the height range (max - min of the node heights): regions shallower
  /// than T * range are merged (3.5). Used when `regions` is 0. The threshold actually applied is
  /// max(T * range, min_depth); see `effective_threshold`.
  double threshold = 0.03;
  /// Floor of the applied threshold, in normalised height units (heights are divided by their maximum). On a
  /// near-constant field (a sphere) the range is estimator noise alone, and T * range would keep its noise
  /// basins; the floor merges them. 0 disables it.
  double min_depth = 0.014;
  /// If > 0, merge the least salient regions until this many remain, instead of using `threshold`.
  int regions = 0;
  /// Fig. 8 flat threshold on the normalised height (0 = off).
  double flat = 0.0;
  /// Smoothing passes of the vertex height field (feature-guarded, see HeightOptions).
  int smooth = 2;
  double feature_angle_deg = 40.0;  ///< feature guard of the smoothing, degrees
  Saliency saliency = Saliency::kDepth;
  /// The noise model of Fig. 12, for robustness studies: uniform noise in [0, noise * range) added to every
  /// normalised node height (range = max - min of those heights), from `noise_seed`, before smoothing (it
  /// stands for noise in the measured curvature). 0 = off.
  double noise = 0.0;
  uint32_t noise_seed = 1;
  ProgressCallback progress;  ///< optional
};

/// A final region (paper 3.5's output), described by its faces.
struct Region {
  int32_t id = 0;
  std::vector<int32_t> faces;      ///< face indices, ascending
  double area = 0;                 ///< total face area, in mesh units squared
  double min_height = 0;           ///< lowest normalised height of its nodes
  double depth = 0;                ///< lowest spill height to a neighbour minus min_height (inf if none)
  std::vector<int32_t> neighbours; ///< regions sharing a mesh edge with it, ascending
};

struct SegmentTimings {
  double height = 0, graph = 0, watershed = 0, merge = 0, labels = 0;
  double total() const { return height + graph + watershed + merge + labels; }
};

struct Segmentation {
  GraphKind graph_kind = GraphKind::kVertex;  ///< the graph used (never kAuto)
  std::shared_ptr<const Topology> topology;
  Graph graph;
  std::vector<double> vertex_height;  ///< normalised, per vertex
  std::vector<double> node_height;    ///< per graph node (== vertex_height for the vertex graph)
  std::vector<double> node_area;
  Basins basins;                      ///< before merging (Fig. 10)
  MergeHierarchy hierarchy;
  std::vector<int32_t> basin_region;  ///< basin -> region after the cut
  std::vector<int32_t> node_labels;   ///< node -> region (-1 for isolated nodes)
  std::vector<int32_t> face_labels;   ///< face -> region, every face labelled
  std::vector<int32_t> vertex_labels; ///< vertex -> region (-1 for vertices no face uses)
  std::vector<Region> regions;
  /// Per edge, the angle the boundary refinement reads (refine.hpp); empty for topology->edge_angles. With
  /// the concave heights, each edge's concave angle (0 for a convex edge): boundaries go onto concave folds.
  std::vector<double> boundary_sharpness;
  RefineReport refinement;  ///< what the boundary refinement of the face labels did
  SegmentTimings timings;
  double height_range = 0;        ///< max - min of node_height
  double effective_threshold = 0; ///< the saliency threshold the cut used (0 for a count cut)
  size_t region_count() const { return regions.size(); }
};

/// Segments `mesh` (which must have no deleted elements). Throws MeshError for an empty mesh, a coordinate beyond
/// 1e150 in magnitude (normals and areas would overflow) or a height that is not finite, OptionError for an
/// option out of range, Cancelled if the progress callback says so.
///
/// Face labels (documented rule): with the vertex graph a face takes the region its three vertices agree on,
/// otherwise the region of its lowest-height vertex (ties: smaller vertex index); with the edge graph a face
/// whose three edges share a region takes it (4.3), otherwise the region of its lowest-height edge. The
/// lowest-vertex rule puts region boundaries on the crease rather than one ring beside it (DESIGN.md). Then
/// refine_boundaries (refine.hpp) moves faces next to a boundary to a neighbour's region where that puts the
/// boundary on sharper edges (a face whose corners all lie on ridges, at a cube's corner, has no corner
/// inside its region), and, unless a region count is given or the heights are concave, split_crease_strips
/// makes a region of each bevel between two creases that no node lies inside (its Region reports the depth
/// and minimum of the region it came from). Regions are numbered by their smallest face index.
Segmentation segment(const Mesh& mesh, const SegmentOptions& options = {});

/// segment() with the raw (unnormalised, >= 0) height of every vertex given by the caller instead of computed
/// from the triangles, e.g. the total curvature of an isosurface taken from its volume (4.1, volume.hpp). All
/// that follows is segment()'s: smoothing, normalisation, graph, noise, flat threshold, watershed, merging and
/// labels; `options.height` is not used. With the edge graph an edge node's height is the mean of its two
/// vertices' smoothed heights (4.3). GraphKind::kAuto applies only its vertex tests here (fewer than 64, or
/// most on creases), not the planar-patch one: that one is for heights measured on the triangles, and an
/// isosurface's sides extruded along a grid axis are planar strips that would pass it. Throws MeshError when the count differs from the mesh's vertex count or a
/// height is negative or not finite, and whatever segment() throws.
Segmentation segment_with_heights(const Mesh& mesh, std::vector<double> raw_vertex_height,
                                  const SegmentOptions& options = {});

/// Cuts the kept merge hierarchy again (threshold T and floor as in SegmentOptions, or `regions` > 0) and
/// relabels: no new watershed.
void recut(Segmentation& seg, double threshold, int regions = 0, double min_depth = SegmentOptions{}.min_depth);

/// The graph kind kAuto picks for this mesh.
GraphKind auto_graph_kind(const Topology& topo);

const char* to_string(HeightKind k);
const char* to_string(GraphKind k);
const char* to_string(Saliency s);
/// Parse names used by the CLI ("covariance", "total", "dihedral", "concave", "concave-dihedral"; "vertex", "edge", "auto"; "depth",
/// "volume"). Throw OptionError on an unknown name.
HeightKind parse_height_kind(const std::string& s);
GraphKind parse_graph_kind(const std::string& s);
Saliency parse_saliency(const std::string& s);

}  // namespace basin
