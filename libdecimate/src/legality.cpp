// Legality of a collapse: the link condition, the curve rule, then the geometry of every face that moves.
#include "legality.hpp"

#include "basin/internal/bvh.hpp"

#include <algorithm>
#include <cmath>

namespace basin::detail {

void count_refusal(Verdict v, Refusals& refused) {
  switch (v) {
    case Verdict::kTopology:
      ++refused.topology;
      break;
    case Verdict::kCurve:
      ++refused.curve;
      break;
    case Verdict::kFlip:
      ++refused.normal_flip;
      break;
    case Verdict::kDegenerate:
      ++refused.degenerate;
      break;
    case Verdict::kQuality:
      ++refused.quality;
      break;
    case Verdict::kDistance:
      ++refused.distance;
      break;
    case Verdict::kOk:
      break;
  }
}

Legality::Legality(const CollapseMesh& mesh, const BoundaryCurves& curves, InputNormals normals,
                   const DecimateOptions& options, const Mesh& input, double diagonal,
                   const MeshArrays* surface)
    : mesh_(mesh),
      curves_(curves),
      normals_(std::move(normals)),
      min_quality_(options.min_quality),
      input_mesh_(input),
      surface_(surface),
      diagonal_(diagonal),
      max_distance_(options.max_surface_distance * diagonal) {
  cos_max_angle_ = std::cos(options.max_normal_angle_deg * kPi / 180.0);
  cos_max_angle_sq_ = cos_max_angle_ * cos_max_angle_;
  cos_drift_ = std::max(0.0, std::cos(options.max_drift_angle_deg * kPi / 180.0));
  cos_drift_sq_ = cos_drift_ * cos_drift_;
  mark_.assign(mesh.vertex_count(), 0);
  if (max_distance_ > 0) max_distance_sq_ = max_distance_ * max_distance_;
}

bool Legality::relax_drift() {
  if (cos_drift_ <= 0) return false;
  cos_drift_ = cos_drift_sq_ = 0;
  return true;
}

bool Legality::relax_distance() {
  if (!(max_distance_ > 0)) return false;
  if (distance_held_after_ >= 0 && distance_relaxations_ >= distance_held_after_) return false;
  ++distance_relaxations_;
  max_distance_ *= 2;
  if (max_distance_ > diagonal_) max_distance_ = 0;
  max_distance_sq_ = max_distance_ > 0 ? max_distance_ * max_distance_ : kNoLimit;
  return true;
}

uint32_t Legality::next_epoch() {
  if (++epoch_ == 0) {  // wrapped: clear the marks once every 4 billion uses
    std::fill(mark_.begin(), mark_.end(), 0u);
    epoch_ = 1;
  }
  return epoch_;
}

// Whether the face f, with vertex `moved` put at p (and `moved2` at p2), stays a proper triangle: no normal
// turning more than the limit, no zero area, no quality loss below the floor.
Verdict Legality::check_face(int32_t f, int32_t moved, const Vec3& p, int32_t moved2, const Vec3& p2,
                             int32_t survivor) {
  Vec3 o[3], q[3];
  int32_t id[3];
  const int32_t* t = mesh_.corners(f);
  for (int k = 0; k < 3; ++k) {
    const int32_t v = t[k];
    o[k] = mesh_.position(v);
    q[k] = v == moved ? p : v == moved2 ? p2 : o[k];
    id[k] = v == moved || v == moved2 ? survivor : v;
  }
  // Squared lengths throughout: no square root on the common path (this runs for every face around every
  // collapse).
  const Vec3 e1 = sub(q[1], q[0]), e2 = sub(q[2], q[0]), e3 = sub(q[2], q[1]);
  const Vec3 n_new = cross(e1, e2);
  const double nn = dot(n_new, n_new);
  const double s1 = dot(e1, e1), s2 = dot(e2, e2), s3 = dot(e3, e3);
  const double sq_new = s1 + s2 + s3;
  // Quality 2 sqrt(3) |n| / sum of squared edges (1 for an equilateral triangle) below 1e-10: degenerate.
  if (!(sq_new > 0) || 12 * nn < 1e-20 * sq_new * sq_new) return Verdict::kDegenerate;
  const Vec3 n_old = cross(sub(o[1], o[0]), sub(o[2], o[0]));
  const double oo = dot(n_old, n_old);
  if (oo > 0) {
    // The angle between the normals exceeds the limit: dot < cos |n_old| |n_new|, squared by the sign of cos.
    const double d = dot(n_old, n_new), rhs = cos_max_angle_sq_ * oo * nn;
    if (cos_max_angle_ >= 0 ? (d < 0 || d * d < rhs) : (d < 0 && d * d > rhs)) return Verdict::kFlip;
  }
  // Turns of up to the limit could add up over many collapses: a face that has drifted far from its input
  // orientation is the start of a fold, or of a tent across a smooth part whose vertices all stay on their
  // planes (the quadrics do not see a face's interior). Never beyond the drift limit while the run has other
  // collapses, never beyond 90 degrees.
  const double drift = dot(normals_.face[f], n_new);  // |n_new| cos(angle to the input normal)
  if (drift < 0 || drift * drift < cos_drift_sq_ * nn) return Verdict::kFlip;
  // Nor may it face away from the input surface at all three of its corners (a fold across a crease that
  // each single collapse made only a little worse).
  const std::vector<Vec3>& vn = normals_.vertex;
  if (dot(vn[id[0]], n_new) < 0 && dot(vn[id[1]], n_new) < 0 && dot(vn[id[2]], n_new) < 0) {
    return Verdict::kFlip;
  }
  if (min_quality_ > 0) {
    const double quality_new = 2 * std::sqrt(3.0) * std::sqrt(nn) / sq_new;
    if (quality_new < min_quality_) {
      // A face already below the floor may get better, never worse.
      const double sq_old = sub(o[1], o[0]).sqrnorm() + sub(o[2], o[1]).sqrnorm() + sub(o[0], o[2]).sqrnorm();
      const double quality_old = sq_old > 0 ? 2 * std::sqrt(3.0) * std::sqrt(oo) / sq_old : 0;
      if (quality_new < quality_old) return Verdict::kQuality;
    }
  }
  // A face with an edge longer than the distance limit may have points farther than it from every corner:
  // looked up after every face has passed the cheap checks.
  if (std::max({s1, s2, s3}) > max_distance_sq_) far_candidates_.push_back(f);
  return Verdict::kOk;
}

// The quadrics keep a face's corners near the input's planes around them, never its interior: a face
// stretched across a slot, along a simplified rim or over a concave part can end far inside or outside the
// surface with every corner on it (and its normal the input's, so the drift limit does not see it either).
// The points of a face farthest from its corners are its edge midpoints and its centroid; a point within the
// limit of a corner is taken as near (as it is when the corner lies on the input), so only the midpoints of
// edges longer than twice the limit, and the centroid of a face whose corners are all farther than the limit
// from it, are looked up in the input's grid (near_surface.hpp). Small faces, the common case on a fine mesh,
// cost no query. (Half the limit looked up many more points on the scans and refused the same collapses on
// the textured assets.)
bool Legality::far_from_input(int32_t f, int32_t moved, const Vec3& p, int32_t moved2, const Vec3& p2) {
  Vec3 q[3];
  const int32_t* t = mesh_.corners(f);
  for (int k = 0; k < 3; ++k) q[k] = t[k] == moved ? p : t[k] == moved2 ? p2 : mesh_.position(t[k]);
  const double limit_sq = max_distance_sq_;
  Vec3 x[3];
  int n = 0;
  // The edges at the moved corner, each once a collapse (two faces share it): the third edge is as it was,
  // on the input or looked up when it was made (under a limit no larger).
  int m = 0;
  while (t[m] != moved && t[m] != moved2) ++m;
  for (const int k : {(m + 1) % 3, (m + 2) % 3}) {
    if (mark_[t[k]] == edge_epoch_) continue;
    mark_[t[k]] = edge_epoch_;
    if (sub(q[m], q[k]).sqrnorm() > 4 * limit_sq) x[n++] = 0.5 * (q[m] + q[k]);
  }
  const Vec3 c = (q[0] + q[1] + q[2]) / 3.0;
  if (sub(c, q[0]).sqrnorm() > limit_sq && sub(c, q[1]).sqrnorm() > limit_sq &&
      sub(c, q[2]).sqrnorm() > limit_sq) {
    x[n++] = c;
  }
  if (n == 0) return false;
  if (!input_) {
    // The input as it came (the collapse arrays have moved on by now): copied on the first lookup, which a
    // run whose faces stay small never makes.
    MeshArrays a = surface_ ? *surface_ : to_arrays(input_mesh_);
    std::vector<Vec3> positions(a.vertex_count());
    for (size_t v = 0; v < positions.size(); ++v) {
      positions[v] = Vec3(a.positions[3 * v], a.positions[3 * v + 1], a.positions[3 * v + 2]);
    }
    input_ = std::make_unique<NearSurface>(std::move(positions), std::move(a.triangles));
  }
  for (int i = 0; i < n; ++i) {
    if (!input_->within(x[i], max_distance_)) return true;
  }
  return false;
}

Verdict Legality::check(int32_t a, int32_t b, Move move, const Vec3& free_point) {
  // Link condition (Dey et al.; OpenMesh's is_collapse_ok): the vertices adjacent to both ends are exactly
  // the apexes of the faces on the edge, so the collapse keeps the surface a 2-manifold. One walk over a's
  // faces marks its neighbours and finds the faces on the edge; one over b's looks for a common neighbour
  // that is no apex, and for a face of b holding both apexes.
  int32_t shared[2];
  int ns = 0;
  const uint32_t epoch = next_epoch();
  for (int32_t f : mesh_.faces(a)) {
    const int32_t* t = mesh_.corners(f);
    mark_[t[0]] = mark_[t[1]] = mark_[t[2]] = epoch;
    if (t[0] == b || t[1] == b || t[2] == b) {
      if (ns == 2) return Verdict::kTopology;
      shared[ns++] = f;
    }
  }
  if (ns == 0) return Verdict::kTopology;
  const int32_t apex[2] = {mesh_.third(shared[0], a, b), ns == 2 ? mesh_.third(shared[1], a, b) : -1};
  if (ns == 2 && apex[0] == apex[1]) return Verdict::kTopology;
  bool b_holds_apexes = false;
  for (int32_t f : mesh_.faces(b)) {
    const int32_t* t = mesh_.corners(f);
    bool has_a = false;
    int apexes = 0;
    for (int k = 0; k < 3; ++k) {
      const int32_t n = t[k];
      if (n == a) {
        has_a = true;
      } else if (n == apex[0] || n == apex[1]) {
        ++apexes;
      } else if (n != b && mark_[n] == epoch) {
        return Verdict::kTopology;
      }
    }
    if (!has_a && apexes == 2) b_holds_apexes = true;
  }
  if (b_holds_apexes) {
    // A tetrahedron (or a tetrahedral cap) would fold into two coincident faces.
    for (int32_t f : mesh_.faces(a)) {
      if (!mesh_.has_vertex(f, b) && mesh_.has_vertex(f, apex[0]) && mesh_.has_vertex(f, apex[1])) {
        return Verdict::kTopology;
      }
    }
  }
  // Each face removed takes two of its edges, (a, c) and (b, c), into one. If both are on a curve (border or
  // region boundary), the merged edge would join two curve pieces into one or drop a curve: refuse. If at
  // most one is, the merged edge keeps that one's status, so every curve keeps its course.
  for (int i = 0; i < ns; ++i) {
    if (curves_.quick_edge_kind(a, apex[i]) != EdgeKind::kInner &&
        curves_.quick_edge_kind(b, apex[i]) != EdgeKind::kInner) {
      return Verdict::kCurve;
    }
  }
  // Geometry of every face that survives and moves.
  far_candidates_.clear();
  const int32_t moved = move == Move::kBToA ? b : a;
  const int32_t other = move == Move::kBToA ? a : b;
  const Vec3 p = move == Move::kFree ? free_point : mesh_.position(other);
  const int32_t moved2 = move == Move::kFree ? b : -1;
  const int32_t survivor = move == Move::kFree ? a : other;
  for (int32_t f : mesh_.faces(moved)) {
    if (mesh_.has_vertex(f, other)) continue;
    const Verdict v = check_face(f, moved, p, moved2, p, survivor);
    if (v != Verdict::kOk) return v;
  }
  if (moved2 >= 0) {
    for (int32_t f : mesh_.faces(moved2)) {
      if (mesh_.has_vertex(f, moved)) continue;
      const Verdict v = check_face(f, moved, p, moved2, p, survivor);
      if (v != Verdict::kOk) return v;
    }
  }
  // Last, as the dearest: the distance to the input of the moved faces large enough to need it.
  if (!far_candidates_.empty()) edge_epoch_ = next_epoch();
  for (int32_t f : far_candidates_) {
    if (far_from_input(f, moved, p, moved2, p)) return Verdict::kDistance;
  }
  // And the other way round: the surface a vertex that goes stood for must stay within the limit of the new
  // faces. The quadrics miss a spike's tip, whose planes all pass through its base: collapsed into the base
  // it costs almost nothing and takes the spike. Where the vertex was farther than the limit from the
  // survivor's new place, its place is tested against the faces around the survivor.
  if (max_distance_ > 0) {
    for (const int32_t v : {moved, moved2}) {
      if (v < 0) continue;
      const Vec3& x = mesh_.position(v);
      if (sub(x, p).sqrnorm() > max_distance_sq_ && !near_new_faces(x, a, b, moved, moved2, p)) {
        return Verdict::kDistance;
      }
    }
  }
  return Verdict::kOk;
}

bool Legality::near_new_faces(const Vec3& x, int32_t a, int32_t b, int32_t moved, int32_t moved2,
                              const Vec3& p) const {
  for (const int32_t v : {a, b}) {
    for (int32_t f : mesh_.faces(v)) {
      if (mesh_.has_vertex(f, a) && mesh_.has_vertex(f, b)) continue;  // on the edge: it dies
      const int32_t* t = mesh_.corners(f);
      Vec3 q[3];
      for (int k = 0; k < 3; ++k) q[k] = t[k] == moved || t[k] == moved2 ? p : mesh_.position(t[k]);
      if (sub(closest_point_on_triangle(x, q[0], q[1], q[2]), x).sqrnorm() <= max_distance_sq_) return true;
    }
  }
  return false;
}

}  // namespace basin::detail
