// Greedy merge of regions across smooth boundaries (crease_merge.hpp).
#include "basin/crease_merge.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <tuple>
#include <unordered_map>

#include "basin/error.hpp"
#include "basin/segment_options.hpp"

namespace basin {

namespace {

struct Shared {
  double crease = 0;  ///< length of the shared boundary on creases
  double total = 0;   ///< length of the whole shared boundary
  double fraction() const { return total > 0 ? crease / total : 1.0; }
};

int32_t find(std::vector<int32_t>& parent, int32_t x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

}  // namespace

std::vector<int32_t> merge_smooth_boundaries(const Mesh& mesh, const std::vector<int32_t>& face_labels,
                                             const CreaseMergeOptions& options, CreaseMergeReport* report) {
  if (face_labels.size() != mesh.n_faces()) {
    throw MeshError("merge_smooth_boundaries: " + std::to_string(face_labels.size()) + " labels for " +
                    std::to_string(mesh.n_faces()) + " faces");
  }
  validate(options);
  // Dense region ids 0..R-1, by first appearance (smallest face index).
  std::unordered_map<int32_t, int32_t> dense;
  std::vector<int32_t> region(face_labels.size());
  for (size_t f = 0; f < face_labels.size(); ++f) {
    region[f] = dense.emplace(face_labels[f], static_cast<int32_t>(dense.size())).first->second;
  }
  const int32_t count = static_cast<int32_t>(dense.size());

  const double cos_crease = std::cos(options.crease_angle_deg * 3.14159265358979323846 / 180.0);
  // Per edge: its length and whether it is a crease (interior edges only; zero normals count as creases).
  std::vector<double> edge_length(mesh.n_edges(), 0.0);
  std::vector<uint8_t> edge_crease(mesh.n_edges(), 0);
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const Vec3 n0 = mesh.calc_face_normal(mesh.face_handle(mesh.halfedge_handle(e, 0)));
    const Vec3 n1 = mesh.calc_face_normal(mesh.face_handle(mesh.halfedge_handle(e, 1)));
    edge_length[e.idx()] = mesh.calc_edge_length(e);
    edge_crease[e.idx()] = (n0 | n1) < cos_crease;
  }
  // Snap: a boundary that cuts a corner of a crease (one smooth edge where it should follow two crease edges)
  // is moved onto the creases by relabelling single faces, each change lowering the length of boundary off
  // creases plus crease off boundaries. Passes in face order until nothing improves (bounded).
  {
    auto cost = [&](int e, bool boundary) {
      return boundary != static_cast<bool>(edge_crease[static_cast<size_t>(e)]) ? edge_length[static_cast<size_t>(e)]
                                                                                : 0.0;
    };
    for (int pass = 0; pass < 8; ++pass) {
      size_t changed = 0;
      for (auto f : mesh.faces()) {
        const int32_t own = region[f.idx()];
        int32_t best = own;
        double best_delta = -1e-12 * (edge_length.empty() ? 0.0 : 1.0);
        for (auto h : mesh.fh_range(f)) {
          const auto g = mesh.opposite_face_handle(h);
          if (!g.is_valid() || region[g.idx()] == own) continue;
          const int32_t to = region[g.idx()];
          double delta = 0;
          for (auto k : mesh.fh_range(f)) {
            const auto n = mesh.opposite_face_handle(k);
            if (!n.is_valid()) continue;
            const int e = mesh.edge_handle(k).idx();
            delta += cost(e, region[n.idx()] != to) - cost(e, region[n.idx()] != own);
          }
          if (delta < best_delta || (delta == best_delta && best != own && to < best)) {
            best_delta = delta;
            best = to;
          }
        }
        if (best != own) {
          region[f.idx()] = best;
          ++changed;
        }
      }
      if (changed == 0) break;
    }
  }

  // Shared boundary per pair of regions (a < b), from the interior edges between them.
  std::vector<std::map<int32_t, Shared>> adjacent(static_cast<size_t>(count));
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto h0 = mesh.halfedge_handle(e, 0), h1 = mesh.halfedge_handle(e, 1);
    const int32_t a = region[mesh.face_handle(h0).idx()], b = region[mesh.face_handle(h1).idx()];
    if (a == b) continue;
    const double len = edge_length[e.idx()];
    const bool crease = edge_crease[e.idx()];
    for (const auto& [x, y] : {std::pair{a, b}, std::pair{b, a}}) {
      Shared& s = adjacent[static_cast<size_t>(x)][y];
      s.total += len;
      if (crease) s.crease += len;
    }
  }
  // Candidate merges ordered by crease fraction, then by the pair, so ties break the same way every run.
  using Entry = std::tuple<double, int32_t, int32_t>;
  std::set<Entry> queue;
  for (int32_t a = 0; a < count; ++a) {
    for (const auto& [b, s] : adjacent[static_cast<size_t>(a)]) {
      if (a < b) queue.emplace(s.fraction(), a, b);
    }
  }
  std::vector<int32_t> parent(static_cast<size_t>(count));
  for (int32_t i = 0; i < count; ++i) parent[static_cast<size_t>(i)] = i;
  size_t merges = 0;
  while (!queue.empty()) {
    const auto [fraction, a, b] = *queue.begin();
    if (fraction >= options.min_crease_fraction) break;
    queue.erase(queue.begin());
    // Merge b into a (a < b): a's shared boundaries gain b's.
    auto& into = adjacent[static_cast<size_t>(a)];
    auto& from = adjacent[static_cast<size_t>(b)];
    into.erase(b);
    from.erase(a);
    for (const auto& [c, s] : from) {
      auto& back = adjacent[static_cast<size_t>(c)];
      queue.erase(Entry{s.fraction(), std::min(b, c), std::max(b, c)});
      back.erase(b);
      auto it = into.find(c);
      if (it != into.end()) queue.erase(Entry{it->second.fraction(), std::min(a, c), std::max(a, c)});
      Shared& m = into[c];
      m.crease += s.crease;
      m.total += s.total;
      back[a] = m;
      queue.emplace(m.fraction(), std::min(a, c), std::max(a, c));
    }
    from.clear();
    parent[static_cast<size_t>(b)] = a;
    ++merges;
  }
  // Renumber by smallest face index.
  std::vector<int32_t> number(static_cast<size_t>(count), -1);
  int32_t next = 0;
  std::vector<int32_t> out(region.size());
  for (size_t f = 0; f < region.size(); ++f) {
    const int32_t r = find(parent, region[f]);
    if (number[static_cast<size_t>(r)] < 0) number[static_cast<size_t>(r)] = next++;
    out[f] = number[static_cast<size_t>(r)];
  }
  if (report) {
    report->regions_before = static_cast<size_t>(count);
    report->regions_after = static_cast<size_t>(next);
    report->merges = merges;
  }
  return out;
}

}  // namespace basin
