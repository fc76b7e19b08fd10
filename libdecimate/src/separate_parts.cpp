// Separate parts removed to reach a target no collapse can (separate_parts.hpp).
#include "separate_parts.hpp"

#include <algorithm>
#include <numeric>
#include <vector>

#include "basin/internal/bvh.hpp"
#include "basin/internal/disjoint_sets.hpp"

namespace basin::detail {

namespace {

struct Part {
  std::vector<int32_t> faces;
  double diagonal = 0;
};

/// The live faces of `mesh` grouped into parts: faces that share a vertex are in one part.
std::vector<Part> parts_of(const CollapseMesh& mesh, std::vector<int32_t>& part_of_face) {
  const size_t nv = mesh.vertex_count(), nf = mesh.face_count();
  DisjointSets sets(nv);
  for (size_t f = 0; f < nf; ++f) {
    if (!mesh.face_alive(static_cast<int32_t>(f))) continue;
    const int32_t* t = mesh.corners(static_cast<int32_t>(f));
    sets.join(t[0], t[1]);
    sets.join(t[0], t[2]);
  }
  std::vector<int32_t> index(nv, -1);
  std::vector<Part> parts;
  std::vector<Vec3> lo, hi;
  part_of_face.assign(nf, -1);
  for (size_t f = 0; f < nf; ++f) {
    if (!mesh.face_alive(static_cast<int32_t>(f))) continue;
    const int32_t* t = mesh.corners(static_cast<int32_t>(f));
    const int32_t root = sets.find(t[0]);
    if (index[root] < 0) {
      index[root] = static_cast<int32_t>(parts.size());
      parts.emplace_back();
      lo.push_back(mesh.position(t[0]));
      hi.push_back(mesh.position(t[0]));
    }
    const int32_t p = index[root];
    part_of_face[f] = p;
    parts[p].faces.push_back(static_cast<int32_t>(f));
    for (int k = 0; k < 3; ++k) lo[p].minimize(mesh.position(t[k])), hi[p].maximize(mesh.position(t[k]));
  }
  for (size_t p = 0; p < parts.size(); ++p) parts[p].diagonal = (hi[p] - lo[p]).norm();
  return parts;
}

}  // namespace

PartsRemoved remove_separate_parts(CollapseMesh& mesh, size_t target, double bound) {
  PartsRemoved removed;
  if (mesh.live_faces() <= target || !(bound > 0)) return removed;
  std::vector<int32_t> part_of_face;
  const std::vector<Part> parts = parts_of(mesh, part_of_face);
  if (parts.size() < 2) return removed;
  std::vector<size_t> order(parts.size());
  std::iota(order.begin(), order.end(), 0);
  // Parts are numbered by their first face, so a stable sort breaks ties by the lowest face index.
  std::stable_sort(order.begin(), order.end(),
                   [&parts](size_t a, size_t b) { return parts[a].diagonal < parts[b].diagonal; });
  const size_t largest = order.back();

  // The live faces in a hierarchy; a query skips the faces of the part asked about and of the parts gone.
  std::vector<double> corners;
  std::vector<int32_t> ids;
  for (size_t f = 0; f < part_of_face.size(); ++f) {
    if (part_of_face[f] < 0) continue;
    const int32_t* t = mesh.corners(static_cast<int32_t>(f));
    for (int k = 0; k < 3; ++k) {
      const Vec3& p = mesh.position(t[k]);
      corners.insert(corners.end(), {p[0], p[1], p[2]});
    }
    ids.push_back(static_cast<int32_t>(f));
  }
  const std::vector<BvhNode> nodes = build_hierarchy(corners, ids, 3);
  std::vector<uint8_t> gone(parts.size(), 0);
  const Vec3 away(1e150, 1e150, 1e150);
  // Whether some face of another part that stays lies within `bound` of q. Any will do: the first found is
  // handed back as q itself, at distance 0, which ends the search.
  auto covered = [&](size_t part, const Vec3& q) {
    const double bound2 = bound * bound;
    const ClosestPoint c = traverse(nodes, ids, q, bound2, [&](int32_t i, const Vec3& x) {
      const int32_t owner = part_of_face[ids[i]];
      if (static_cast<size_t>(owner) == part || gone[owner]) return away;
      const double* t = &corners[9 * static_cast<size_t>(i)];
      const Vec3 y = closest_point_on_triangle(x, load3(t), load3(t + 3), load3(t + 6));
      return (y - x).sqrnorm() < bound2 ? x : y;
    });
    return c.index >= 0;
  };
  auto rests_on_the_rest = [&](size_t part) {
    for (int32_t f : parts[part].faces) {
      const int32_t* t = mesh.corners(f);
      const Vec3 a = mesh.position(t[0]), b = mesh.position(t[1]), c = mesh.position(t[2]);
      for (const Vec3& q : {a, b, c, 0.5 * (a + b), 0.5 * (b + c), 0.5 * (c + a), (a + b + c) / 3.0}) {
        if (!covered(part, q)) return false;
      }
    }
    return true;
  };

  size_t faces = mesh.live_faces();
  for (size_t part : order) {
    if (faces <= target) break;
    if (part == largest || !rests_on_the_rest(part)) continue;
    gone[part] = 1;
    faces -= parts[part].faces.size();
  }
  // A part may have rested on one that went after it: checked again against what stays (which only grows as
  // parts come back, so one pass settles it).
  for (size_t part : order) {
    if (gone[part] && !rests_on_the_rest(part)) gone[part] = 0;
  }
  for (size_t part : order) {
    if (!gone[part]) continue;
    for (int32_t f : parts[part].faces) mesh.remove_face(f);
    ++removed.parts;
    removed.faces += parts[part].faces.size();
  }
  return removed;
}

}  // namespace basin::detail
