// Boundary refinement (refine.hpp): faces next to a boundary take a neighbour's region where that puts the
// boundary on sharper edges.
#include "basin/refine.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

#include "basin/error.hpp"

namespace basin {

namespace {

// The face across edge e from face f, or -1 on a border.
int32_t across(const Topology& t, int32_t e, int32_t f) {
  const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
  return f0 == f ? f1 : f0;
}

// Whether the faces of f's region that share an edge with f stay connected to each other once f leaves the
// region, through faces of the region around f's corners. Connected there means connected anywhere, so a
// connected region stays connected; the converse need not hold, and a move this refuses is only not made.
// `ring` and `stack` are scratch.
bool stays_connected(const Topology& t, const std::vector<int32_t>& labels, int32_t f,
                     std::vector<int32_t>& ring, std::vector<int32_t>& stack) {
  const int32_t a = labels[f];
  int32_t first = -1, sides = 0;
  for (int k = 0; k < 3; ++k) {
    const int32_t g = across(t, t.face_edge[3 * f + k], f);
    if (g >= 0 && labels[g] == a) {
      ++sides;
      if (first < 0) first = g;
    }
  }
  if (sides <= 1) return true;
  ring.clear();
  for (int k = 0; k < 3; ++k) {
    const int32_t v = t.tri[3 * f + k];
    for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) {
      const int32_t g = t.vf[i];
      if (g != f && labels[g] == a && std::find(ring.begin(), ring.end(), g) == ring.end()) ring.push_back(g);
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
  for (int k = 0; k < 3; ++k) {
    const int32_t g = across(t, t.face_edge[3 * f + k], f);
    if (g >= 0 && labels[g] == a && std::find(ring.begin(), ring.end(), g) != ring.end()) return false;
  }
  return true;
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

}  // namespace

RefineReport refine_boundaries(const Topology& t, const std::vector<double>& sharpness,
                               std::vector<int32_t>& labels) {
  if (sharpness.size() != static_cast<size_t>(t.edge_count)) {
    throw OptionError("refine_boundaries: " + std::to_string(sharpness.size()) + " edge angles for " +
                      std::to_string(t.edge_count) + " edges");
  }
  if (labels.size() != static_cast<size_t>(t.face_count)) {
    throw OptionError("refine_boundaries: " + std::to_string(labels.size()) + " labels for " +
                      std::to_string(t.face_count) + " faces");
  }
  int32_t label_count = 0;
  for (int32_t l : labels) {
    if (l < 0) throw OptionError("refine_boundaries: a face label is negative");
    label_count = std::max(label_count, l + 1);
  }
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

}  // namespace basin
