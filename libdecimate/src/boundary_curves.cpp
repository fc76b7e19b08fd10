// Curves on the live mesh: neighbours along a curve, the exact deviation of a curve collapse, and the record
// of the input vertices each curve segment replaced.
#include "boundary_curves.hpp"

#include <algorithm>

namespace basin::detail {

namespace {

uint64_t segment_key(int32_t u, int32_t v) {
  return (static_cast<uint64_t>(std::min(u, v)) << 32) | static_cast<uint32_t>(std::max(u, v));
}

}  // namespace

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
// neighbour). Curve vertices never move, so the input curve there is the polyline through them, and a point's
// distance to a segment is convex along a straight piece of that polyline, largest at its vertices.
double BoundaryCurves::chord_deviation(int32_t v, int32_t w, int32_t x) const {
  if (x < 0) return 0;
  const Vec3 &pw = mesh_.position(w), &px = mesh_.position(x);
  double dev = segment_distance(mesh_.position(v), pw, px);
  for (const int32_t u : {x, w}) {
    if (const auto* r = removed_between(v, u)) {
      for (int32_t p : *r) dev = std::max(dev, segment_distance(mesh_.position(p), pw, px));
    }
  }
  return dev;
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
