#pragma once
// What the decimator may do to each vertex and edge, computed once from labels and mesh borders (constraints as
// data: the collapse loop only reads these kinds and the rule table below; it knows nothing of where labels came
// from). The paper's 5.6: "reduction was not allowed across region boundaries".
#include <cstdint>
#include <string>
#include <vector>

#include "basin/mesh.hpp"

namespace basin {

/// How region boundaries (edges whose two faces, or whose two endpoints, carry different labels) are treated.
enum class BoundaryPolicy {
  kNone,      ///< labels are carried along but constrain nothing
  kLock,      ///< the paper: an edge joining two labels never collapses; with face labels no boundary vertex moves
  kPreserve,  ///< boundary vertices move only along their boundary curve; corners of 3+ regions never move
};

/// What a vertex may do. Kinds are invariant under every collapse the rule table allows.
enum class VertexKind : uint8_t {
  kInterior,  ///< moves anywhere (free placement with another interior vertex, or into any neighbour)
  kBorder,    ///< on a mesh border that may be simplified: moves only along a border edge into its neighbour
  kBoundary,  ///< on one region boundary curve (two labels, two boundary edges): moves only along that curve
  kCorner,    ///< where 3+ regions meet, a curve ends, turns sharply or meets a mesh border: never moves
  kLocked,    ///< never moves (a kept mesh border, a lock-policy boundary, a non-manifold vertex)
};

/// The kind of edge between the moving vertex and its target.
enum class EdgeKind : uint8_t {
  kInner,     ///< two faces of one label (or no labels)
  kBorder,    ///< one face: a mesh border edge
  kBoundary,  ///< two faces of different labels, or (vertex labels) two endpoints of different labels, or
              ///< (preserve) a feature edge sharper than the feature angle
};

/// The rule table: may a vertex of kind `moving` collapse into its neighbour of kind `target` along an edge of
/// kind `edge` (the target stays where it is)? An interior vertex may go anywhere; a border or boundary vertex
/// only along an edge of its own curve; corners and locked vertices never.
constexpr bool can_move(VertexKind moving, VertexKind /*target*/, EdgeKind edge) {
  switch (moving) {
    case VertexKind::kInterior: return edge == EdgeKind::kInner;
    case VertexKind::kBorder: return edge == EdgeKind::kBorder;
    case VertexKind::kBoundary: return edge == EdgeKind::kBoundary;
    default: return false;
  }
}

/// May both endpoints move to a new point (optimal or midpoint placement)? Only two interior vertices.
constexpr bool can_merge_freely(VertexKind a, VertexKind b, EdgeKind edge) {
  return a == VertexKind::kInterior && b == VertexKind::kInterior && edge == EdgeKind::kInner;
}

/// Inputs of classification. At most one of the label vectors is used (face labels win).
struct ConstraintOptions {
  BoundaryPolicy policy = BoundaryPolicy::kNone;
  std::vector<int32_t> face_labels;    ///< one label per face (any integers), or empty
  std::vector<int32_t> vertex_labels;  ///< one label per vertex, or empty
  bool keep_borders = true;            ///< mesh border vertices never move
  /// A curve vertex (border or boundary) where the curve turns by more than this (degrees) is a corner: the
  /// curve's own geometric corners stay, even where labels put the junction of three regions a ring away. Under
  /// preserve a region boundary's turn is measured over three curve edges each way, and only where it turns
  /// more than at its two neighbours: a boundary that follows mesh edges zigzags on an irregular triangulation.
  double corner_angle_deg = 60.0;
  /// The same for a vertex whose curve edges are seams and nothing else (no region boundary, no crease).
  double seam_corner_angle_deg = 80.0;
  /// Under preserve: an edge whose two faces' normals differ by more than this (degrees) is a constraint curve
  /// like a region boundary (a crease the labels may miss, or one that ends inside a region); 180 turns it off.
  double feature_angle_deg = 60.0;
  /// Under every policy: an edge sharper than this (degrees), in a chain of such edges long enough to be a
  /// crease, and not a constraint curve (a feature edge under preserve, a seam), is marked in
  /// Constraints::face_crease; 180 turns it off.
  double crease_angle_deg = 60.0;
  /// Seam edges, whatever the policy: per face, bit k set when the edge from its k-th to its (k+1)-th corner (in
  /// OpenMesh's face-vertex order) is a seam, an interior edge where per-corner attributes (texture
  /// coordinates, normals) part. A seam is a constraint curve like a region boundary under preserve (its
  /// vertices move only along it, its ends, junctions and sharp turns never), so both sides are simplified
  /// together and the attributes never tear. A bit on either face of an edge makes it a seam; bits on border
  /// edges are ignored (borders are curves already). Empty: no seams.
  std::vector<uint8_t> seam_edges;
  /// Threads for the passes over every face and edge (0: OpenMP's default); the result is the same for any.
  int threads = 0;
  /// Whether to fill Constraints::edge_rule (a pass over every edge; the collapse loop does not read it, so
  /// decimate() turns it off).
  bool edge_rules = true;
};

struct Constraints {
  std::vector<VertexKind> vertex_kind;  ///< per vertex
  /// Per face: the label that travels with the face (the given face labels, or, for vertex labels, the label two
  /// or three of its corners share, else its smallest corner label). Empty without labels.
  std::vector<int32_t> face_label;
  std::vector<int32_t> vertex_label;  ///< per vertex (the given vertex labels), or empty
  /// Whether face labels make boundary edges (lock and preserve); with kNone they only travel with the faces.
  bool face_boundaries = false;
  /// Lock policy with vertex labels: an edge whose endpoints carry different labels never collapses (5.6).
  bool lock_vertex_labels = false;
  /// Per mesh edge (OpenMesh edge order): bit 0 "from-vertex of halfedge 0 may move into its to-vertex", bit 1
  /// the reverse, bit 2 "both may move to a new point". The collapse loop derives the same rule for the edges it
  /// creates from the kinds and the rule table; this mask is the stage output tests check. Empty when
  /// ConstraintOptions::edge_rules is off.
  std::vector<uint8_t> edge_rule;
  /// Per face (preserve with feature edges): bit k set when the edge from its k-th to its (k+1)-th corner (in
  /// OpenMesh's face-vertex order) is sharper than the feature angle. Empty when there is none.
  std::vector<uint8_t> face_feature;
  /// Per face: the same bits for the seams (ConstraintOptions::seam_edges, on both faces of each seam edge).
  /// Empty when there is none.
  std::vector<uint8_t> face_seam;
  /// Per face: the same bits for the creases that are not constraint curves (ConstraintOptions::
  /// crease_angle_deg): their vertices move freely, and the decimator holds them with constraint planes.
  /// Empty when there is none.
  std::vector<uint8_t> face_crease;
  size_t count(VertexKind k) const;
};

enum : uint8_t { kMoveFromTo = 1, kMoveToFrom = 2, kMoveBoth = 4 };

/// Classifies every vertex and edge of `mesh` (no deleted elements). Throws OptionError for labels of the wrong
/// length or a lock/preserve policy without labels.
Constraints classify(const Mesh& mesh, const ConstraintOptions& options);

/// The labels per face that vertex labels (one per vertex) give, as classify() gives them
/// (Constraints::face_label): the label two or three of a face's corners share, else its smallest corner
/// label. Throws OptionError for labels of the wrong length.
std::vector<int32_t> face_labels_from_vertices(const Mesh& mesh, const std::vector<int32_t>& vertex_labels);

const char* to_string(BoundaryPolicy p);
const char* to_string(VertexKind k);
/// "none", "lock", "preserve"; throws OptionError otherwise.
BoundaryPolicy parse_boundary_policy(const std::string& s);

}  // namespace basin
