#pragma once
// The decimator's constraint stage: which edges of the live mesh are curves (mesh borders, region boundaries,
// feature edges) and how far a collapse along a curve takes it from its input course. It owns the
// classification (basin/constraints.hpp) and keeps its per-face feature bits and the record of what each
// curve segment stands for true as collapses go.
#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "basin/constraints.hpp"
#include "collapse_mesh.hpp"

namespace basin::detail {

/// The distance of p to the segment a-b.
inline double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l = ab.sqrnorm();
  const double t = l > 0 ? std::clamp(dot(p - a, ab) / l, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

class BoundaryCurves {
 public:
  BoundaryCurves(const CollapseMesh& mesh, Constraints constraints);

  const Constraints& constraints() const { return c_; }
  VertexKind kind(int32_t v) const { return c_.vertex_kind[v]; }

  EdgeKind edge_kind(int32_t u, int32_t v) const {
    if (c_.lock_vertex_labels && c_.vertex_label[u] != c_.vertex_label[v]) return EdgeKind::kBoundary;
    int32_t f[2];
    const int n = mesh_.edge_faces(u, v, f);
    if (n == 1) return EdgeKind::kBorder;
    if (n == 2 && c_.face_boundaries && c_.face_label[f[0]] != c_.face_label[f[1]])
      return EdgeKind::kBoundary;
    if (n == 2 && !c_.face_feature.empty() && (c_.face_feature[f[0]] & mesh_.edge_bit(f[0], u, v))) {
      return EdgeKind::kBoundary;
    }
    if (n == 2 && !c_.face_seam.empty() && (c_.face_seam[f[0]] & mesh_.edge_bit(f[0], u, v))) {
      return EdgeKind::kBoundary;
    }
    return EdgeKind::kInner;
  }
  /// edge_kind without looking for the faces where it can: a border, boundary or feature edge has curve,
  /// corner or locked vertices at both ends (classify() makes it so, and collapses keep it: an interior
  /// vertex's edges lie between faces of one label and carry no feature bit), so an edge with an interior end
  /// is inner unless vertex labels lock it.
  EdgeKind quick_edge_kind(int32_t u, int32_t v) const {
    if (c_.vertex_kind[u] != VertexKind::kInterior && c_.vertex_kind[v] != VertexKind::kInterior) {
      return edge_kind(u, v);
    }
    return c_.lock_vertex_labels && c_.vertex_label[u] != c_.vertex_label[v] ? EdgeKind::kBoundary
                                                                             : EdgeKind::kInner;
  }
  /// Whether edge (u, v) is a feature edge (sharper than feature_angle_deg under preserve).
  bool is_feature_edge(int32_t u, int32_t v) const {
    if (c_.face_feature.empty()) return false;
    for (int32_t f : mesh_.faces(u)) {
      if (mesh_.has_vertex(f, v)) return (c_.face_feature[f] & mesh_.edge_bit(f, u, v)) != 0;
    }
    return false;
  }

  /// Whether edge (u, v) is a seam (ConstraintOptions::seam_edges).
  bool is_seam_edge(int32_t u, int32_t v) const {
    if (c_.face_seam.empty()) return false;
    for (int32_t f : mesh_.faces(u)) {
      if (mesh_.has_vertex(f, v)) return (c_.face_seam[f] & mesh_.edge_bit(f, u, v)) != 0;
    }
    return false;
  }

  /// v's other neighbour along the curve of kind `ek` through v and w (-1 if none).
  int32_t other_curve_neighbour(int32_t v, int32_t w, EdgeKind ek) const;
  /// How far the input curve through v ends from the chord that replaces v's two segments when v moves into w
  /// along a curve of kind `ek`.
  double curve_deviation(int32_t v, int32_t w, EdgeKind ek) const {
    return chord_deviation(v, w, other_curve_neighbour(v, w, ek));
  }
  /// v moved into w along the curve x - v - w: the new segment x-w stands for all the input vertices between.
  void record_curve_collapse(int32_t v, int32_t w, int32_t x);

  /// Whether the two ends of a crease edge may both move to a new point on its collapse (free_deviation
  /// measures it): both kBoundary, the edge a feature edge (sharper than feature_angle_deg) and not a seam. On
  /// a crease the two sides' planes hold the quadric's minimiser to the crease; a region boundary on smooth
  /// surface, or a seam, has only its constraint planes and would slide off its course.
  bool can_merge_along(int32_t a, int32_t b, EdgeKind ek) const {
    return !input_.empty() && ek == EdgeKind::kBoundary && c_.vertex_kind[a] == VertexKind::kBoundary &&
           c_.vertex_kind[b] == VertexKind::kBoundary && is_feature_edge(a, b) && !is_seam_edge(a, b);
  }
  /// The largest distance of the input curve between a's and b's other curve neighbours (x - a - b - y) to
  /// the two segments x-p, p-y that replace it when a and b both go to p; infinity where the curve is a loop of
  /// three or has no such neighbours.
  double free_deviation(int32_t a, int32_t b, const Vec3& p, EdgeKind ek) const;
  /// a and b went to p along the curve x - a - b - y, b gone, a kept: the segments x-a and a-y stand for the
  /// input curve vertices between, each for those nearer to it.
  void record_free_curve_collapse(int32_t gone, int32_t keep, int32_t x, int32_t y, const Vec3& p);
  /// Before `gone` collapses into `keep`: each dying face's two merging edges pass their feature and seam bits
  /// on.
  void merge_features(int32_t gone, int32_t keep);

 private:
  double chord_deviation(int32_t v, int32_t w, int32_t x) const;
  /// The input curve vertices removed from between curve neighbours u and v (empty if none).
  const std::vector<int32_t>* removed_between(int32_t u, int32_t v) const;
  void merge_bits(std::vector<uint8_t>& bits, int32_t gone, int32_t keep);
  void set_bit_across(std::vector<uint8_t>& bits, int32_t u, int32_t v, int32_t not_f, bool on);

  /// A curve vertex's input position: where the input curve passes (the ends of a crease edge that went to
  /// a new point together have left it).
  const Vec3& input_position(int32_t v) const { return input_.empty() ? mesh_.position(v) : input_[v]; }

  const CollapseMesh& mesh_;
  Constraints c_;
  std::vector<Vec3> input_;  ///< every vertex's input position; empty without crease vertices (nothing moves)
  /// Per curve segment (segment_key of its ends): the input curve vertices collapsed away between its ends.
  std::unordered_map<uint64_t, std::vector<int32_t>> removed_;
};

}  // namespace basin::detail
