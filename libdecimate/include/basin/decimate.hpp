#pragma once
// Quadric edge-collapse decimation (Garland & Heckbert 1997) that keeps region boundaries: the paper's 5.6 and
// Fig. 18. It takes integer labels per face or per vertex (a segmentation, material ids, a user's parts) and
// knows nothing of how they were made.
//
// The collapse loop runs on compact arrays (positions, triangle indices, vertex-to-face lists, per-vertex
// quadrics) and converts from and to basin::Mesh at the ends: OpenMesh's own halfedge collapse plus garbage
// collection is several times slower (bench/README.md). Collapses run in passes over a candidate list sorted by
// cost (as meshoptimizer's do) rather than from a heap: a 1M-face mesh's heap churn cost more than the
// collapses themselves.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "basin/constraints.hpp"
#include "basin/mesh.hpp"

namespace basin {

enum class Placement {
  /// Minimiser of the summed quadric (a 3x3 solve), falling back to the best of the endpoints and the midpoint
  /// where the system is singular or the minimiser's collapse is illegal.
  kOptimal,
  /// The surviving vertex keeps its position: every output vertex is an input vertex, unmoved.
  kEndpoint,
};

enum class CostKind {
  kQuadric,            ///< Garland-Heckbert quadric error
  /// Quadric error times (1 + curvature_weight * curvature), curvature the largest angle between a vertex's face
  /// normals over pi (the paper's [23], [24]: collapses in flat parts first, curved parts kept longer).
  kCurvatureWeighted,
};

/// Called every few thousand collapses with the fraction of the planned reduction done (0..1); return false to
/// cancel (decimate then throws basin::Cancelled and leaves the mesh untouched). A LOD chain's levels
/// (decimate_chain, decimate_lods) share one 0 -> 1, never going back and reaching 1 once; so does decimate()
/// with attributes, whose runs made again (fewer seams kept) hold it where the first left it, below 1 until the
/// end.
using DecimateProgress = std::function<bool(double fraction)>;

/// The most values a corner may hold in DecimateOptions::corner_values (corner_value_width), those that
/// decimate() with attributes appends included: each vertex's appearance quadric holds 4 numbers per value in
/// a fixed-size sum.
constexpr size_t kMaxCornerValues = 16;

struct DecimateOptions {
  /// Stop when the face count reaches the target: `target_faces` if it is > 0, else ceil(ratio * faces); or
  /// earlier at max_error, whichever comes first.
  double ratio = 0.5;       ///< in (0, 1]; checked even when target_faces is set
  size_t target_faces = 0;  ///< > 0: the face target (ratio is then not used)
  /// Stop before a collapse whose error would exceed this (infinite: no error bound). The error is the square
  /// root of the quadric error over the quadric weight (an area-weighted RMS distance to the planes merged), or
  /// along a curve the weighted bound on the curve's deviation when that is larger.
  double max_error = std::numeric_limits<double>::infinity();
  bool max_error_absolute = false;  ///< false: max_error is a fraction of the bounding-box diagonal
  BoundaryPolicy policy = BoundaryPolicy::kNone;
  std::vector<int32_t> face_labels;    ///< one per face, or empty; travel with the faces (report.face_labels)
  std::vector<int32_t> vertex_labels;  ///< one per vertex, or empty; travel with the vertices
  /// Seam edges, kept as constraint curves under every policy (see ConstraintOptions::seam_edges): per face,
  /// bit k for the edge from its k-th to its (k+1)-th corner. Empty: none. seam_edges_of() in
  /// basin/attributes.hpp finds them from per-corner attributes.
  std::vector<uint8_t> seam_edges;
  Placement placement = Placement::kOptimal;
  CostKind cost = CostKind::kQuadric;
  double curvature_weight = 4.0;  ///< with kCurvatureWeighted; >= 0
  bool keep_borders = true;       ///< mesh border vertices never move (false: they move along the border)
  /// Weight of the curves (mesh borders that may move, region boundaries under preserve), >= 0: it scales the
  /// constraint planes along them (GH 1997, 6.2) and the curve's own deviation, which counts as the error of a
  /// collapse along a curve when it is larger than the surface error. The curve's deviation is exact (the
  /// largest distance of the input curve's vertices to the new chord); 0 treats curves like any surface point.
  /// The default, 8, keeps the label boundaries of issue 3's figures on the 6-label sphere at 2% (tests/
  /// decimate_test.cpp); figures for it and other weights in bench/README.md, Decimation.
  double curve_weight = 8.0;
  /// The same for the deviation along a curve that is a crease (a feature edge under preserve, whether or not
  /// labels also part there), >= 0: the surface quadrics of a crease's two sides already pin it, so its
  /// deviation needs less weight than a label boundary on smooth surface, which only this term protects.
  /// The default, 3, kept fandisk's creases best under preserve among the weights tried (bench/README.md,
  /// Decimation).
  double crease_weight = 3.0;
  /// The same for the deviation along a seam that is not a crease (DecimateOptions::seam_edges), >= 0: both
  /// sides of a seam move together, so its course bends the texture mapping near it without tearing it, and
  /// the surface needs the vertices more than the seam's exact course. The default, 1, counts the deviation
  /// as it is; bench/README.md (Textured assets) has the figures for it and other weights.
  double seam_weight = 1.0;
  /// Per-corner values whose change counts in the cost of a collapse beside the distance, with the error of
  /// Hoppe's memory-efficient appearance quadric (Hoppe, "New Quadric Metric for Simplifying Meshes with
  /// Appearance Attributes", IEEE Visualization 1999): over the faces a vertex has gathered, how far apart the
  /// faces' linear interpolations of the values land at the vertex's new point (the best single value there
  /// standing in for the interpolated one). `corner_value_width` values per corner, three corners per face in
  /// corner order, each already weighted and in mesh units (a value that differs by 1 counts as a distance
  /// of 1). A vertex on a seam (seam_edges), or whose corners do not all hold the same values, has no such
  /// term: the seam is its constraint. Empty: the cost is the distance alone. decimate() with attributes
  /// (basin/attribute_transfer.hpp) fills them from the UVs, normals and colours with the weights below,
  /// appended to any given here. At most kMaxCornerValues (16) values a corner in all, counting those
  /// appended: 2 per texture coordinate channel, 3 per normal channel and 3 or 4 per colour channel of a kind
  /// whose weight is above 0 (so at most 8 UV sets, or 2 UV sets, a normal and 2 RGBA colours); more throws
  /// OptionError naming the limit.
  std::vector<float> corner_values;
  size_t corner_value_width = 0;  ///< values a corner, 1..kMaxCornerValues (with corner_values)
  /// With attributes: how much a change of the texture coordinates counts, a difference of 1 (a texture's
  /// width) as a distance of this times the bounding-box diagonal; >= 0, 0 leaves them out of the cost. The
  /// default, 0.1, lowered the UV error on 12 textured assets at three ratios (geometric mean: -6% mean,
  /// -14% 95th percentile) with Hausdorff -5% and RMS -2%; 1 lowers the UV error further and costs the shape
  /// 12% (bench/README.md, Textured assets).
  double uv_weight = 0.1;
  /// The same for unit normals (a difference of 1 is 60 degrees). The default, 0, leaves them out: on the same
  /// assets 0.01 lowered the normal error 5% and raised the UV error's 95th percentile 4% and RMS 2%; the
  /// output's normals come from the input surface either way (transfer_attributes).
  double normal_weight = 0.0;
  /// The same for colours (channels in [0, 1]); the default follows the UVs' (no asset at hand has colours
  /// that vary over its surface to measure it on).
  double color_weight = 0.1;
  /// A collapse along a curve that is not a crease (a label boundary on smooth surface, a border that may move)
  /// whose deviation stays within this fraction of the bounding-box diagonal counts that deviation unweighted:
  /// such boundaries are simplified as freely as the surface while they stay this close to their course, and
  /// only beyond it does curve_weight hold them back. >= 0; 0 weighs every curve collapse. The default, 0.1%,
  /// is the tolerance the product promises boundaries are kept to (and basin compare measures them at). It
  /// brings preserve's Hausdorff error near the unconstrained run's with every boundary still kept (the
  /// 6-label sphere at 5%, tests/compare_test.cpp; figures in bench/README.md, Decimation).
  double curve_tolerance = 0.001;
  /// Under preserve: where the curves (region boundaries, creases kept as curves, seams) need more vertices to
  /// stay within curve_tolerance than this share of the output's (target faces / 2, a closed output's), their
  /// weights (curve_weight, crease_weight) count as at most 1: a deviation from the curve costs what the same
  /// distance off the surface does. The output cannot hold those curves and the surface too, and at their
  /// full weights the curves take the vertices the surface needs (the needs: each curve between its corners
  /// and junctions, the fewest of its vertices whose chords keep the rest within the tolerance). >= 0; 1
  /// lowers them only where the curves need more vertices than the output has, a large value (1e9) never.
  /// The default, 1, is the point where the output cannot hold the curves at all (bench/README.md, session 18:
  /// preserve's Hausdorff per cell 0.944x on the corpus table, 0.902x on the PSB's human labels). 0.5 gained a
  /// little more (0.939x, 0.875x) but gave up issue 3's 6-label sphere at 2%, whose boundaries need 104 of its
  /// 192 vertices (boundary kept 1.0 -> 0.37; tests/decimate_test.cpp).
  double curve_vertex_share = 1.0;
  /// A curve vertex where its curve turns more than this (degrees) never moves (see ConstraintOptions).
  double corner_angle_deg = 60.0;
  /// The same for a vertex whose curve edges are seams and nothing else (no region boundary, no crease). A
  /// seam that follows the edges of a coarse smooth mesh zigzags (turns of 60-80 degrees), and as corners its
  /// vertices held the surface back: fuze.obj at 10% had 1.59x the positions-only run's Hausdorff error,
  /// 1.40x at 80. A right angle (a box's chart corner) stays a corner with 10 degrees to spare. Chosen on the
  /// textured assets (bench/README.md, Textured assets, the seam corners); [0, 180].
  double seam_corner_angle_deg = 80.0;
  /// With `preserve`: an edge whose faces' normals differ by more than this (degrees) is a constraint curve too,
  /// kept like a region boundary (its vertices move only along it, its ends and junctions never), so creases the
  /// labels miss or that end inside a region survive; in [0, 180], 180 turns it off. Ignored by other policies.
  /// With optimal placement the two ends of such an edge may also go together to the point the quadrics put on
  /// the crease, its deviation from the input crease part of the error, so a curved crease's chords straddle
  /// it as an unconstrained run's do (a region boundary on smooth surface, or a seam, moves only into a
  /// neighbour).
  double feature_angle_deg = 60.0;
  /// Under every policy: an edge sharper than this (degrees), in a chain of 4 or more such edges, that is not a
  /// constraint curve (without preserve every crease but a seam; under preserve one below feature_angle_deg)
  /// puts constraint planes into its ends' quadrics (GH 1997, 6.2: through the edge, perpendicular to each of its
  /// faces, weighted by crease_plane_weight times its squared length). Its vertices still move freely, but
  /// what takes them off the crease now costs: without the planes a rim's vertex sits where its faces' planes
  /// meet, at no error, wherever chords along the rim cut it (a cylinder at 10% had 1.10x OpenMesh's
  /// Hausdorff error, a CAD part with a drilled hole 1.16x). 180 turns it off.
  double crease_angle_deg = 60.0;
  /// The weight of those planes, >= 0 (0: off). The default, 8, is the curves' (curve_weight); on the corpus
  /// table plain / best peer went 0.689 -> 0.625 with it (4 and 16 within 0.01 of that), and no cell is left
  /// above OpenMesh's (3 before); bench/README.md, Quality on the corpus, session 17, has the run.
  double crease_plane_weight = 8.0;
  double max_normal_angle_deg = 60.0;  ///< no face normal may turn more than this in one collapse; (0, 180]
  /// No face may end further than this (degrees) from its input orientation, in (0, 180]; once no collapse is
  /// legal under this limit it becomes 90 degrees for the rest of the run (a face never faces away from its
  /// input), so the limit shapes the order of the collapses and never the face count reached. The default,
  /// 45, halved plain mode's Hausdorff error against OpenMesh's on the corpus (bench/results/quality.md) by
  /// refusing the slow drift that builds tents and folds across smooth parts; 90 or more turns it off.
  double max_drift_angle_deg = 45.0;
  /// No face may end with its centroid or an edge midpoint farther than this fraction of the bounding-box
  /// diagonal from the input surface, in [0.001, 1], or 0 to turn the check off (a limit far below the faces'
  /// size would only cost passes of refusals before it doubled past them). The quadrics keep a face's corners
  /// near the input, never its interior: without it, faces stretched along a simplified rim or across a slot
  /// end inside or outside the part with every corner on its surface. Once no collapse is legal under the
  /// limit it doubles (again at each such stop, off past the diagonal), so like the drift limit it shapes the
  /// order of the collapses and never the face count reached. A run that stops short of its target all the
  /// same is made again with the limit doubling at most twice (4x the limit), under lock never (lock's early
  /// stop is where its locks stop it): not after collapses far from the surface that gained nothing. Points within the limit of a corner are not
  /// looked up, so on a mesh whose faces stay small it costs no query. The other way round, a vertex that goes
  /// must lie within the limit of the faces around the survivor after the collapse (the quadrics miss a
  /// spike's tip, whose planes all pass through its base); tested only where it was farther than the limit
  /// from the survivor's new place, against those few faces. The default, 1%, was chosen on the
  /// corpus table and the textured assets (bench/README.md, Quality on the corpus, the run of the surface
  /// distance limit).
  double max_surface_distance = 0.01;
  /// When no collapse is legal above the target, remove whole separate parts (connected pieces of the mesh),
  /// smallest bounding box first, until the target is reached: only a part of which every corner, edge
  /// midpoint and centroid lies within max_surface_distance of what remains (a panel on a wall, a window in
  /// a facade, a bolt on a plate), never a part standing on its own, and never the largest. A scene of many
  /// small pieces, which edge collapses cannot reduce, then reaches its target while its shape stays within
  /// the limit. It is the last thing given up: under preserve after the relaxation steps, with attributes
  /// after the hard edges. Off with max_surface_distance 0. DecimateReport::parts_removed says what went.
  bool remove_parts = true;
  /// No collapse may create a face of quality below this, quality = 4 sqrt(3) area / (sum of squared edge
  /// lengths), 1 for an equilateral triangle; in [0, 1). 0 refuses only zero-area faces.
  double min_quality = 0.0;
  DecimateProgress progress;  ///< optional
  /// Threads for costing edges and summing quadrics (the collapses themselves run in order on one thread):
  /// 0 takes OpenMP's default (OMP_NUM_THREADS, else every core), 1 runs serially. The output is the same for
  /// any value. A farm that runs one process per core wants 1.
  int threads = 0;
};

enum class StopReason {
  kTargetReached,   ///< the face target was met
  kErrorBound,      ///< every collapse left would exceed max_error
  kNoLegalCollapse, ///< every edge left is refused by a constraint or a legality check
};

/// What preserve gave up to reach its target (each step is taken only when the one before stopped short with
/// no legal collapse left; see decimate()).
enum class Relaxation {
  kNone,          ///< nothing: every constraint held to the end
  kCreases,       ///< creases that are not region boundaries were no longer kept as curves
  kSmallRegions,  ///< regions under 1% of the area were merged into a neighbour (regions_merged)
};

/// Collapses refused, by reason. A candidate is counted each time it is refused (a refused edge is examined
/// again when its neighbourhood changes), so these are counts of refusals, not of distinct edges.
struct Refusals {
  size_t locked = 0;      ///< lock policy: the edge joins two labels or a locked boundary vertex would move
  size_t boundary = 0;    ///< preserve policy: a boundary vertex would leave its curve, or a corner move
  size_t border = 0;      ///< a mesh border vertex would move (keep_borders), or leave the border
  size_t topology = 0;    ///< link condition: the result would be non-manifold or fold two faces together
  size_t normal_flip = 0; ///< a face normal would turn more than max_normal_angle_deg
  size_t degenerate = 0;  ///< a face would get zero area
  size_t quality = 0;     ///< a face would fall below min_quality
  size_t curve = 0;       ///< a collapse along a border or boundary curve would merge or split that curve
  size_t distance = 0;    ///< a face would end farther than max_surface_distance from the input surface
  size_t total() const {
    return locked + boundary + border + topology + normal_flip + degenerate + quality + curve + distance;
  }
  Refusals& operator+=(const Refusals& o) {
    locked += o.locked, boundary += o.boundary, border += o.border, topology += o.topology;
    normal_flip += o.normal_flip, degenerate += o.degenerate, quality += o.quality, curve += o.curve;
    distance += o.distance;
    return *this;
  }
};

struct DecimateReport {
  size_t faces_before = 0, faces_after = 0, vertices_before = 0, vertices_after = 0;
  size_t target_faces = 0;  ///< the face target applied
  size_t collapses = 0;
  /// Passes of the collapse loop: the first costs every edge, each later one only the edges of the vertices the
  /// previous pass changed; a pass collapses its cheapest edges in cost order, each vertex at most once.
  size_t sweeps = 0;
  double max_error = 0;           ///< largest error of a collapse made, in mesh units (see max_error)
  double max_error_relative = 0;  ///< the same over the bounding-box diagonal
  double diagonal = 0;            ///< the input's bounding-box diagonal
  StopReason stop = StopReason::kTargetReached;
  Refusals refused;
  size_t vertex_kinds[5] = {0, 0, 0, 0, 0};  ///< vertices of each VertexKind, in enum order
  std::vector<int32_t> face_labels;    ///< labels of the output faces (when labels were given)
  std::vector<int32_t> vertex_labels;  ///< labels of the output vertices (when vertex labels were given)
  std::vector<int32_t> source_vertex;  ///< per output vertex: its index in the input
  std::vector<int32_t> source_face;    ///< per output face: the input face it was (faces survive, reshaped)
  std::vector<uint8_t> seam_edges;     ///< per output face: its seam bits (when seams were given)
  Relaxation relaxation = Relaxation::kNone;  ///< preserve: the last constraint it gave up
  size_t regions_merged = 0;  ///< preserve: regions merged into a neighbour (Relaxation::kSmallRegions)
  size_t corners_removed = 0; ///< preserve: input corner vertices (which preserve never moves) not in the output
  /// preserve: input vertices on a region boundary (an edge between faces of two labels) not in the output.
  size_t boundary_vertices_removed = 0;
  /// preserve: how far, over the diagonal, the output's region boundaries end from the input's: the largest
  /// distance of a removed boundary vertex to the output boundary between the same two regions (to the output
  /// segment that replaced its stretch of curve: the two's Hausdorff distance; where no one segment did, to
  /// the nearest output boundary segment between those regions at the stretch's surviving ends). Boundaries a
  /// relaxation step merged away are not measured (regions_merged counts them). 0 when nothing was removed.
  double boundary_deviation = 0;
  /// preserve: the output labels of the regions (ascending) with a boundary that ends further than
  /// curve_tolerance from its input course by that measure, or that lost a stretch of boundary altogether (no
  /// output boundary between the same regions at its ends). Empty when every boundary kept to the tolerance.
  std::vector<int32_t> regions_beyond_tolerance;
  /// preserve: the vertices its curves need to stay within curve_tolerance (DecimateOptions::
  /// curve_vertex_share), counted on the input; and whether that was more than the share, so that their
  /// weights counted as 1.
  size_t curve_vertices_needed = 0;
  bool curve_weights_lowered = false;
  /// With attributes (basin/attribute_transfer.hpp): hard normal edges no longer kept as seams, because the
  /// run could not reach its target with them (0: every seam kept).
  size_t hard_edges_given_up = 0;
  /// With attributes: texture and colour seam edges no longer kept, because with them the run reached its
  /// target only by folding a part in (a collapse error above half the diagonal); their values still count
  /// in the cost, and the output's faces take them from their own side of each input seam.
  size_t texture_seams_given_up = 0;
  /// Separate parts removed to reach the target (DecimateOptions::remove_parts), and their faces then.
  size_t parts_removed = 0, part_faces_removed = 0;
  double seconds_setup = 0, seconds_collapse = 0, seconds_output = 0;
  double seconds() const { return seconds_setup + seconds_collapse + seconds_output; }
};

/// Decimates `mesh` in place (it must have no deleted elements). The output's vertices keep the input's order
/// (the survivors), its faces likewise. Deterministic: the same input and options give the same output, bit
/// for bit. A mesh far smaller or larger than 1 (a bounding-box side outside [2^-64, 2^64], where the
/// quadrics' powers of the coordinates would underflow to 0 or overflow) is decimated scaled by a power of
/// two to a side in [1, 2), which rounds nothing: it gets the collapses the same shape of that size gets, and
/// the output and the report are in its own units. Throws OptionError for an option out of range, labels of
/// the wrong length or a lock/preserve policy without labels; MeshError for a mesh without faces or with a
/// coordinate that is NaN or infinite (or, once so scaled, beyond 1e150 in magnitude: all its points at one
/// place that far out); Cancelled if the progress callback says so.
DecimateReport decimate(Mesh& mesh, const DecimateOptions& options = {});

/// decimate() into `output`, leaving `input` as it is (no copy of it is made, but for a mesh decimated at
/// another scale, above; `output` may be `input`).
DecimateReport decimate(const Mesh& input, Mesh& output, const DecimateOptions& options);

/// Called by decimate_chain with each level: its index, the mesh at that level and the report up to it.
using LevelCallback = std::function<void(size_t level, const Mesh& mesh, const DecimateReport& report)>;

/// Decimates `mesh` through each face count of `targets` (decreasing), handing each level's mesh to
/// `on_level` as the run passes it: one run, each level continuing the collapses of the one before (nested
/// LODs, in not much more time than the deepest level alone); `mesh` ends at the last level, and the report
/// returned is the last level's. The options' ratio and target_faces are not used; the report's source_vertex
/// and source_face name the input's vertices and faces at every level. Throws as decimate(), and OptionError
/// for no targets or targets that are not positive and decreasing.
DecimateReport decimate_chain(Mesh& mesh, const DecimateOptions& options, const std::vector<size_t>& targets,
                              const LevelCallback& on_level);

/// Where decimate_chain builds a level (all but the last): the caller's mesh for level `i`, so that a level
/// is built where it is kept, with no copy. Called once per level, from the thread that builds it.
using LevelMesh = std::function<Mesh&(size_t level)>;

/// decimate_chain from `input` (left as it is, unless it is `output`) into `output`, which ends at the last
/// level; each other level is built into `level_mesh(level)` (empty: into a mesh of the chain's own) and
/// handed to `on_level` there.
DecimateReport decimate_chain(const Mesh& input, Mesh& output, const DecimateOptions& options,
                              const std::vector<size_t>& targets, const LevelMesh& level_mesh,
                              const LevelCallback& on_level);

const char* to_string(StopReason s);
const char* to_string(Relaxation s);
const char* to_string(Placement p);
Placement parse_placement(const std::string& s);  ///< "optimal", "endpoint"; throws OptionError

}  // namespace basin
