// Quadric edge-collapse decimation (Garland & Heckbert 1997) that keeps region boundaries: the driver. Each
// stage is a file pair beside this one, owning its state:
//   collapse_mesh    the mesh as arrays, and the collapse on them
//   boundary_curves  which edges are curves, and how far a collapse takes a curve from its input course
//   candidates       what a collapse costs (quadrics, placements), and which edges wait to collapse
//   legality         whether a collapse keeps the surface manifold, its curves whole and its faces proper
// This file wires them: set up, cost every edge, collapse the cheapest legal ones in passes, report.
#include "basin/decimate.hpp"
#include "basin/decimate_options.hpp"

#include <algorithm>
#include <cstdlib>
#include <chrono>
#include <future>
#include <memory>
#include <cmath>
#include <limits>
#include <map>

#include "basin/error.hpp"
#include "basin/internal/chords.hpp"
#include "boundary_curves.hpp"
#include "candidates.hpp"
#include "collapse_mesh.hpp"
#include "given_up.hpp"
#include "legality.hpp"
#include "progress.hpp"
#include "separate_parts.hpp"
#include "working_scale.hpp"

namespace basin {

namespace {

using detail::BoundaryCurves;
using detail::Candidate;
using detail::CandidateList;
using detail::CollapseCosts;
using detail::CollapseMesh;
using detail::CollapseOption;
using detail::Legality;
using detail::Move;
using detail::Verdict;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

/// The stages of one decimation; each reads the ones above it.
struct Stages {
  CollapseMesh& mesh;
  BoundaryCurves& curves;
  CollapseCosts& costs;
  Legality& legality;
  CandidateList& candidates;
};

/// In cost order the candidates lie all over the mesh: each would wait on a chain of cache misses (the
/// vertex, its face list, the faces, their corners and input normals). Fetch those ahead, a link of the chain
/// at a time.
void prefetch_ahead(const Stages& s, size_t i, size_t window) {
  using detail::kPrefetchFaces, detail::kPrefetchList, detail::kPrefetchVertex;
  if (i + kPrefetchVertex < window) {
    const Candidate& c = s.candidates[i + kPrefetchVertex];
    s.candidates.prefetch_vertex(c.a);
    s.candidates.prefetch_vertex(c.b);
  }
  if (i + kPrefetchList < window) {
    const Candidate& c = s.candidates[i + kPrefetchList];
    s.mesh.prefetch_list(c.a);
    s.mesh.prefetch_list(c.b);
  }
  if (i + kPrefetchFaces < window) {
    const Candidate& c = s.candidates[i + kPrefetchFaces];
    for (const int32_t v : {c.a, c.b}) {
      for (int32_t f : s.mesh.faces(v)) {
        s.mesh.prefetch_corners(f);
        s.legality.prefetch_face(f);
      }
    }
  }
}

/// The cheapest placement of `cand` within the error bound that passes every legality check, or null. A
/// dearer fallback placement waits for its turn in cost order: tried now only if no candidate of this window
/// costs less than it (`next_cost`), else the edge keeps that cost for the next pass.
const CollapseOption* cheapest_legal(Stages& s, Candidate& cand, double next_cost, double max_error_sq,
                                     CollapseOption (&opt)[4], EdgeKind& ek, bool& error_stopped,
                                     Refusals& refused) {
  int n = s.costs.placements(cand.a, cand.b, opt, &ek);
  // A lone free option is the minimiser without its fallbacks (the full list always has the midpoint too).
  bool lazy = n == 1 && opt[0].move == Move::kFree;
  bool retried = false;
  Vec3 tried(0, 0, 0);
  for (int k = 0; k < n; ++k) {
    if (k > 0 && opt[k].cost > next_cost) {
      cand.cost = opt[k].cost;
      return nullptr;
    }
    if (opt[k].error > max_error_sq) {
      error_stopped = true;
      continue;  // (a refused minimiser's fallbacks cost more still)
    }
    if (retried && opt[k].move == Move::kFree && opt[k].point == tried) continue;  // refused already
    const Verdict v = s.legality.check(cand.a, cand.b, opt[k].move, opt[k].point);
    if (v == Verdict::kOk) return &opt[k];
    detail::count_refusal(v, refused);
    if (lazy) {  // the minimiser was refused: cost the fallbacks and go on in cost order
      lazy = false;
      retried = true;
      tried = opt[0].point;
      n = s.costs.placements(cand.a, cand.b, opt, &ek, true);
      k = -1;
    }
  }
  return nullptr;
}

/// `gone` disappears into `keep`, which moves to p: every stage's state follows.
void collapse_into(Stages& s, int32_t gone, int32_t keep, const Vec3& p) {
  s.costs.merge(gone, keep);
  s.curves.merge_features(gone, keep);  // reads the faces on the edge before they die
  s.mesh.collapse(gone, keep, p);
}

/// Makes the collapse `chosen` of `cand` (an edge of kind `ek`) and marks the vertices whose costs it
/// changed.
void collapse(Stages& s, const Candidate& cand, const CollapseOption& chosen, EdgeKind ek, uint32_t pass,
              const DecimateOptions& o) {
  // kFree keeps a (the smaller index) and moves it; the half-edge moves keep the target where it is.
  if (chosen.move == Move::kFree) {
    if (ek != EdgeKind::kInner) {
      // Both ends of a curve edge to one point: the curve's neighbours on either side get new segments.
      const int32_t x = s.curves.other_curve_neighbour(cand.a, cand.b, ek);
      const int32_t y = s.curves.other_curve_neighbour(cand.b, cand.a, ek);
      if (x >= 0 && y >= 0) {  // placements() offers the move only then
        s.curves.record_free_curve_collapse(cand.b, cand.a, x, y, chosen.point);
        s.candidates.touch(x, pass);
        s.candidates.touch(y, pass);
      }
    }
    collapse_into(s, cand.b, cand.a, chosen.point);
    s.candidates.touch(cand.a, pass);
    return;
  }
  const int32_t gone = chosen.move == Move::kBToA ? cand.b : cand.a;
  const int32_t keep = chosen.move == Move::kBToA ? cand.a : cand.b;
  if (ek != EdgeKind::kInner && o.curve_weight > 0) {
    // Along a curve: gone's other curve neighbour's segment changes too.
    const int32_t curve_next = s.curves.other_curve_neighbour(gone, keep, ek);
    s.curves.record_curve_collapse(gone, keep, curve_next);
    if (curve_next >= 0) s.candidates.touch(curve_next, pass);
  }
  collapse_into(s, gone, keep, s.mesh.position(keep));
  s.candidates.touch(keep, pass);
}

// Collapses run in passes (as meshoptimizer's do): the candidate edges are costed, the cheapest collapsed in
// cost order, and a vertex whose quadric or curve changed in this pass waits for the next one, so every
// collapse made is costed exactly and the order stays close to a greedy heap's without a heap's churn. The
// window of a pass is the cheapest `needed` edges (each collapse removes at most two faces), so late passes,
// which need few collapses, are nearly greedy.
/// Where collapse_in_passes left off, so that a run to a lower target goes on from there (LOD chains).
struct PassState {
  uint32_t pass = 0;           ///< passes made; 0: the candidates are not collected yet
  bool error_stopped = false;  ///< a candidate was dropped for exceeding the error bound
};

/// Where the collapses stopped above the target with none held back by max_error, separate parts go (the last
/// resort, DecimateOptions::remove_parts); then the stop reason.
void remove_parts_and_stop(Stages& s, const DecimateOptions& o, size_t target, DecimateReport& r,
                           const PassState& state) {
  if (s.mesh.live_faces() > target && !state.error_stopped && o.remove_parts && o.max_surface_distance > 0) {
    const detail::PartsRemoved gone =
        detail::remove_separate_parts(s.mesh, target, o.max_surface_distance * r.diagonal);
    r.parts_removed += gone.parts;
    r.part_faces_removed += gone.faces;
  }
  if (s.mesh.live_faces() <= target) {
    r.stop = StopReason::kTargetReached;
  } else {
    r.stop = state.error_stopped ? StopReason::kErrorBound : StopReason::kNoLegalCollapse;
  }
}

void collapse_in_passes(Stages& s, const DecimateOptions& o, size_t target, double max_error,
                        DecimateReport& r, PassState& state) {
  CandidateList& candidates = s.candidates;
  const double max_error_sq = max_error * max_error;
  // The fraction done is of the whole run's reduction (its input to its final target, r.target_faces), so
  // that the levels of a chain, each a call of this, report one 0 -> 1 between them.
  const size_t planned = r.faces_before > r.target_faces ? r.faces_before - r.target_faces : 1;
  auto done = [&] {
    return std::min(1.0, static_cast<double>(r.faces_before - s.mesh.live_faces()) / static_cast<double>(planned));
  };
  // Locals in the loop (a reference would be reloaded after every store it might alias), back in `state` at
  // the end.
  bool error_stopped = state.error_stopped;
  size_t window_scale = 1;  // grows while whole windows are refused
  uint32_t pass = state.pass;
  size_t next_progress = r.collapses + 4096;  // (r.collapses counts the levels before too)
  if (pass == 0) candidates.collect(max_error_sq, r.refused, error_stopped);
  while (s.mesh.live_faces() > target) {
    if (pass > 0) candidates.update(pass, max_error_sq, r.refused, error_stopped);
    if (candidates.empty()) break;
    ++pass;
    ++r.sweeps;
    const size_t needed = std::max<size_t>(1, (s.mesh.live_faces() - target) / 2);
    // At most a sixteenth of the edges a pass: the cheap edges collapses create (flat parts) wait at most a
    // pass behind dearer ones, which keeps the order near a greedy heap's.
    const size_t window =
        std::min(candidates.size(), std::min(needed, candidates.size() / 16 + 1) * window_scale);
    candidates.sort_window(window);
    size_t made = 0;
    for (size_t i = 0; i < window && s.mesh.live_faces() > target; ++i) {
      prefetch_ahead(s, i, window);
      Candidate& cand = candidates[i];
      // Past the window's end the next cost is the cheapest edge left out of it (sort_window puts it there).
      const double next_cost =
          i + 1 < candidates.size() ? candidates[i + 1].cost : std::numeric_limits<double>::infinity();
      if (!candidates.ready(cand, pass)) continue;
      CollapseOption opt[4];
      EdgeKind ek;
      const CollapseOption* chosen =
          cheapest_legal(s, cand, next_cost, max_error_sq, opt, ek, error_stopped, r.refused);
      if (!chosen) continue;
      collapse(s, cand, *chosen, ek, pass, o);
      ++made;
      ++r.collapses;
      r.max_error = std::max(r.max_error, std::sqrt(chosen->error));
      if (o.progress && r.collapses >= next_progress) {
        next_progress += 4096;
        if (!o.progress(done())) throw Cancelled();
      }
    }
    if (made > 0) {
      window_scale = 1;
    } else if (window == candidates.size()) {
      // Every candidate was tried on the current mesh and none is legal: go on with the drift limit relaxed,
      // then with the distance limit doubled (again at each such stop), else stop.
      if (!s.legality.relax_drift() && !s.legality.relax_distance()) break;
      window_scale = 1;
    } else {
      window_scale *= 4;
    }
  }
  state.pass = pass;
  state.error_stopped = error_stopped;
  remove_parts_and_stop(s, o, target, r, state);
  if (o.progress && !o.progress(target == r.target_faces ? 1.0 : done())) throw Cancelled();
}

/// The vertices `curves` need to stay within `tolerance` (mesh units) on their own vertices
/// (basin/internal/chords.hpp): a curve vertex that never moves (a corner, a junction, a locked or border
/// vertex) ends the curves through it. The decimator's curves are the metric's region boundaries plus the
/// creases and seams it keeps, so this is boundary_vertex_needs (tools/metrics) of what the run holds.
size_t curve_vertices_needed(const Mesh& mesh, const BoundaryCurves& curves, double tolerance) {
  auto on_curve = [&](Mesh::HalfedgeHandle h) {
    return curves.quick_edge_kind(mesh.from_vertex_handle(h).idx(), mesh.to_vertex_handle(h).idx()) ==
           EdgeKind::kBoundary;
  };
  auto fixed = [&](Mesh::VertexHandle v) {
    const VertexKind k = curves.kind(v.idx());
    return k != VertexKind::kInterior && k != VertexKind::kBoundary;
  };
  return detail::curve_vertices_needed(mesh, on_curve, fixed, tolerance);
}

/// One decimation with the constraints as the options give them; `record`, if given, gets the input's corner
/// vertices and region boundaries. With `levels` (face targets above the options' own, decreasing) and
/// `on_level`, the run stops at each level on its way and hands over the mesh it has there (a copy; the run
/// goes on from its own state), built into `level_mesh`'s mesh for that level when it is given.
DecimateReport decimate_once(const Mesh& mesh, Mesh& output, const DecimateOptions& options,
                             detail::InputRecord* record = nullptr,
                             const std::vector<size_t>* levels = nullptr,
                             const LevelCallback* on_level = nullptr, const LevelMesh* level_mesh = nullptr,
                             bool parts_only = false, int hold_distance_after = -1, bool* redo_held = nullptr,
                             const MeshArrays* surface = nullptr) {
  const auto t0 = Clock::now();
  if (mesh.n_faces() == 0) throw MeshError("decimate: the mesh has no faces");
  // Beyond about 1e154 squared distances overflow: costs would be infinite or NaN, and the cost order (a strict
  // weak order only over numbers) undefined. segment() refuses the same range.
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) {
      if (!(std::fabs(p[k]) <= 1e150)) {
        throw MeshError("decimate: vertex " + std::to_string(v.idx()) +
                        " has a coordinate that is not a number or beyond 1e150 in magnitude");
      }
    }
  }
  if (!options.corner_values.empty()) {
    if (options.corner_value_width == 0 || options.corner_value_width > kMaxCornerValues) {
      throw OptionError("corner values: " + std::to_string(options.corner_value_width) +
                        " values a corner; 1 to " + std::to_string(kMaxCornerValues) + " (kMaxCornerValues)");
    }
    const size_t expect = 3 * mesh.n_faces() * options.corner_value_width;
    if (options.corner_values.size() != expect) {
      throw OptionError("corner values: " + std::to_string(options.corner_values.size()) + " for " +
                        std::to_string(mesh.n_faces()) + " faces of " +
                        std::to_string(options.corner_value_width) + " values a corner (" +
                        std::to_string(expect) + " expected)");
    }
    for (float x : options.corner_values) {
      if (!std::isfinite(x)) throw OptionError("corner values: a value that is not a finite number");
    }
  }
  ConstraintOptions co;
  co.policy = options.policy;
  co.face_labels = options.face_labels;
  co.vertex_labels = options.vertex_labels;
  co.keep_borders = options.keep_borders;
  co.corner_angle_deg = options.corner_angle_deg;
  co.seam_corner_angle_deg = options.seam_corner_angle_deg;
  co.feature_angle_deg = options.feature_angle_deg;
  // With no weight on their planes the creases are not looked for (a pass over every face and edge).
  co.crease_angle_deg = options.crease_plane_weight > 0 ? options.crease_angle_deg : 180;
  co.threads = options.threads;
  co.seam_edges = options.seam_edges;
  co.edge_rules = false;
  Constraints constraints = classify(mesh, co);
  if (record) detail::record_boundaries(mesh, constraints.face_label, *record);

  DecimateReport r;
  r.faces_before = mesh.n_faces();
  r.vertices_before = mesh.n_vertices();
  r.diagonal = bbox_diagonal(mesh);
  for (size_t v = 0; v < constraints.vertex_kind.size(); ++v) {
    const VertexKind k = constraints.vertex_kind[v];
    ++r.vertex_kinds[static_cast<int>(k)];
    if (record && k == VertexKind::kCorner) record->corners.push_back(static_cast<int32_t>(v));
  }
  const double by_ratio = std::ceil(options.ratio * static_cast<double>(r.faces_before));
  r.target_faces = options.target_faces > 0 ? options.target_faces : static_cast<size_t>(by_ratio);
  const double max_error =
      options.max_error_absolute ? options.max_error : options.max_error * r.diagonal;

  CollapseMesh arrays(mesh);
  BoundaryCurves curves(arrays, std::move(constraints));
  // Curves the output cannot hold with the surface weigh as the surface does (DecimateOptions::
  // curve_vertex_share); the costs keep a reference to their options.
  DecimateOptions weighed = options;
  if (options.policy == BoundaryPolicy::kPreserve && options.curve_vertex_share < 1e9) {
    r.curve_vertices_needed = curve_vertices_needed(mesh, curves, options.curve_tolerance * r.diagonal);
    if (static_cast<double>(r.curve_vertices_needed) >
        options.curve_vertex_share * static_cast<double>(r.target_faces) / 2) {
      r.curve_weights_lowered = options.curve_weight > 1 || options.crease_weight > 1;
      weighed.curve_weight = std::min(1.0, options.curve_weight);
      weighed.crease_weight = std::min(1.0, options.crease_weight);
    }
  }
  detail::InputNormals normals;  // measured with the quadrics, kept by legality
  CollapseCosts costs(arrays, curves, weighed, options.curve_tolerance * r.diagonal, normals);
  Legality legality(arrays, curves, std::move(normals), options, mesh, r.diagonal, surface);
  // `hold_distance_after` doublings of the distance limit at most; with `redo_held`, as many as it takes, and
  // past that many a run that stops short is left unwritten (below).
  if (hold_distance_after >= 0 && !redo_held) legality.hold_distance(hold_distance_after);
  CandidateList candidates(arrays, curves, costs, options);
  Stages stages{arrays, curves, costs, legality, candidates};
  r.seconds_setup = seconds_since(t0);
  PassState state;
  auto finish = [&](Mesh& out, DecimateReport& rep) {
    const auto t2 = Clock::now();
    arrays.write(out, curves.constraints().face_label, curves.constraints().vertex_label,
                 curves.constraints().face_seam, rep);
    rep.faces_after = out.n_faces();
    rep.vertices_after = out.n_vertices();
    rep.max_error_relative = rep.diagonal > 0 ? rep.max_error / rep.diagonal : 0;
    rep.seconds_output = seconds_since(t2);
  };
  // Each level's mesh is built, and handed over, on a thread of its own while the collapses go on (building
  // an OpenMesh mesh is most of a level's cost); the levels reach the callback in order, each after the one
  // before.
  std::shared_future<void> handed;
  if (levels && on_level) {
    for (size_t i = 0; i < levels->size(); ++i) {
      const auto t1 = Clock::now();
      collapse_in_passes(stages, options, (*levels)[i], max_error, r, state);
      r.seconds_collapse += seconds_since(t1);
      auto level = std::make_shared<DecimateReport>(r);
      level->target_faces = (*levels)[i];
      auto snap = std::make_shared<CollapseMesh::Snapshot>(arrays.take(
          curves.constraints().face_label, curves.constraints().vertex_label, curves.constraints().face_seam));
      handed = std::async(std::launch::async, [i, level, snap, before = handed, on_level, level_mesh]() {
                 const auto t2 = Clock::now();
                 Mesh own;
                 Mesh& out = level_mesh ? (*level_mesh)(i) : own;
                 CollapseMesh::build(std::move(*snap), out, *level);
                 level->faces_after = out.n_faces();
                 level->vertices_after = out.n_vertices();
                 level->max_error_relative = level->diagonal > 0 ? level->max_error / level->diagonal : 0;
                 level->seconds_output = seconds_since(t2);
                 if (before.valid()) before.get();
                 (*on_level)(i, out, *level);
               }).share();
    }
  }
  const auto t1 = Clock::now();
  if (parts_only) {
    remove_parts_and_stop(stages, options, r.target_faces, r, state);
  } else {
    collapse_in_passes(stages, options, r.target_faces, max_error, r, state);
  }
  r.seconds_collapse += seconds_since(t1);
  // `redo_held` (decimate_held): a run that stops short after more doublings of its distance limit than it
  // may take is left unwritten, the input as it was, to be made again with the limit held.
  if (redo_held && r.stop == StopReason::kNoLegalCollapse && arrays.live_faces() > r.target_faces &&
      legality.distance_relaxations() > hold_distance_after) {
    *redo_held = true;
    return r;
  }
  finish(output, r);  // (output may be mesh itself: the arrays hold all that is read of it)
  if (handed.valid()) handed.get();  // rethrows what a level's build or callback threw
  return r;
}

// The surface-distance limit doubles at each stop with no legal collapse so that a run can reach its target. A
// run that stops short all the same has paid for nothing with the collapses far from the surface that the
// last doublings let through: the monkey under lock at 25% stopped at 714 faces with 11.2% Hausdorff (2.2%
// without lock), and pico-4 at 10% without constraint at 479 faces for 453 with 25.9%. Such a run is made again
// with the limit doubling at most kShortRunDoublings times (4% of the diagonal by default; under lock never:
// lock's early stop is where its locks stop it), and that one is the result: pico-4 then stops at 509 faces
// with 4.4% (bench/README.md, "Runs that stop short").
constexpr int kShortRunDoublings = 2;

DecimateReport decimate_held(const Mesh& input, Mesh& output, const DecimateOptions& options) {
  const int allowed = options.policy == BoundaryPolicy::kLock ? 0 : kShortRunDoublings;
  // The first run's limit doubles freely; it writes its output only when it is the result, so the input
  // (which output may be) is still there for the second.
  bool redo = false;
  const DecimateReport r = decimate_once(input, output, options, nullptr, nullptr, nullptr, nullptr, false, allowed,
                                         &redo);
  if (!redo) return r;
  return decimate_once(input, output, options, nullptr, nullptr, nullptr, nullptr, false, allowed);
}

/// Face labels with every region of less than `min_share` of the area merged into the neighbour it shares the
/// longest boundary with, smallest region first; `merged` counts the regions that went and `renamed` gets
/// where each went. A region without a neighbour (a part of its own) stays. One pass over the edges: the
/// regions' adjacency is merged as they are.
std::vector<int32_t> merge_small_regions(const Mesh& mesh, std::vector<int32_t> labels, double min_share,
                                         size_t& merged, detail::Renamed& renamed) {
  merged = 0;
  std::map<int32_t, double> area;
  double total = 0;
  for (auto f : mesh.faces()) {
    const double s = face_area(mesh, f);
    area[labels[f.idx()]] += s;
    total += s;
  }
  std::map<int32_t, std::map<int32_t, double>> shared;  // label -> neighbour -> boundary length
  for (auto e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const int32_t x = labels[mesh.face_handle(mesh.halfedge_handle(e, 0)).idx()];
    const int32_t y = labels[mesh.face_handle(mesh.halfedge_handle(e, 1)).idx()];
    if (x == y) continue;
    const double len = mesh.calc_edge_length(e);
    shared[x][y] += len;
    shared[y][x] += len;
  }
  std::map<int32_t, int32_t> into;  // a merged label -> the label it went into (followed to the end)
  auto find = [&into](int32_t l) {
    for (auto it = into.find(l); it != into.end(); it = into.find(l)) l = it->second;
    return l;
  };
  std::vector<std::pair<double, int32_t>> order;  // smallest first; ties by label
  for (const auto& [label, a] : area) order.emplace_back(a, label);
  std::sort(order.begin(), order.end());
  for (const auto& [unused, label] : order) {
    if (area[label] >= min_share * total) continue;  // grown past the share by what merged into it
    std::map<int32_t, double> lengths;               // by the current label of each neighbour
    for (const auto& [n, len] : shared[label]) {
      const int32_t now = find(n);
      if (now != label) lengths[now] += len;
    }
    if (lengths.empty()) continue;
    int32_t to = lengths.begin()->first;
    for (const auto& [n, len] : lengths) {
      if (len > lengths[to]) to = n;
    }
    into[label] = to;
    area[to] += area[label];
    for (const auto& [n, len] : lengths) {
      if (n != to) shared[to][n] += len;
    }
    ++merged;
  }
  if (merged > 0) {
    for (int32_t& l : labels) l = find(l);
  }
  for (const auto& [label, unused] : into) renamed[label] = find(label);
  return labels;
}

/// `next` ran on the output of `r`: one report for both.
/// The corner values (DecimateOptions::corner_values, `width` a corner) of `out`, a decimation of the mesh
/// whose corners were `tri` (report `r`): a corner takes its vertex's values on the face it was, or, where
/// the collapses brought the vertex to that face, its values on a face it had (the one set of values of a
/// vertex off the seams).
std::vector<float> corner_values_after(const std::vector<int32_t>& tri, const std::vector<float>& values,
                                       size_t width, const Mesh& out, const DecimateReport& r) {
  std::vector<int32_t> any_corner(r.vertices_before, -1);
  for (size_t c = 0; c < tri.size(); ++c) {
    if (any_corner[static_cast<size_t>(tri[c])] < 0) any_corner[static_cast<size_t>(tri[c])] = static_cast<int32_t>(c);
  }
  std::vector<float> next;
  next.reserve(3 * out.n_faces() * width);
  for (auto f : out.faces()) {
    const size_t from = static_cast<size_t>(r.source_face[static_cast<size_t>(f.idx())]);
    for (auto v : out.fv_range(f)) {
      const int32_t sv = r.source_vertex[static_cast<size_t>(v.idx())];
      size_t c = static_cast<size_t>(any_corner[static_cast<size_t>(sv)]);
      for (size_t k = 0; k < 3; ++k) {
        if (tri[3 * from + k] == sv) c = 3 * from + k;
      }
      next.insert(next.end(), values.begin() + static_cast<long>(c * width),
                  values.begin() + static_cast<long>((c + 1) * width));
    }
  }
  return next;
}

void append_stage(DecimateReport& r, const DecimateReport& next) {
  r.collapses += next.collapses;
  r.sweeps += next.sweeps;
  r.max_error = std::max(r.max_error, next.max_error);
  r.max_error_relative = r.diagonal > 0 ? r.max_error / r.diagonal : 0;
  r.stop = next.stop;
  r.refused += next.refused;
  r.parts_removed += next.parts_removed;
  r.part_faces_removed += next.part_faces_removed;
  r.faces_after = next.faces_after;
  r.vertices_after = next.vertices_after;
  r.face_labels = next.face_labels;
  r.vertex_labels = next.vertex_labels;
  r.seam_edges = next.seam_edges;
  std::vector<int32_t> faces(next.source_face.size());
  for (size_t i = 0; i < faces.size(); ++i) faces[i] = r.source_face[next.source_face[i]];
  r.source_face = std::move(faces);
  std::vector<int32_t> source(next.source_vertex.size());
  for (size_t i = 0; i < source.size(); ++i) source[i] = r.source_vertex[next.source_vertex[i]];
  r.source_vertex = std::move(source);
  r.seconds_setup += next.seconds_setup;
  r.seconds_collapse += next.seconds_collapse;
  r.seconds_output += next.seconds_output;
}

// Under preserve a run that stops short of its target with no legal collapse left goes on with less kept, a
// step at a time, each only if the one before stops short too: creases that are not region boundaries no
// longer count as curves; then regions under 1% of the area merge into a neighbour. A
// region of 1% or more stays one patch with the same neighbours: where only those boundaries are left, the
// run stops short (the fine cube ends as the 12-triangle cube). Each step starts from the output of the one
// before (its quadrics from that mesh), the first two only up to the error a plain probe needs for the target
// (below). lock keeps its strict meaning and its early stop.
//
// Every stage holds its surface-distance limit as a plain run that stops short does (decimate_held,
// kShortRunDoublings): a first stage that stops short after more doublings runs again with the limit held,
// and the stages after it hold it from the start. With the limit doubling freely, a stage reached its
// target by collapses far from the surface: htc-vive-focus-3's ring at 10% came out a triangle, its region
// boundaries simplified to a few chords (13.3% Hausdorff, 2.1% for the plain run; 5.1% held). The later
// stages measure the limit to the input, not to the mesh they start from, so that it does not add up stage
// by stage (meta-quest-touch-pro at 10% with its attributes: 7.4% -> 4.7%; featuretype at 10% 1.35x ->
// 1.20x the plain run; bench/README.md, "Borders under preserve").
//
/// decimate() under preserve, its relaxation steps included, without the measures of what it gave up:
/// `record`, if given, gets the input's corners and boundaries, and `renamed` what the steps merged (composed
/// with what it held). `probing` false: the steps without the plain probe's bound (the run a bounded one that
/// ends short is compared with).
DecimateReport preserve_in_steps(const Mesh& input, Mesh& output, const DecimateOptions& options,
                                 detail::InputRecord* record, detail::Renamed& renamed, bool probing = true) {
  const bool values = !options.corner_values.empty();
  std::vector<int32_t> tri = values ? to_arrays(input).triangles : std::vector<int32_t>{};
  // Separate parts go only after the steps (a last stage of their own).
  DecimateOptions o = options;
  o.remove_parts = false;
  const bool creases = o.feature_angle_deg < 180;
  // With creases the first stage may have to run again from the input (below): where output is the input,
  // its flat arrays are kept (a third of a mesh copy's time), to rebuild it from if need be.
  const bool aliased = &input == &output;
  // Kept too as the surface every later stage's distance limit is measured to (the input's, not the stage's).
  const MeshArrays input_arrays = aliased ? to_arrays(input) : MeshArrays{};
  std::unique_ptr<const MeshArrays> own_arrays;
  auto surface = [&]() -> const MeshArrays* {
    if (aliased) return &input_arrays;
    if (!own_arrays) own_arrays = std::make_unique<const MeshArrays>(to_arrays(input));
    return own_arrays.get();
  };
  bool redo = false;
  DecimateReport r =
      decimate_once(input, output, o, record, nullptr, nullptr, nullptr, false, kShortRunDoublings, &redo);
  if (redo) {
    if (record) *record = detail::InputRecord{};
    r = decimate_once(input, output, o, record, nullptr, nullptr, nullptr, false, kShortRunDoublings);
  }
  o.target_faces = r.target_faces;
  o.progress = nullptr;
  if (!std::isinf(o.max_error)) {
    o.max_error = options.max_error_absolute ? options.max_error : options.max_error * r.diagonal;
    o.max_error_absolute = true;
  }
  // A first stage that stops short has spent its last collapses on what its curves left: crease vertices
  // moved along their creases however far that took the surface (a chamfer's edge into its corner), small
  // regions' boundaries simplified past their shape, where an unconstrained run takes the same faces for a
  // fraction of that error. A plain probe from the input says what error the target costs; the first stage
  // runs again up to that error, and so does the creases' step after it, so that the constraints give way
  // before they cost the surface more than the probe did. The small regions' step has no bound.
  double bound = std::numeric_limits<double>::infinity();  // finite: the first stage ran again up to it
  bool probe_bounded = false;  // the last stage ran up to the probe's error, below the options' bound
  std::unique_ptr<const Mesh> rebuilt;
  const bool first_short = r.stop == StopReason::kNoLegalCollapse && r.faces_after > r.target_faces;
  if (creases && first_short && aliased) {
    BuildReport built;
    rebuilt = std::make_unique<const Mesh>(from_arrays(input_arrays, &built));
    if (built.faces_added != built.faces_in) rebuilt.reset();  // (OpenMesh refused an order it took before)
  }
  const Mesh* start = aliased ? rebuilt.get() : &input;
  detail::Renamed renamed_before;  // with a bound: what renamed held, for the run without it
  if (probing && creases && first_short && start) {
    DecimateOptions po = o;
    po.policy = BoundaryPolicy::kNone;
    // The probe's error is the surface's alone: with its creases' planes it would count what holding them
    // costs, and bound the stages after it less (the corpus table: preserve / best peer 0.701 with them,
    // 0.696 without).
    po.crease_plane_weight = 0;
    Mesh probe;
    const double probe_error = decimate_once(*start, probe, po).max_error;
    if (probe_error < r.max_error) {
      bound = std::min(o.max_error, probe_error);
      DecimateOptions bo = o;
      bo.max_error = bound;
      bo.max_error_absolute = true;
      if (record) *record = detail::InputRecord{};
      renamed_before = renamed;
      r = decimate_once(*start, output, bo, record, nullptr, nullptr, nullptr, false, kShortRunDoublings);
      probe_bounded = bound < o.max_error;
    }
  }
  // Each later stage starts from the one before: output.
  Mesh& mesh = output;
  bool values_current = false;  // o.corner_values are the current mesh's
  // The last step (kNone) keeps every constraint and removes separate parts.
  for (Relaxation step : {Relaxation::kCreases, Relaxation::kSmallRegions, Relaxation::kNone}) {
    // A stage the probe's bound stopped goes on as one that found no legal collapse.
    const bool stopped_short =
        r.stop == StopReason::kNoLegalCollapse || (r.stop == StopReason::kErrorBound && probe_bounded);
    if (!stopped_short || r.faces_after <= r.target_faces) break;
    if (step == Relaxation::kNone && !options.remove_parts) break;
    switch (step) {
      case Relaxation::kCreases: o.feature_angle_deg = 180; break;
      case Relaxation::kSmallRegions: {
        if (!r.face_labels.empty()) {
          detail::Renamed merged;
          r.face_labels = merge_small_regions(mesh, r.face_labels, 0.01, r.regions_merged, merged);
          if (r.regions_merged > 0) detail::compose_renamed(renamed, merged);
        }
        // With no region to merge, a creases' step the probe stopped goes on without the bound.
        if (r.regions_merged == 0 && !probe_bounded) continue;
        break;
      }
      case Relaxation::kNone: o.remove_parts = true; break;
    }
    o.face_labels = r.face_labels;
    o.vertex_labels = r.vertex_labels;
    if (!options.seam_edges.empty()) o.seam_edges = r.seam_edges;
    // The curve tolerance is a fraction of the diagonal: the input's, not this stage's.
    const double diagonal = bbox_diagonal(mesh);
    if (diagonal > 0) o.curve_tolerance = std::min(1.0, options.curve_tolerance * r.diagonal / diagonal);
    if (values && !values_current) {
      // Each stage starts from the mesh before it: the corner values follow (r is the first stage's report).
      o.corner_values = corner_values_after(tri, options.corner_values, options.corner_value_width, mesh, r);
      values_current = true;
    }
    if (values) tri = to_arrays(mesh).triangles;
    // (The last stage removes parts and collapses nothing: its collapses would be a fresh run's, with limits
    // measured from this stage's mesh.)
    DecimateOptions so = o;
    probe_bounded = step == Relaxation::kCreases && bound < o.max_error;
    if (probe_bounded) {
      so.max_error = bound;
      so.max_error_absolute = true;
    }
    const DecimateReport next =
        decimate_once(mesh, mesh, so, nullptr, nullptr, nullptr, nullptr, step == Relaxation::kNone,
                      kShortRunDoublings, nullptr, surface());
    if (values) o.corner_values = corner_values_after(tri, o.corner_values, o.corner_value_width, mesh, next);
    append_stage(r, next);
    if (step == Relaxation::kCreases || (step == Relaxation::kSmallRegions && r.regions_merged > 0)) {
      r.relaxation = step;
    }
  }
  if (std::isfinite(bound) && r.faces_after > r.target_faces) {
    // Short of the target after the bounded stages too: the steps without the probe may reach further (the
    // small regions' step merges on the mesh it starts from, and finds less to merge on a bounded stage's).
    // The run with fewer faces is kept, the bounded one on a tie.
    detail::Renamed alt_renamed = renamed_before;
    detail::InputRecord alt_record;
    Mesh alt;
    DecimateReport ar = preserve_in_steps(*start, alt, options, record ? &alt_record : nullptr, alt_renamed, false);
    if (ar.faces_after < r.faces_after) {
      output = std::move(alt);
      renamed = std::move(alt_renamed);
      if (record) *record = std::move(alt_record);
      r = std::move(ar);
    }
  }
  return r;
}

}  // namespace

DecimateReport decimate(Mesh& mesh, const DecimateOptions& options) {
  return decimate(mesh, mesh, options);
}

DecimateReport decimate(const Mesh& input, Mesh& output, const DecimateOptions& options) {
  if (const int e = detail::working_scale_exponent(input); e != 0) {
    Mesh scaled = detail::scaled_copy(input, e);
    DecimateReport r = decimate(scaled, output, detail::scaled_options(options, e));
    detail::scale_points(output, -e);
    detail::unscale_report(r, e);
    return r;
  }
  validate(options);
  if (options.policy != BoundaryPolicy::kPreserve) return decimate_held(input, output, options);
  detail::InputRecord record;  // the input's corners and boundaries, to measure what was given up
  detail::Renamed renamed;
  DecimateReport r = preserve_in_steps(input, output, options, &record, renamed);
  detail::measure_given_up(record, output, renamed, options.curve_tolerance * r.diagonal, r);
  return r;
}

// A chain's levels are one run's stops on its way down: the quadrics, the curves' records and the drift
// limit go on from each level to the next. Under preserve, whose relaxation steps restart from a stage's
// output, each level runs decimate()'s steps on the level before, its report composed with theirs, and what
// it gave up is measured against the chain's input.
DecimateReport decimate_chain(Mesh& mesh, const DecimateOptions& options, const std::vector<size_t>& targets,
                              const LevelCallback& on_level) {
  return decimate_chain(mesh, mesh, options, targets, nullptr, on_level);
}

DecimateReport decimate_chain(const Mesh& input, Mesh& output, const DecimateOptions& options,
                              const std::vector<size_t>& targets, const LevelMesh& level_mesh,
                              const LevelCallback& on_level) {
  if (const int e = detail::working_scale_exponent(input); e != 0) {
    // Each level is scaled back before the caller sees it: in place where it is the caller's (its
    // level_mesh, or `output` at the last level), else in a copy (the run goes on from the mesh it handed).
    Mesh scaled = detail::scaled_copy(input, e);
    std::vector<Mesh*> callers(targets.size(), nullptr);
    LevelMesh built_in;
    if (level_mesh) {
      built_in = [&](size_t i) -> Mesh& {
        Mesh& m = level_mesh(i);
        if (i < callers.size()) callers[i] = &m;
        return m;
      };
    }
    bool output_scaled_back = false;
    const LevelCallback scaled_back = [&](size_t i, const Mesh& m, const DecimateReport& rep) {
      DecimateReport r = rep;
      detail::unscale_report(r, e);
      Mesh* own = i < callers.size() && callers[i] == &m ? callers[i] : nullptr;
      if (!own && i + 1 == targets.size() && &m == &output) {
        own = &output;
        output_scaled_back = true;
      }
      if (own) {
        detail::scale_points(*own, -e);
        on_level(i, *own, r);
        return;
      }
      Mesh copy = m;
      detail::scale_points(copy, -e);
      on_level(i, copy, r);
    };
    DecimateReport r =
        decimate_chain(scaled, output, detail::scaled_options(options, e), targets, built_in, scaled_back);
    if (!output_scaled_back) detail::scale_points(output, -e);
    detail::unscale_report(r, e);
    return r;
  }
  validate(options);
  if (targets.empty()) throw OptionError("decimate_chain: no level to reach");
  for (size_t i = 0; i < targets.size(); ++i) {
    if (targets[i] == 0 || (i > 0 && targets[i] >= targets[i - 1])) {
      throw OptionError("decimate_chain: level face counts must be positive and decreasing");
    }
  }
  // One 0 -> 1 over the chain: without preserve its one run's (collapse_in_passes reports the whole run's
  // fraction at every level); under preserve each level's run in its share of the chain's reduction.
  const detail::CallProgress progress(options.progress, false);
  if (options.policy != BoundaryPolicy::kPreserve) {
    DecimateOptions o = options;
    o.target_faces = targets.back();
    o.progress = progress.span(0, 1);
    const std::vector<size_t> levels(targets.begin(), targets.end() - 1);
    DecimateReport r =
        decimate_once(input, output, o, nullptr, &levels, &on_level, level_mesh ? &level_mesh : nullptr);
    on_level(targets.size() - 1, output, r);
    return r;
  }
  DecimateReport r;
  DecimateOptions o = options;
  const double faces = static_cast<double>(input.n_faces());
  const double planned = std::max(1.0, faces - static_cast<double>(targets.back()));
  auto share = [&](size_t i) {  // of the chain's reduction, at level i's target
    return i + 1 == targets.size() ? 1.0 : std::clamp((faces - static_cast<double>(targets[i])) / planned, 0.0, 1.0);
  };
  if (&output != &input) output = input;
  Mesh& mesh = output;
  detail::InputRecord record;  // the first level's input: every level says what it gave up of it
  detail::Renamed renamed;
  for (size_t i = 0; i < targets.size(); ++i) {
    o.target_faces = targets[i];
    o.progress = progress.span(i == 0 ? 0.0 : share(i - 1), share(i));
    const std::vector<int32_t> tri = o.corner_values.empty() ? std::vector<int32_t>{} : to_arrays(mesh).triangles;
    const DecimateReport next = preserve_in_steps(mesh, mesh, o, i == 0 ? &record : nullptr, renamed);
    if (!tri.empty()) o.corner_values = corner_values_after(tri, o.corner_values, o.corner_value_width, mesh, next);
    if (i == 0) {
      r = next;
    } else {
      append_stage(r, next);
      r.target_faces = next.target_faces;
      r.relaxation = std::max(r.relaxation, next.relaxation);
      r.regions_merged += next.regions_merged;
    }
    detail::measure_given_up(record, mesh, renamed, options.curve_tolerance * r.diagonal, r);
    if (level_mesh && i + 1 < targets.size()) {
      Mesh& kept = level_mesh(i);  // the run goes on in `mesh`: the level is a copy
      kept = mesh;
      on_level(i, kept, r);
    } else {
      on_level(i, mesh, r);
    }
    // The next level's labels and seams are this one's output's.
    o.face_labels = next.face_labels;
    o.vertex_labels = next.vertex_labels;
    o.seam_edges = next.seam_edges;
  }
  return r;
}

const char* to_string(StopReason s) {
  switch (s) {
    case StopReason::kTargetReached: return "target reached";
    case StopReason::kErrorBound: return "error bound reached";
    case StopReason::kNoLegalCollapse: return "no legal collapse left";
  }
  return "?";
}

const char* to_string(Relaxation s) {
  switch (s) {
    case Relaxation::kNone: return "none";
    case Relaxation::kCreases: return "creases";
    case Relaxation::kSmallRegions: return "small regions";
  }
  return "?";
}

const char* to_string(Placement p) { return p == Placement::kOptimal ? "optimal" : "endpoint"; }

Placement parse_placement(const std::string& s) {
  if (s == "optimal") return Placement::kOptimal;
  if (s == "endpoint") return Placement::kEndpoint;
  throw OptionError("unknown placement '" + s + "' (optimal, endpoint)");
}

}  // namespace basin
