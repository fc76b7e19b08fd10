// What preserve gave up: the input's region boundaries recorded, and the output's measured against them.
//
// A boundary vertex preserve removed went along its curve into a neighbour on it, so the output's boundary
// between two regions runs through input boundary vertices, unmoved, and each stretch of removed vertices of
// the input curve is replaced by the output segment between the surviving vertices at its ends. The distance
// of the stretch's vertices to that segment is the exact Hausdorff distance between the two (the largest
// distance of a polyline to a segment is at its vertices, and the polyline covers the segment's projection),
// and the measure is linear in the boundary's size. Where the ends are not joined by one output segment (a
// stretch that branches, or whose regions a relaxation step reshaped), each vertex is measured to the nearest
// output boundary segment between the same regions at the stretch's ends.
#include "given_up.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <set>

#include "boundary_curves.hpp"

namespace basin::detail {

namespace {

/// The two labels of a boundary as one key, in either order.
uint64_t pair_key(int32_t a, int32_t b) {
  if (b < a) std::swap(a, b);
  return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

int32_t first_label(uint64_t key) {
  return static_cast<int32_t>(static_cast<uint32_t>(key >> 32));
}
int32_t second_label(uint64_t key) {
  return static_cast<int32_t>(static_cast<uint32_t>(key));
}

/// An output boundary edge seen from one end (input vertex numbers), between the regions `pair` names.
struct OutSegment {
  int32_t at;
  uint64_t pair;
  int32_t other;
  bool operator<(const OutSegment& o) const {
    return at != o.at ? at < o.at : pair != o.pair ? pair < o.pair : other < o.other;
  }
};

/// An input boundary edge (indices into InputRecord::boundary_vertex) between the regions `pair` names, under
/// the labels the output has.
struct PairEdge {
  uint64_t pair;
  int32_t u, v;
  bool operator<(const PairEdge& o) const {
    return pair != o.pair ? pair < o.pair : u != o.u ? u < o.u : v < o.v;
  }
};

int32_t find_root(std::vector<int32_t>& parent, int32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

}  // namespace

void record_boundaries(const Mesh& mesh, const std::vector<int32_t>& face_label, InputRecord& record) {
  if (face_label.empty()) return;
  std::vector<int32_t> local(mesh.n_vertices(), -1);
  auto local_of = [&](Mesh::VertexHandle v) {
    int32_t& l = local[v.idx()];
    if (l < 0) {
      l = static_cast<int32_t>(record.boundary_vertex.size());
      record.boundary_vertex.push_back(v.idx());
      record.boundary_position.push_back(mesh.point(v));
    }
    return l;
  };
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h = mesh.halfedge_handle(e, 0);
    const int32_t a = face_label[mesh.face_handle(h).idx()];
    const int32_t b = face_label[mesh.opposite_face_handle(h).idx()];
    if (a == b) continue;
    const int32_t u = local_of(mesh.from_vertex_handle(h)), v = local_of(mesh.to_vertex_handle(h));
    record.boundary_edges.push_back({u, v, std::min(a, b), std::max(a, b)});
  }
}

void compose_renamed(Renamed& renamed, const Renamed& next) {
  for (auto& [from, to] : renamed) {
    const auto it = next.find(to);
    if (it != next.end()) to = it->second;
  }
  for (const auto& [from, to] : next) renamed.emplace(from, to);  // (a label merged earlier keeps its entry)
}

void measure_given_up(const InputRecord& record, const Mesh& out, const Renamed& renamed, double tolerance,
                      DecimateReport& r) {
  std::vector<int32_t> out_of(r.vertices_before, -1);  // input vertex -> output vertex
  for (size_t i = 0; i < r.source_vertex.size(); ++i) out_of[r.source_vertex[i]] = static_cast<int32_t>(i);
  r.corners_removed = 0;
  for (int32_t v : record.corners) r.corners_removed += out_of[v] < 0;
  r.boundary_vertices_removed = 0;
  for (int32_t v : record.boundary_vertex) r.boundary_vertices_removed += out_of[v] < 0;
  r.boundary_deviation = 0;
  r.regions_beyond_tolerance.clear();
  // With every boundary vertex kept, no boundary edge collapsed: the output's boundaries are the input's.
  if (r.boundary_vertices_removed == 0 || r.face_labels.empty()) return;

  std::vector<OutSegment> segments;
  for (auto e : out.edges()) {
    if (out.is_boundary(e)) continue;
    const auto h = out.halfedge_handle(e, 0);
    const int32_t la = r.face_labels[out.face_handle(h).idx()];
    const int32_t lb = r.face_labels[out.opposite_face_handle(h).idx()];
    if (la == lb) continue;
    const int32_t a = r.source_vertex[out.from_vertex_handle(h).idx()];
    const int32_t b = r.source_vertex[out.to_vertex_handle(h).idx()];
    segments.push_back({a, pair_key(la, lb), b});
    segments.push_back({b, pair_key(la, lb), a});
  }
  std::sort(segments.begin(), segments.end());
  auto position = [&](int32_t input_vertex) { return out.point(Mesh::VertexHandle(out_of[input_vertex])); };

  auto final_label = [&renamed](int32_t l) {
    const auto it = renamed.find(l);
    return it == renamed.end() ? l : it->second;
  };
  std::vector<PairEdge> edges;  // a boundary merged away is not one any more (regions_merged counts it)
  edges.reserve(record.boundary_edges.size());
  for (const InputRecord::Edge& e : record.boundary_edges) {
    const int32_t a = final_label(e.label_a), b = final_label(e.label_b);
    if (a != b) edges.push_back({pair_key(a, b), e.u, e.v});
  }
  std::sort(edges.begin(), edges.end());

  auto removed = [&](int32_t local) { return out_of[record.boundary_vertex[local]] < 0; };
  std::vector<int32_t> parent(record.boundary_vertex.size());
  std::set<int32_t> beyond;
  double worst = 0;
  std::vector<std::pair<int32_t, int32_t>> ends;  // (root of a stretch, a surviving input vertex at its end)
  std::vector<int32_t> stretch;                   // the removed vertices of one boundary
  for (size_t g0 = 0, g1 = 0; g0 < edges.size(); g0 = g1) {
    const uint64_t pair = edges[g0].pair;
    for (g1 = g0; g1 < edges.size() && edges[g1].pair == pair; ++g1) {
      parent[edges[g1].u] = edges[g1].u;
      parent[edges[g1].v] = edges[g1].v;
    }
    // The stretches: the removed vertices joined by this boundary's input edges.
    for (size_t i = g0; i < g1; ++i) {
      if (removed(edges[i].u) && removed(edges[i].v)) {
        parent[find_root(parent, edges[i].u)] = find_root(parent, edges[i].v);
      }
    }
    ends.clear();
    stretch.clear();
    for (size_t i = g0; i < g1; ++i) {
      const int32_t u = edges[i].u, v = edges[i].v;
      if (removed(u)) stretch.push_back(u);
      if (removed(v)) stretch.push_back(v);
      if (removed(u) != removed(v)) {
        const int32_t gone = removed(u) ? u : v, kept = removed(u) ? v : u;
        ends.emplace_back(find_root(parent, gone), record.boundary_vertex[kept]);
      }
    }
    if (stretch.empty()) continue;
    std::sort(ends.begin(), ends.end());
    ends.erase(std::unique(ends.begin(), ends.end()), ends.end());
    std::sort(stretch.begin(), stretch.end());
    stretch.erase(std::unique(stretch.begin(), stretch.end()), stretch.end());
    bool lost = false;  // a stretch with no output boundary between these regions at its ends
    double deviation = 0;
    for (const int32_t x : stretch) {
      const auto [e0, e1] =
          std::equal_range(ends.begin(), ends.end(), std::make_pair(find_root(parent, x), 0),
                           [](const auto& a, const auto& b) { return a.first < b.first; });
      const Vec3& p = record.boundary_position[x];
      double d = std::numeric_limits<double>::infinity();
      if (e1 - e0 == 2 && std::binary_search(segments.begin(), segments.end(),
                                             OutSegment{e0->second, pair, (e0 + 1)->second})) {
        d = segment_distance(p, position(e0->second), position((e0 + 1)->second));
      } else {
        for (auto e = e0; e != e1; ++e) {
          const auto [s0, s1] =
              std::equal_range(segments.begin(), segments.end(), OutSegment{e->second, pair, 0},
                               [](const OutSegment& a, const OutSegment& b) {
                                 return a.at != b.at ? a.at < b.at : a.pair < b.pair;
                               });
          for (auto s = s0; s != s1; ++s)
            d = std::min(d, segment_distance(p, position(s->at), position(s->other)));
        }
      }
      if (std::isinf(d)) {
        lost = true;
      } else {
        deviation = std::max(deviation, d);
      }
    }
    worst = std::max(worst, deviation);
    if (lost || deviation > tolerance) beyond.insert({first_label(pair), second_label(pair)});
  }
  r.boundary_deviation = r.diagonal > 0 ? worst / r.diagonal : 0;
  r.regions_beyond_tolerance.assign(beyond.begin(), beyond.end());
}

}  // namespace basin::detail
