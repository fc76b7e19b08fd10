// The triangle hierarchy of basin/internal/bvh.hpp: its build, its queries and the exact closest points.
#include "basin/internal/bvh.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "basin/error.hpp"

namespace basin::detail {

namespace {

constexpr int kLeafSize = 4;
constexpr double kInf = std::numeric_limits<double>::infinity();

}  // namespace

FlatTriangles flatten(const Mesh& mesh) {
  FlatTriangles t;
  t.corners.reserve(mesh.n_faces() * 9);
  t.ids.reserve(mesh.n_faces());
  for (Mesh::FaceHandle f : mesh.faces()) {
    for (Mesh::VertexHandle v : mesh.fv_range(f)) {
      const Vec3& p = mesh.point(v);
      t.corners.insert(t.corners.end(), {p[0], p[1], p[2]});
    }
    t.ids.push_back(f.idx());
  }
  return t;
}

// Builds the hierarchy over primitives given by `per` corner points each (3 doubles a point, `per` points a
// primitive in `points`), and permutes `points` and `ids` into leaf order. Median split of the centroids
// along the longest axis of their box: the depth stays log2(n / kLeafSize), which bounds the traversal stack.
// The splits sort a compact array of centroids (each level one sequential pass); boxes are filled bottom-up
// at the end, from the points in leaf order.
std::vector<BvhNode> build_hierarchy(std::vector<double>& points, std::vector<int32_t>& ids, int per) {
  struct Prim {
    double c[3];  // `per` times the centroid: only the order matters
    int32_t id;
  };
  const size_t stride = 3 * static_cast<size_t>(per), n = ids.size();
  std::vector<Prim> prims(n);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      double c = 0;
      for (int v = 0; v < per; ++v) c += points[stride * i + 3 * v + k];
      prims[i].c[k] = c;
    }
    prims[i].id = static_cast<int32_t>(i);
  }
  std::vector<BvhNode> nodes;
  nodes.reserve(n / kLeafSize * 2 + 2);
  nodes.push_back(BvhNode{});
  struct Task {
    int32_t node, begin, end;
  };
  std::vector<Task> stack{{0, 0, static_cast<int32_t>(n)}};
  while (!stack.empty()) {
    const Task t = stack.back();
    stack.pop_back();
    if (t.end - t.begin <= kLeafSize) {
      nodes[t.node].first = t.begin;
      nodes[t.node].count = t.end - t.begin;
      continue;
    }
    double clo[3] = {kInf, kInf, kInf}, chi[3] = {-kInf, -kInf, -kInf};
    for (int32_t i = t.begin; i < t.end; ++i) {
      for (int k = 0; k < 3; ++k)
        clo[k] = std::min(clo[k], prims[i].c[k]), chi[k] = std::max(chi[k], prims[i].c[k]);
    }
    int axis = 0;
    for (int k = 1; k < 3; ++k) {
      if (chi[k] - clo[k] > chi[axis] - clo[axis]) axis = k;
    }
    const int32_t mid = t.begin + (t.end - t.begin) / 2;
    std::nth_element(prims.begin() + t.begin, prims.begin() + mid, prims.begin() + t.end,
                     [axis](const Prim& a, const Prim& b) {
                       // A total order: the same tree on every platform.
                       return a.c[axis] < b.c[axis] || (a.c[axis] == b.c[axis] && a.id < b.id);
                     });
    const int32_t left = static_cast<int32_t>(nodes.size());
    nodes[t.node].first = left;
    nodes[t.node].count = 0;
    nodes.push_back(BvhNode{});
    nodes.push_back(BvhNode{});
    stack.push_back({left, t.begin, mid});
    stack.push_back({left + 1, mid, t.end});
  }
  std::vector<double> sorted_points(points.size());
  std::vector<int32_t> sorted_ids(n);
  for (size_t i = 0; i < n; ++i) {
    std::copy_n(&points[stride * prims[i].id], stride, &sorted_points[stride * i]);
    sorted_ids[i] = ids[prims[i].id];
  }
  points.swap(sorted_points);
  ids.swap(sorted_ids);
  // Children always come after their parent, so one backward pass fills every box from below.
  for (size_t j = nodes.size(); j-- > 0;) {
    BvhNode& node = nodes[j];
    for (int k = 0; k < 3; ++k) node.lo[k] = kInf, node.hi[k] = -kInf;
    if (node.count > 0) {
      for (size_t q = stride * node.first; q < stride * (node.first + node.count); q += 3) {
        for (int k = 0; k < 3; ++k)
          node.lo[k] = std::min(node.lo[k], points[q + k]), node.hi[k] = std::max(node.hi[k], points[q + k]);
      }
    } else {
      for (const BvhNode& c : {nodes[node.first], nodes[node.first + 1]}) {
        for (int k = 0; k < 3; ++k)
          node.lo[k] = std::min(node.lo[k], c.lo[k]), node.hi[k] = std::max(node.hi[k], c.hi[k]);
      }
    }
  }
  return nodes;
}

Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.sqrnorm();
  if (!(len2 > 0)) return a;
  const double t = std::clamp(OpenMesh::dot(p - a, ab) / len2, 0.0, 1.0);
  return a + ab * t;
}

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  // Voronoi regions of the corners, then of the edges, then the interior (Ericson, Real-Time Collision
  // Detection, 5.1.5), written in dot products of the edge vectors so that no normal is needed.
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = OpenMesh::dot(ab, ap), d2 = OpenMesh::dot(ac, ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Vec3 bp = p - b;
  const double d3 = OpenMesh::dot(ab, bp), d4 = OpenMesh::dot(ac, bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const Vec3 cp = p - c;
  const double d5 = OpenMesh::dot(ab, cp), d6 = OpenMesh::dot(ac, cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vc = d1 * d4 - d3 * d2, vb = d5 * d2 - d1 * d6, va = d3 * d6 - d5 * d4;
  const double sum = va + vb + vc;  // = |ab x ac|^2: 0 only for a degenerate triangle
  if (!(sum > 0) || !std::isfinite(sum)) {
    // Degenerate (collinear corners): the nearest of the three edges.
    const Vec3 q[3] = {closest_point_on_segment(p, a, b), closest_point_on_segment(p, b, c),
                       closest_point_on_segment(p, c, a)};
    int best = 0;
    for (int k = 1; k < 3; ++k) {
      if ((q[k] - p).sqrnorm() < (q[best] - p).sqrnorm()) best = k;
    }
    return q[best];
  }
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + ab * (d1 / (d1 - d3));
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + ac * (d2 / (d2 - d6));
  if (va <= 0 && d4 - d3 >= 0 && d5 - d6 >= 0) return b + (c - b) * ((d4 - d3) / ((d4 - d3) + (d5 - d6)));
  return a + ab * (vb / sum) + ac * (vc / sum);
}

TriangleBvh::TriangleBvh(const Mesh& mesh) {
  FlatTriangles t = flatten(mesh);
  if (t.ids.empty()) throw MeshError("metrics: cannot build a hierarchy over a mesh with no face");
  nodes_ = build_hierarchy(t.corners, t.ids, 3);
  corners_ = std::move(t.corners);
  ids_ = std::move(t.ids);
}

ClosestPoint TriangleBvh::closest_within(const Vec3& p, double bound) const {
  return traverse(nodes_, ids_, p, bound * bound, [this](int32_t i, const Vec3& q) {
    const double* c = &corners_[9 * i];
    return closest_point_on_triangle(q, load3(c), load3(c + 3), load3(c + 6));
  });
}

ClosestPoint TriangleBvh::closest(const Vec3& p) const {
  return closest_within(p, kInf);
}

ClosestPoint TriangleBvh::closest_facing(const Vec3& p, const Vec3& normal, double min_cos) const {
  return traverse(nodes_, ids_, p, kInf, [&](int32_t i, const Vec3& q) {
    const double* c = &corners_[9 * i];
    const Vec3 a = load3(c), b = load3(c + 3), d = load3(c + 6);
    const Vec3 n = OpenMesh::cross(b - a, d - a);
    // A triangle turned away is never the closest: its point is put at infinity.
    if (!(OpenMesh::dot(n, normal) >= min_cos * n.norm())) return Vec3(kInf, kInf, kInf);
    return closest_point_on_triangle(q, a, b, d);
  });
}

}  // namespace basin::detail
