// Concavity heights for part segmentation. People cut shapes into parts along concave creases and folds (the
// "minima rule" of perception research: part boundaries follow lines of negative minimum principal
// curvature), so a height that is zero on convex surface and high where the surface folds inwards makes the
// watershed's basins the parts and its ridges their boundaries. Whether a fold is concave depends on which
// side is outside, so the faces' orientation is checked per connected component first.
#include <algorithm>
#include <cmath>

#include "basin/curvature.hpp"
#include "basin/parts.hpp"
#include "ring_fit.hpp"

namespace basin {

namespace {

constexpr double kPi = 3.14159265358979323846;

Vec3 centroid(const Topology& t, int32_t f) {
  return (t.position[t.tri[3 * f]] + t.position[t.tri[3 * f + 1]] + t.position[t.tri[3 * f + 2]]) / 3.0;
}

// Exterior angle of edge e when it is concave with respect to the outward normals, else 0. Two faces meeting
// at a convex edge have normals that diverge along the line joining their centroids ((n1 - n0) . (c1 - c0)
// > 0, as on a sphere); at a concave edge they converge.
double concave_angle(const Topology& t, const std::vector<int8_t>& sign, int32_t e) {
  const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
  if (f0 < 0 || f1 < 0 || !(t.edge_angle(e) > 0)) return 0.0;
  const Vec3 dn = t.face_normal[f1] * double(sign[f1]) - t.face_normal[f0] * double(sign[f0]);
  return OpenMesh::dot(dn, centroid(t, f1) - centroid(t, f0)) < 0 ? t.edge_angle(e) : 0.0;
}

// The concave edge's angle over the distance between its face centroids (the normal curvature across it),
// the distance floored at half the edge length as raw_edge_height does for kTotal.
double concave_crease_curvature(const Topology& t, const std::vector<int8_t>& sign, int32_t e) {
  const double a = concave_angle(t, sign, e);
  if (a == 0) return 0.0;
  const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
  const Vec3 d = t.position[t.edge_vertex[2 * e]] - t.position[t.edge_vertex[2 * e + 1]];
  const double dist = std::max((centroid(t, f0) - centroid(t, f1)).norm(), 0.5 * d.norm());
  return dist > 0 ? a / dist : 0.0;
}

// max(0, -k_min) at v, k_min the smaller principal curvature (convex positive) of the quadric
// z = a x^2 + b xy + c y^2 + d x + e y fitted by least squares to v's 2-ring in a frame whose z axis is the
// outward area-weighted vertex normal: the fit of kTotal, read for its principal curvatures instead of
// their root sum of squares. As for kTotal, a vertex off a crease does not gather across it.
class ConcaveFit {
 public:
  ConcaveFit(const Topology& t, const std::vector<int8_t>& sign, const std::vector<char>& feature)
      : t_(t), sign_(sign), fit_(t, feature) {}

  // concave[v] = max(0, -k_min) for v in [begin, end), and convex[v] = max(0, k_max) (the other principal
  // curvature's convex part) if `convex` is given; vertices without a fit are left as they are (zero).
  void heights(int32_t begin, int32_t end, double* concave, double* convex) {
    auto normal = [&](int32_t v) { return detail::area_weighted_normal(t_, v, sign_.data()); };
    fit_.fit_range(begin, end, normal, [&](int32_t v, const detail::RingCurvature& c) {
      // With the normal along +z a convex cap bends towards -z, so H is negative there; the convex-positive
      // principal curvatures are -(H -+ sqrt(H^2 - K)), and -k_min = H + sqrt(H^2 - K).
      const double root = std::sqrt(std::max(0.0, c.H * c.H - c.K));
      const double cc = (c.H + root) * c.inv_scale;
      concave[v] = std::isfinite(cc) ? std::max(0.0, cc) : 0.0;
      if (convex && std::isfinite(root - c.H)) convex[v] = std::max(0.0, (root - c.H) * c.inv_scale);
    });
  }

 private:
  const Topology& t_;
  const std::vector<int8_t>& sign_;
  detail::RingQuadricFit fit_;
};

}  // namespace

std::vector<int8_t> outward_face_sign(const Topology& t) {
  // Components of faces joined across edges, found by a stack-based flood fill; per component, whether it
  // has a border edge and its signed volume (sum of p0 . (p1 x p2) / 6, taken relative to one of its
  // vertices, which leaves a closed surface's volume unchanged and keeps the products small).
  std::vector<int8_t> sign(t.face_count, 1);
  std::vector<int32_t> component(t.face_count, -1), stack, members;
  for (int32_t seed = 0; seed < t.face_count; ++seed) {
    if (component[seed] >= 0) continue;
    component[seed] = seed;
    stack.assign(1, seed);
    members.clear();
    bool closed = true;
    const Vec3 origin = t.position[t.tri[3 * seed]];
    double volume6 = 0;
    while (!stack.empty()) {
      const int32_t f = stack.back();
      stack.pop_back();
      members.push_back(f);
      const Vec3 a = t.position[t.tri[3 * f]] - origin, b = t.position[t.tri[3 * f + 1]] - origin,
                 c = t.position[t.tri[3 * f + 2]] - origin;
      volume6 += OpenMesh::dot(a, OpenMesh::cross(b, c));
      for (int k = 0; k < 3; ++k) {
        const int32_t e = t.face_edge[3 * f + k];
        const int32_t g = t.edge_face[2 * e] == f ? t.edge_face[2 * e + 1] : t.edge_face[2 * e];
        if (g < 0) {
          closed = false;
        } else if (component[g] < 0) {
          component[g] = seed;
          stack.push_back(g);
        }
      }
    }
    if (closed && volume6 < 0) {
      for (int32_t f : members) sign[f] = -1;
    }
  }
  return sign;
}

std::vector<double> concave_edge_height(const Topology& t, HeightKind kind) {
  const std::vector<int8_t> sign = outward_face_sign(t);
  std::vector<double> h(t.edge_count, 0.0);
  const bool dihedral = kind == HeightKind::kConcaveDihedral;
  for (int32_t e = 0; e < t.edge_count; ++e) {
    h[e] = dihedral ? concave_angle(t, sign, e) : concave_crease_curvature(t, sign, e);
  }
  return h;
}

std::vector<double> concave_vertex_height(const Topology& t, HeightKind kind, double feature_angle_deg) {
  return concave_vertex_height(t, kind, feature_angle_deg, feature_vertices(t, feature_angle_deg));
}

std::vector<double> concave_vertex_height(const Topology& t, HeightKind kind, double feature_angle_deg,
                                          const std::vector<char>& feature) {
  const std::vector<int8_t> sign = outward_face_sign(t);
  std::vector<double> h(t.vertex_count, 0.0);
  auto raise_ends = [&](int32_t e, double value) {
    double& h0 = h[t.edge_vertex[2 * e]];
    double& h1 = h[t.edge_vertex[2 * e + 1]];
    h0 = std::max(h0, value);
    h1 = std::max(h1, value);
  };
  if (kind == HeightKind::kConcaveDihedral) {
    for (int32_t e = 0; e < t.edge_count; ++e) raise_ends(e, concave_angle(t, sign, e));
    return h;
  }
  const int32_t chunk = detail::fit_chunk(t.vertex_count);
#pragma omp parallel if (t.vertex_count > detail::kParallelMinFits)
  {
    ConcaveFit fit(t, sign, feature);  // one per thread: it keeps a per-vertex stamp array
#pragma omp for schedule(dynamic)
    for (int32_t lo = 0; lo < t.vertex_count; lo += chunk) {
      fit.heights(lo, std::min(t.vertex_count, lo + chunk), h.data(), nullptr);
    }
  }
  // A quadric fitted across a sharp concave crease underestimates it; its vertices take at least the crease's
  // own curvature (as kTotal does for every crease).
  const double limit = feature_angle_deg * kPi / 180.0;
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (t.edge_angle(e) > limit) raise_ends(e, concave_crease_curvature(t, sign, e));
  }
  return h;
}

ConcaveHeights concave_heights_with_scales(const Topology& t, double feature_angle_deg) {
  const std::vector<int8_t> sign = outward_face_sign(t);
  const std::vector<char> feature = feature_vertices(t, feature_angle_deg);
  ConcaveHeights out;
  out.height.assign(t.vertex_count, 0.0);
  std::vector<double> convex(t.vertex_count, 0.0);
  const int32_t chunk = detail::fit_chunk(t.vertex_count);
#pragma omp parallel if (t.vertex_count > detail::kParallelMinFits)
  {
    ConcaveFit fit(t, sign, feature);
#pragma omp for schedule(dynamic)
    for (int32_t lo = 0; lo < t.vertex_count; lo += chunk) {
      fit.heights(lo, std::min(t.vertex_count, lo + chunk), out.height.data(), convex.data());
    }
  }
  // Creases as in concave_vertex_height; a convex crease's curvature goes to the convex side.
  const double limit = feature_angle_deg * kPi / 180.0;
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (!(t.edge_angle(e) > limit)) continue;
    const double c = concave_crease_curvature(t, sign, e);
    std::vector<double>& side = c > 0 ? out.height : convex;
    const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
    double value = c;
    if (c == 0 && f0 >= 0 && f1 >= 0) {
      const Vec3 d = t.position[t.edge_vertex[2 * e]] - t.position[t.edge_vertex[2 * e + 1]];
      const double dist = std::max((centroid(t, f0) - centroid(t, f1)).norm(), 0.5 * d.norm());
      value = dist > 0 ? t.edge_angle(e) / dist : 0.0;
    }
    for (int k = 0; k < 2; ++k) {
      double& h = side[t.edge_vertex[2 * e + k]];
      h = std::max(h, value);
    }
  }
  out.concave_scale = robust_max(out.height);
  out.convex_scale = robust_max(convex);
  return out;
}

}  // namespace basin
