#include "basin/curvature.hpp"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <functional>

#include "point_defect.hpp"
#include "ring_fit.hpp"
#include "basin/internal/memory.hpp"
#include "basin/internal/threads.hpp"

namespace basin {

namespace {

constexpr double kPi = 3.14159265358979323846;
[[maybe_unused]] constexpr int32_t kParallelMin = kParallelMinElements;  // unused without OpenMP

// Largest eigenvalue of the covariance of the face normals around v (eqs. 4-7, 1/N normalisation).
double covariance_height(const Topology& t, int32_t v) {
  const int32_t b = t.vf_offset[v], e = t.vf_offset[v + 1];
  const int n = e - b;
  if (n < 2) return 0.0;
  Vec3 mean(0, 0, 0);
  for (int32_t i = b; i < e; ++i) mean += t.face_normal[t.vf[i]];
  mean /= n;
  Eigen::Matrix3d c = Eigen::Matrix3d::Zero();
  for (int32_t i = b; i < e; ++i) {
    const Vec3 d = t.face_normal[t.vf[i]] - mean;
    const Eigen::Vector3d dv(d[0], d[1], d[2]);
    c.noalias() += dv * dv.transpose();
  }
  c /= n;
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es;
  es.computeDirect(c, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()[2]);
}

// The floor of the crease lines spares point defects (point_defect.hpp).
using detail::kMinCreaseVertices;

// Per edge: 1 for an edge sharper than `limit` whose connected set of sharp edges spans at least
// kMinCreaseVertices vertices.
std::vector<char> crease_line_edges(const Topology& t, double limit) {
  std::vector<int32_t> parent(t.vertex_count);
  for (int32_t v = 0; v < t.vertex_count; ++v) parent[v] = v;
  auto find = [&](int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> sharp(t.edge_count, 0), on_sharp(t.vertex_count, 0);
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (t.edge_angle(e) <= limit) continue;
    sharp[e] = 1;
    const int32_t a = t.edge_vertex[2 * e], b = t.edge_vertex[2 * e + 1];
    on_sharp[a] = on_sharp[b] = 1;
    parent[find(a)] = find(b);
  }
  std::vector<int32_t> size(t.vertex_count, 0);
  for (int32_t v = 0; v < t.vertex_count; ++v) {
    if (on_sharp[v]) ++size[find(v)];
  }
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (sharp[e]) sharp[e] = size[find(t.edge_vertex[2 * e])] >= kMinCreaseVertices;
  }
  return sharp;
}

}  // namespace

std::vector<char> feature_vertices(const Topology& t, double feature_angle_deg) {
  const double limit = feature_angle_deg * kPi / 180.0;
  std::vector<char> feature(t.vertex_count, 0);
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (t.edge_angle(e) > limit) feature[t.edge_vertex[2 * e]] = feature[t.edge_vertex[2 * e + 1]] = 1;
  }
  return feature;
}

std::vector<double> raw_vertex_height(const Topology& t, HeightKind kind, double feature_angle_deg) {
  return raw_vertex_height(t, kind, feature_angle_deg, feature_vertices(t, feature_angle_deg));
}

std::vector<double> raw_vertex_height(const Topology& t, HeightKind kind, double feature_angle_deg,
                                      const std::vector<char>& feature) {
  if (kind == HeightKind::kAuto) kind = HeightKind::kTotal;
  std::vector<double> h;
  assign_large(h, t.vertex_count, 0.0);
  switch (kind) {
    case HeightKind::kCovariance:
#pragma omp parallel for schedule(static) if (t.vertex_count > kParallelMin)
      for (int32_t v = 0; v < t.vertex_count; ++v) h[v] = covariance_height(t, v);
      break;
    case HeightKind::kTotal: {
#pragma omp parallel if (t.vertex_count > detail::kParallelMinFits)
      {
        // Total curvature sqrt(4H^2 - 2K) of the quadric fitted to each vertex's 2-ring (ring_fit.hpp) in a
        // frame whose z axis is the area-weighted vertex normal.
        detail::RingQuadricFit fit(t, feature);  // one per thread (it keeps a per-vertex stamp array)
        auto normal = [&](int32_t v) { return detail::area_weighted_normal(t, v); };
        auto store = [&](int32_t v, const detail::RingCurvature& c) {
          const double total = std::sqrt(std::max(0.0, 4 * c.H * c.H - 2 * c.K)) * c.inv_scale;
          h[v] = std::isfinite(total) ? total : 0.0;
        };
        // Chunks to whichever thread is free: a thread whose core is busy with other work takes fewer (each
        // vertex's height is its own, so the result is the same however they are dealt).
        const int32_t chunk = detail::fit_chunk(t.vertex_count);
#pragma omp for schedule(dynamic)
        for (int32_t lo = 0; lo < t.vertex_count; lo += chunk) {
          fit.fit_range(lo, std::min(t.vertex_count, lo + chunk), normal, store);
        }
      }
      // The floor of the crease lines (not of point defects: kMinCreaseVertices).
      const std::vector<char> crease = crease_line_edges(t, feature_angle_deg * kPi / 180.0);
      for (int32_t e = 0; e < t.edge_count; ++e) {
        if (!crease[e]) continue;
        const double c = raw_edge_height(t, e, kind);
        double& h0 = h[t.edge_vertex[2 * e]];
        double& h1 = h[t.edge_vertex[2 * e + 1]];
        h0 = std::max(h0, c);
        h1 = std::max(h1, c);
      }
      break;
    }
    case HeightKind::kDihedral:
      for (int32_t e = 0; e < t.edge_count; ++e) {
        const double a = t.edge_angle(e);
        double& h0 = h[t.edge_vertex[2 * e]];
        double& h1 = h[t.edge_vertex[2 * e + 1]];
        h0 = std::max(h0, a);
        h1 = std::max(h1, a);
      }
      break;
    case HeightKind::kConcave:
    case HeightKind::kConcaveDihedral:
      return concave_vertex_height(t, kind, feature_angle_deg, feature);
    case HeightKind::kAuto:  // mapped to kTotal above
      break;
  }
  return h;
}

double raw_edge_height(const Topology& t, int32_t e, HeightKind kind) {
  const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
  if (f0 < 0 || f1 < 0) return 0.0;
  if (kind == HeightKind::kAuto) kind = HeightKind::kTotal;
  switch (kind) {
    case HeightKind::kCovariance:
      // Covariance of two unit normals: (n0 - n1)(n0 - n1)^T / 4, largest eigenvalue |n0 - n1|^2 / 4.
      return (t.face_normal[f0] - t.face_normal[f1]).sqrnorm() / 4;
    case HeightKind::kDihedral:
      return t.edge_angle(e);
    case HeightKind::kTotal: {
      auto centroid = [&](int32_t f) {
        return (t.position[t.tri[3 * f]] + t.position[t.tri[3 * f + 1]] + t.position[t.tri[3 * f + 2]]) / 3.0;
      };
      // Floor the distance at half the edge length: across a sliver face the centroids nearly meet and the
      // angle, itself unreliable there, would be divided by almost nothing.
      const int32_t a = t.edge_vertex[2 * e], b = t.edge_vertex[2 * e + 1];
      const double d =
          std::max((centroid(f0) - centroid(f1)).norm(), 0.5 * (t.position[a] - t.position[b]).norm());
      return d > 0 ? t.edge_angle(e) / d : 0.0;
    }
    case HeightKind::kConcave:
    case HeightKind::kConcaveDihedral:
      return raw_edge_heights(t, kind)[e];  // needs the component's orientation: use raw_edge_heights
    case HeightKind::kAuto:
      break;
  }
  return 0.0;
}

std::vector<double> raw_edge_heights(const Topology& t, HeightKind kind) {
  if (kind == HeightKind::kConcave || kind == HeightKind::kConcaveDihedral)
    return concave_edge_height(t, kind);
  std::vector<double> h(t.edge_count);
  for (int32_t e = 0; e < t.edge_count; ++e) h[e] = raw_edge_height(t, e, kind);
  return h;
}

void smooth_on_graph(const std::vector<int32_t>& offsets, const std::vector<int32_t>& neighbors,
                     const std::vector<char>& feature, std::vector<double>& h, int iterations) {
  std::vector<double> scratch;
  smooth_on_graph(offsets, neighbors, feature, h, iterations, scratch);
}

void smooth_on_graph(const std::vector<int32_t>& offsets, const std::vector<int32_t>& neighbors,
                     const std::vector<char>& feature, std::vector<double>& h, int iterations,
                     std::vector<double>& next) {
  if (iterations <= 0) return;
  const int32_t n = static_cast<int32_t>(offsets.size()) - 1;
  if (next.size() != h.size()) assign_large(next, h.size(), 0.0);  // h and next are swapped: same size
  for (int it = 0; it < iterations; ++it) {
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (int32_t v = 0; v < n; ++v) {
      // A node averages only with nodes of its own class: a feature node along its crease (evening out the
      // ridge, whose height varies with the triangulation, without lowering it), any other node with the
      // non-feature nodes around it (so a narrow band between two creases is not raised by them).
      const bool fv = !feature.empty() && feature[v];
      double sum = h[v];
      int count = 1;
      for (int32_t i = offsets[v]; i < offsets[v + 1]; ++i) {
        const int32_t u = neighbors[i];
        if (!feature.empty() && feature[u] != fv) continue;
        sum += h[u];
        ++count;
      }
      next[v] = sum / count;
    }
    h.swap(next);
  }
}

void smooth_vertex_height(const Topology& t, std::vector<double>& h, int iterations,
                          double feature_angle_deg) {
  if (iterations <= 0) return;
  smooth_on_graph(t.vv_offset, t.vv, feature_vertices(t, feature_angle_deg), h, iterations);
}

void normalise_height(std::vector<double>& h, double flat) {
  std::vector<double> scratch;
  normalise_height(h, flat, scratch);
}

double robust_max(const std::vector<double>& h, std::vector<double>& scratch) {
  const size_t n = h.size();
  if (n == 0) return 0.0;
  const size_t k = std::min(n - 1, static_cast<size_t>(0.999 * static_cast<double>(n)));
  // The value at index k in ascending order is the smallest of the n - k largest. A min-heap of the largest
  // seen so far finds it in one pass in which almost every value is refused by one comparison with the
  // heap's top, with no copy (faster than a selection over a copy; bench/README.md). An input in rising
  // order would replace the top at every step: past a budget, the selection is used instead.
  const size_t m = n - k;
  std::vector<double> top(h.begin(), h.begin() + static_cast<std::ptrdiff_t>(m));
  const auto above = std::greater<double>();
  std::make_heap(top.begin(), top.end(), above);
  size_t replaced = 0;
  const size_t budget = n / 16 + 64;
  for (size_t i = m; i < n; ++i) {
    if (!(h[i] > top.front())) continue;
    if (++replaced > budget) {
      copy_large(scratch, h);
      std::nth_element(scratch.begin(), scratch.begin() + static_cast<std::ptrdiff_t>(k), scratch.end());
      return scratch[k];
    }
    std::pop_heap(top.begin(), top.end(), above);
    top.back() = h[i];
    std::push_heap(top.begin(), top.end(), above);
  }
  return top.front();
}

double robust_max(const std::vector<double>& h) {
  std::vector<double> scratch;
  return robust_max(h, scratch);
}

void normalise_height(std::vector<double>& h, double flat, std::vector<double>& scratch) {
  if (h.empty()) return;
  // The scale is the 99.9th percentile rather than the maximum, and values above it are clamped to 1: one
  // spike (a sliver face's normal, a scanning artefact) must not flatten the rest of the field.
  double mx = robust_max(h, scratch);
  if (!(mx > 0)) mx = *std::max_element(h.begin(), h.end());
  if (mx > 0) {
    for (double& x : h) x = std::min(1.0, x / mx);
  }
  if (flat > 0) {
    for (double& x : h) {
      if (x < flat) x = 0;
    }
  }
}

std::vector<double> vertex_height(const Topology& t, const HeightOptions& o) {
  std::vector<double> h = raw_vertex_height(t, o.kind, o.feature_angle_deg);
  smooth_vertex_height(t, h, o.smooth_iterations, o.feature_angle_deg);
  normalise_height(h, o.flat);
  return h;
}

}  // namespace basin
