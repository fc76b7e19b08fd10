// Boundary refinement (refine.hpp): faces next to a boundary take a neighbour's region where that puts the
// boundary on sharper edges.
#include "basin/refine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "basin/error.hpp"
#include "point_defect.hpp"

namespace basin {

namespace {

// The face across edge e from face f, or -1 on a border.
int32_t across(const Topology& t, int32_t e, int32_t f) {
  const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
  return f0 == f ? f1 : f0;
}

// Whether the faces of region a that share an edge with the faces set[0..n) (members: in_set) stay connected
// to each other once the set leaves a, through faces of a around the set's corners. Connected there means
// connected anywhere, so a connected region stays connected; the converse need not hold, and a change this
// refuses is only not made. `ring` and `stack` are scratch.
template <class InSet>
bool stays_connected_without(const Topology& t, const std::vector<int32_t>& labels, int32_t a,
                             const int32_t* set, size_t n, InSet in_set, std::vector<int32_t>& ring,
                             std::vector<int32_t>& stack) {
  int32_t first = -1, sides = 0;
  for (size_t j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) {
      const int32_t g = across(t, t.face_edge[3 * set[j] + k], set[j]);
      if (g >= 0 && !in_set(g) && labels[g] == a) {
        ++sides;
        if (first < 0) first = g;
      }
    }
  }
  if (sides <= 1) return true;
  ring.clear();
  for (size_t j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) {
      const int32_t v = t.tri[3 * set[j] + k];
      for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) {
        const int32_t g = t.vf[i];
        if (!in_set(g) && labels[g] == a && std::find(ring.begin(), ring.end(), g) == ring.end())
          ring.push_back(g);
      }
    }
  }
  // Depth-first search over the ring; a face reached is struck from it (set to -1).
  stack.assign(1, first);
  *std::find(ring.begin(), ring.end(), first) = -1;
  while (!stack.empty()) {
    const int32_t x = stack.back();
    stack.pop_back();
    for (int k = 0; k < 3; ++k) {
      const int32_t y = across(t, t.face_edge[3 * x + k], x);
      if (y < 0) continue;
      const auto it = std::find(ring.begin(), ring.end(), y);
      if (it == ring.end()) continue;
      *it = -1;
      stack.push_back(y);
    }
  }
  for (size_t j = 0; j < n; ++j) {
    for (int k = 0; k < 3; ++k) {
      const int32_t g = across(t, t.face_edge[3 * set[j] + k], set[j]);
      if (g >= 0 && !in_set(g) && labels[g] == a && std::find(ring.begin(), ring.end(), g) != ring.end())
        return false;
    }
  }
  return true;
}

// The refinement's test: whether f's region stays connected around f once f leaves it.
bool stays_connected(const Topology& t, const std::vector<int32_t>& labels, int32_t f,
                     std::vector<int32_t>& ring, std::vector<int32_t>& stack) {
  return stays_connected_without(
      t, labels, labels[f], &f, 1, [f](int32_t g) { return g == f; }, ring, stack);
}

// Face f's best move under the current labels: the region across one of its edges it may take (refine.hpp)
// and how much that lowers the weighted boundary length (negative), or to = -1 when it may take none.
struct Move {
  double delta = 0;
  int32_t face = -1, to = -1;
};

Move best_move(const Topology& t, const std::vector<double>& sharpness, const std::vector<int32_t>& labels,
               int32_t f) {
  const int32_t a = labels[f];
  Move best;
  best.face = f;
  int32_t side[3];  // the region across each edge, -1 on a border
  bool boundary = false;
  for (int k = 0; k < 3; ++k) {
    const int32_t g = across(t, t.face_edge[3 * f + k], f);
    side[k] = g < 0 ? -1 : labels[g];
    boundary |= side[k] >= 0 && side[k] != a;
  }
  if (!boundary) return best;  // most faces: nothing to weigh
  double angle[3], weight[3], length_sum = 0;
  for (int k = 0; k < 3; ++k) {
    const int32_t e = t.face_edge[3 * f + k];
    const double length = (t.position[t.edge_vertex[2 * e]] - t.position[t.edge_vertex[2 * e + 1]]).norm();
    angle[k] = sharpness[e];
    weight[k] = length * std::max(0.0, std::cos(angle[k]));
    length_sum += length;
  }
  // A move must lower the weighted length by more than rounding could.
  best.delta = -1e-9 * length_sum;
  for (int k = 0; k < 3; ++k) {
    const int32_t b = side[k];
    if (b < 0 || b == a || (k > 0 && side[0] == b) || (k > 1 && side[1] == b)) continue;
    // Edges to b stop being boundaries, edges to a become ones; edges to a third region stay.
    double off_max = -std::numeric_limits<double>::infinity(),
           on_min = std::numeric_limits<double>::infinity();
    double delta = 0;
    for (int j = 0; j < 3; ++j) {
      if (side[j] == b) {
        off_max = std::max(off_max, angle[j]);
        delta -= weight[j];
      } else if (side[j] == a) {
        on_min = std::min(on_min, angle[j]);
        delta += weight[j];
      }
    }
    if (!(off_max < on_min)) continue;
    if (delta < best.delta || (delta == best.delta && best.to >= 0 && b < best.to)) {
      best.to = b;
      best.delta = delta;
    }
  }
  return best;
}

// The queue's order: the largest decrease first, then the smaller face, then the smaller region.
struct LaterMove {
  bool operator()(const Move& x, const Move& y) const {
    if (x.delta != y.delta) return x.delta > y.delta;
    if (x.face != y.face) return x.face > y.face;
    return x.to > y.to;
  }
};

// The checks both entry points make; returns 1 + the largest label.
int32_t check_inputs(const Topology& t, const std::vector<double>& sharpness,
                     const std::vector<int32_t>& labels, const std::string& name) {
  if (sharpness.size() != static_cast<size_t>(t.edge_count)) {
    throw OptionError(name + ": " + std::to_string(sharpness.size()) + " edge angles for " +
                      std::to_string(t.edge_count) + " edges");
  }
  if (labels.size() != static_cast<size_t>(t.face_count)) {
    throw OptionError(name + ": " + std::to_string(labels.size()) + " labels for " +
                      std::to_string(t.face_count) + " faces");
  }
  int32_t label_count = 0;
  for (int32_t l : labels) {
    if (l < 0) throw OptionError(name + ": a face label is negative");
    label_count = std::max(label_count, l + 1);
  }
  return label_count;
}

}  // namespace

RefineReport refine_boundaries(const Topology& t, const std::vector<double>& sharpness,
                               std::vector<int32_t>& labels) {
  const int32_t label_count = check_inputs(t, sharpness, labels, "refine_boundaries");
  std::vector<int32_t> faces_of(label_count, 0);
  for (int32_t l : labels) ++faces_of[l];

  // Steepest descent: the move that lowers the weighted length most is made first. In face order instead, a
  // face cut off from its region by one wrong neighbour (the flat side of a cube's corner face, when the face
  // inside it is wrong) would follow that neighbour before the neighbour itself went back.
  std::priority_queue<Move, std::vector<Move>, LaterMove> queue;
  // Only faces on a boundary can move: found from the edges, whose two faces are read in order (cheaper than
  // each face's three neighbours through its edges), then weighed in face order.
  std::vector<char> on_boundary(t.face_count, 0);
  for (int32_t e = 0; e < t.edge_count; ++e) {
    const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
    if (f0 >= 0 && f1 >= 0 && labels[f0] != labels[f1]) on_boundary[f0] = on_boundary[f1] = 1;
  }
  for (int32_t f = 0; f < t.face_count; ++f) {
    if (!on_boundary[f]) continue;
    const Move m = best_move(t, sharpness, labels, f);
    if (m.to >= 0) queue.push(m);
  }
  RefineReport report;
  std::vector<int32_t> ring, stack;
  while (!queue.empty()) {
    const Move m = queue.top();
    queue.pop();
    // Entries are not removed when a move nearby changes them: one that is stale is skipped (its face's
    // current move was queued when the change was made).
    const Move now = best_move(t, sharpness, labels, m.face);
    if (now.to != m.to || now.delta != m.delta) continue;
    const int32_t a = labels[m.face];
    if (faces_of[a] <= 1 || !stays_connected(t, labels, m.face, ring, stack)) {
      ++report.refused;
      continue;
    }
    labels[m.face] = m.to;
    --faces_of[a];
    ++faces_of[m.to];
    ++report.moved;
    // The move changes which edges are boundaries for the face's edge neighbours and the connectivity test of
    // every face around its corners.
    for (int k = 0; k < 3; ++k) {
      const int32_t v = t.tri[3 * m.face + k];
      for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) {
        const Move n = best_move(t, sharpness, labels, t.vf[i]);
        if (n.to >= 0) queue.push(n);
      }
    }
  }
  return report;
}

std::vector<int32_t> split_crease_strips(const Topology& t, const std::vector<double>& sharpness,
                                         double crease_angle, std::vector<int32_t>& labels) {
  const int32_t first_new = check_inputs(t, sharpness, labels, "split_crease_strips");
  if (!(crease_angle >= 0 && crease_angle <= std::acos(-1.0))) {
    throw OptionError("split_crease_strips: the crease angle is outside [0, pi]");
  }
  auto interior = [&](int32_t e) { return t.edge_face[2 * e] >= 0 && t.edge_face[2 * e + 1] >= 0; };
  auto crease = [&](int32_t e) { return interior(e) && sharpness[e] > crease_angle; };
  // Ridge vertices under the labels as given (a strip made below adds no ridge: its outline runs on edges
  // whose vertices are ridge vertices already).
  std::vector<char> ridge(t.vertex_count, 0);
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (!interior(e)) continue;
    if (crease(e) || labels[t.edge_face[2 * e]] != labels[t.edge_face[2 * e + 1]]) {
      ridge[t.edge_vertex[2 * e]] = ridge[t.edge_vertex[2 * e + 1]] = 1;
    }
  }
  auto hollow = [&](int32_t f) {
    return ridge[t.tri[3 * f]] && ridge[t.tri[3 * f + 1]] && ridge[t.tri[3 * f + 2]];
  };

  // Pass 1: the candidates, each the part of a strip inside one region, labelled first_new + k at once (so
  // the next candidates of that region see it gone), with the region it came from.
  std::vector<int32_t> from;
  // `seen`: faces some flood has reached (each face is weighed in one candidate at most, so the pass is
  // linear); `in_strip`: the current candidate's faces.
  std::vector<char> seen(t.face_count, 0), in_strip(t.face_count, 0);
  std::vector<int32_t> strip, ring, stack;
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (!crease(e)) continue;
    const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
    const int32_t a = labels[f0];
    if (labels[f1] != a || a >= first_new) continue;
    for (const int32_t f : {f0, f1}) {
      if (seen[f] || !hollow(f)) continue;
      // Faces of a with every corner on a ridge, joined across edges that are no creases.
      strip.assign(1, f);
      seen[f] = in_strip[f] = 1;
      for (size_t i = 0; i < strip.size(); ++i) {
        const int32_t g = strip[i];
        for (int k = 0; k < 3; ++k) {
          const int32_t d = t.face_edge[3 * g + k];
          const int32_t h = across(t, d, g);
          if (h < 0 || in_strip[h] || labels[h] != a || crease(d) || !hollow(h)) continue;
          seen[h] = in_strip[h] = 1;
          strip.push_back(h);
        }
      }
      // The sharpest edge inside and the flattest to the rest of a.
      double inside_max = 0, outside_min = std::numeric_limits<double>::infinity();
      for (const int32_t g : strip) {
        for (int k = 0; k < 3; ++k) {
          const int32_t d = t.face_edge[3 * g + k];
          const int32_t h = across(t, d, g);
          if (h < 0) continue;
          if (in_strip[h]) {
            inside_max = std::max(inside_max, sharpness[d]);
          } else if (labels[h] == a) {
            outside_min = std::min(outside_min, sharpness[d]);
          }
        }
      }
      const int32_t other = f == f0 ? f1 : f0;
      bool split = !in_strip[other] && outside_min > inside_max;
      // The faces of a across the strip's outline must stay joined through the faces of a around it.
      if (split) {
        split = stays_connected_without(
            t, labels, a, strip.data(), strip.size(), [&](int32_t g) { return in_strip[g] != 0; }, ring,
            stack);
      }
      for (const int32_t g : strip) {
        in_strip[g] = 0;
        if (split) labels[g] = first_new + static_cast<int32_t>(from.size());
      }
      if (split) {
        from.push_back(a);
        break;  // the crease is a boundary now
      }
    }
  }
  const int32_t made = static_cast<int32_t>(from.size());
  if (made == 0) return {};

  // Pass 2: a bevel the labels had split between the regions on its two sides gave a candidate in each;
  // candidates that meet across an edge that is no crease are one strip (named by the first found).
  std::vector<int32_t> root(made);
  for (int32_t k = 0; k < made; ++k) root[k] = k;
  auto find = [&](int32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (!interior(e) || crease(e)) continue;
    const int32_t x = labels[t.edge_face[2 * e]] - first_new, y = labels[t.edge_face[2 * e + 1]] - first_new;
    if (x < 0 || y < 0) continue;
    const int32_t rx = find(x), ry = find(y);
    root[std::max(rx, ry)] = std::min(rx, ry);
  }
  // Pass 3: a strip is kept when one of its candidates borders, across a crease, a region other than the
  // one it came from (the crease the watershed found: the strip lies between it and the crease inside the
  // region), and it spans at least kMinCreaseVertices vertices (fewer are a point defect: one or two
  // triangles between sharp edges). The faces of the others go back where they were; the kept ones are
  // numbered in the order found.
  auto group_of = [&](int32_t f) { return labels[f] < first_new ? -1 : find(labels[f] - first_new); };
  auto origin = [&](int32_t f) { return labels[f] < first_new ? labels[f] : from[labels[f] - first_new]; };
  std::vector<std::vector<int32_t>> group_corners(made);
  std::vector<char> beside_boundary_crease(made, 0);
  for (int32_t f = 0; f < t.face_count; ++f) {
    const int32_t k = group_of(f);
    if (k < 0) continue;
    auto& c = group_corners[k];
    c.insert(c.end(), &t.tri[3 * f], &t.tri[3 * f] + 3);
    for (int j = 0; j < 3; ++j) {
      const int32_t d = t.face_edge[3 * f + j];
      if (!crease(d)) continue;
      const int32_t h = across(t, d, f);
      if (group_of(h) != k && origin(h) != origin(f)) beside_boundary_crease[k] = 1;
    }
  }
  std::vector<int32_t> number(made, -1), parents;
  for (int32_t k = 0; k < made; ++k) {
    if (find(k) != k || !beside_boundary_crease[k]) continue;
    auto& c = group_corners[k];
    std::sort(c.begin(), c.end());
    if (std::unique(c.begin(), c.end()) - c.begin() < detail::kMinCreaseVertices) continue;
    number[k] = static_cast<int32_t>(parents.size());
    parents.push_back(from[k]);
  }
  for (int32_t& l : labels) {
    if (l < first_new) continue;
    const int32_t k = l - first_new, n = number[find(k)];
    l = n < 0 ? from[k] : first_new + n;
  }
  return parents;
}

}  // namespace basin
