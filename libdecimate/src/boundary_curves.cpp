// Curves on the live mesh: neighbours along a curve, the exact deviation of a curve collapse, and the record
// of the input vertices each curve segment replaced.
#include "boundary_curves.hpp"

#include <algorithm>
#include <limits>
#include <utility>

namespace basin::detail {

namespace {

uint64_t segment_key(int32_t u, int32_t v) {
  return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
}

}  // namespace

BoundaryCurves::BoundaryCurves(const CollapseMesh& mesh, Constraints constraints)
    : mesh_(mesh), c_(std::move(constraints)) {
  // Only a crease edge's ends move off their input places (can_merge_along).
  if (c_.face_feature.empty() ||
      std::find(c_.vertex_kind.begin(), c_.vertex_kind.end(), VertexKind::kBoundary) == c_.vertex_kind.end()) {
    return;
  }
  input_.resize(mesh.vertex_count());
  for (size_t v = 0; v < input_.size(); ++v) input_[v] = mesh.position(static_cast<int32_t>(v));
}

int32_t BoundaryCurves::other_curve_neighbour(int32_t v, int32_t w, EdgeKind ek) const {
  for (int32_t f : mesh_.faces(v)) {
    const int32_t* t = mesh_.corners(f);
    for (int k = 0; k < 3; ++k) {
      const int32_t n = t[k];
      if (n != v && n != w && edge_kind(v, n) == ek) return n;
    }
  }
  return -1;
}

const std::vector<int32_t>* BoundaryCurves::removed_between(int32_t u, int32_t v) const {
  const auto it = removed_.find(segment_key(u, v));
  return it == removed_.end() ? nullptr : &it->second;
}

// Exactly the largest distance of the input vertices between x and w to the chord w-x (x: v's other curve
// neighbour). The input curve there is the polyline through their input positions, and a point's distance to a
// segment is convex along a straight piece of that polyline, largest at its vertices.
double BoundaryCurves::chord_deviation(int32_t v, int32_t w, int32_t x) const {
  if (x < 0) return 0;
  const Vec3 &pw = mesh_.position(w), &px = mesh_.position(x);
  double dev = segment_distance(input_position(v), pw, px);
  for (const int32_t u : {x, w}) {
    if (const auto* r = removed_between(v, u)) {
      for (int32_t p : *r) dev = std::max(dev, segment_distance(input_position(p), pw, px));
    }
  }
  return dev;
}

double BoundaryCurves::free_deviation(int32_t a, int32_t b, const Vec3& p, EdgeKind ek) const {
  const int32_t x = other_curve_neighbour(a, b, ek), y = other_curve_neighbour(b, a, ek);
  if (x < 0 || y < 0 || x == y) return std::numeric_limits<double>::infinity();
  const Vec3 &px = mesh_.position(x), &py = mesh_.position(y);
  auto dist = [&](const Vec3& q) { return std::min(segment_distance(q, px, p), segment_distance(q, p, py)); };
  double dev = std::max(dist(input_position(a)), dist(input_position(b)));
  for (const auto& [u, v] : {std::pair{x, a}, std::pair{a, b}, std::pair{b, y}}) {
    if (const auto* r = removed_between(u, v)) {
      for (int32_t q : *r) dev = std::max(dev, dist(input_position(q)));
    }
  }
  return dev;
}

void BoundaryCurves::record_free_curve_collapse(int32_t gone, int32_t keep, int32_t x, int32_t y,
                                                const Vec3& p) {
  std::vector<int32_t> all{keep, gone};
  for (const auto& [u, v] : {std::pair{x, keep}, std::pair{keep, gone}, std::pair{gone, y}}) {
    const auto it = removed_.find(segment_key(u, v));
    if (it == removed_.end()) continue;
    all.insert(all.end(), it->second.begin(), it->second.end());
    removed_.erase(it);
  }
  const Vec3 &px = mesh_.position(x), &py = mesh_.position(y);
  std::vector<int32_t> first, second;
  for (const int32_t q : all) {
    const Vec3& at = input_position(q);
    (segment_distance(at, px, p) <= segment_distance(at, p, py) ? first : second).push_back(q);
  }
  if (!first.empty()) removed_[segment_key(x, keep)] = std::move(first);
  if (!second.empty()) removed_[segment_key(keep, y)] = std::move(second);
}

void BoundaryCurves::record_curve_collapse(int32_t v, int32_t w, int32_t x) {
  if (x < 0) return;
  std::vector<int32_t> between;
  for (const int32_t u : {x, w}) {
    const auto it = removed_.find(segment_key(v, u));
    if (it == removed_.end()) continue;
    between.insert(between.end(), it->second.begin(), it->second.end());
    removed_.erase(it);
  }
  between.push_back(v);
  removed_[segment_key(x, w)] = std::move(between);
}

void BoundaryCurves::set_bit_across(std::vector<uint8_t>& bits, int32_t u, int32_t v, int32_t not_f, bool on) {
  for (int32_t g : mesh_.faces(u)) {
    if (g == not_f || !mesh_.has_vertex(g, v)) continue;
    const uint8_t bit = mesh_.edge_bit(g, u, v);
    bits[g] = static_cast<uint8_t>(on ? bits[g] | bit : bits[g] & ~bit);
  }
}

void BoundaryCurves::merge_bits(std::vector<uint8_t>& bits, int32_t gone, int32_t keep) {
  if (bits.empty()) return;
  // A dying face (gone, keep, c) merges its edges (gone, c) and (keep, c) into one: the faces across them
  // become neighbours, and the merged edge is a feature (seam) if either was (legality allows at most one
  // curve). The faces of an edge agree on its bit (classify sets it per edge, and this keeps it so), so an
  // edge whose bit is already the merged one has nothing to change across it: most dying faces have no bit.
  for (int32_t f : mesh_.faces(gone)) {
    if (bits[f] == 0 || !mesh_.has_vertex(f, keep)) continue;
    const int32_t c = mesh_.third(f, gone, keep);
    const uint8_t on_gone = bits[f] & mesh_.edge_bit(f, gone, c), on_keep = bits[f] & mesh_.edge_bit(f, keep, c);
    if ((on_gone != 0) == (on_keep != 0)) continue;
    if (on_gone) {
      set_bit_across(bits, keep, c, f, true);
    } else {
      set_bit_across(bits, gone, c, f, true);
    }
  }
}

void BoundaryCurves::merge_features(int32_t gone, int32_t keep) {
  merge_bits(c_.face_feature, gone, keep);
  merge_bits(c_.face_seam, gone, keep);
}

}  // namespace basin::detail
