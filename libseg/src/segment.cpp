#include "basin/segment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include "basin/error.hpp"
#include "basin/internal/memory.hpp"
#include "basin/internal/threads.hpp"
#include "basin/segment_options.hpp"

namespace basin {

namespace {

constexpr double kPi = 3.14159265358979323846;

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void report(const SegmentOptions& o, double fraction, const char* stage) {
  if (o.progress && !o.progress(fraction, stage)) throw Cancelled();
}

// Face labels, vertex labels and region records from the node labels of the current cut.
void label_faces_and_regions(Segmentation& s) {
  const Topology& t = *s.topology;
  const bool by_edge = s.graph_kind == GraphKind::kEdge;
  const std::vector<double>& nh = s.node_height;
  // The node of face f's k-th corner (vertex) or side (edge).
  auto node = [&](int32_t f, int k) { return by_edge ? t.face_edge[3 * f + k] : t.tri[3 * f + k]; };
  auto lower = [&](int32_t a, int32_t b) { return nh[a] < nh[b] || (nh[a] == nh[b] && a < b); };

  // Each face's node region first, then renumbered in place by first face; node regions that received no face
  // are dropped.
  std::vector<int32_t>& labels = s.face_labels;
  if (labels.size() != static_cast<size_t>(t.face_count)) assign_large(labels, t.face_count, 0);
#pragma omp parallel for schedule(static) if (t.face_count > kParallelMinElements)
  for (int32_t f = 0; f < t.face_count; ++f) {
    const int32_t a = node(f, 0), b = node(f, 1), c = node(f, 2);
    const int32_t la = s.node_labels[a], lb = s.node_labels[b], lc = s.node_labels[c];
    if (la == lb && lb == lc) {
      labels[f] = la;
      continue;
    }
    int32_t low = a;
    if (lower(b, low)) low = b;
    if (lower(c, low)) low = c;
    labels[f] = s.node_labels[low];
  }
  const int32_t node_regions = s.basin_region.empty()
                                   ? 0
                                   : 1 + *std::max_element(s.basin_region.begin(), s.basin_region.end());
  std::vector<int32_t> id(node_regions, -1);
  int32_t count = 0;
  for (int32_t f = 0; f < t.face_count; ++f) {
    int32_t& r = id[labels[f]];
    if (r < 0) r = count++;
    labels[f] = r;
  }

  // Per-region depth and minimum are those of the node regions (the merge's own quantities).
  const std::vector<double> depth = region_depths(s.hierarchy, s.basin_region, node_regions);
  const std::vector<double> lo = region_minima(s.hierarchy, s.basin_region, node_regions);
  s.regions.assign(count, Region{});
  for (int32_t r = 0; r < node_regions; ++r) {
    if (id[r] < 0) continue;
    Region& reg = s.regions[id[r]];
    reg.id = id[r];
    reg.min_height = lo[r];
    reg.depth = depth[r];
  }
  // Three independent passes, one per free thread: the regions' faces and areas, their neighbours (distinct
  // members of the regions), and the vertex labels. Each is the serial pass it was, so nothing is summed in
  // another order.
#pragma omp parallel sections if (t.face_count > kParallelMinElements)
  {
#pragma omp section
    {
      // Each region's face list is reserved at its final size: grown by doubling it would touch about twice
      // the memory.
      std::vector<int32_t> faces_of(count, 0);
      for (int32_t f = 0; f < t.face_count; ++f) ++faces_of[s.face_labels[f]];
      for (int32_t r = 0; r < count; ++r) s.regions[r].faces.reserve(faces_of[r]);
      for (int32_t f = 0; f < t.face_count; ++f) {
        Region& reg = s.regions[s.face_labels[f]];
        reg.faces.push_back(f);
        reg.area += t.face_area[f];
      }
    }
#pragma omp section
    {
      for (int32_t e = 0; e < t.edge_count; ++e) {
        const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
        if (f0 < 0 || f1 < 0) continue;
        const int32_t a = s.face_labels[f0], b = s.face_labels[f1];
        if (a == b) continue;
        s.regions[a].neighbours.push_back(b);
        s.regions[b].neighbours.push_back(a);
      }
      for (Region& reg : s.regions) {
        std::sort(reg.neighbours.begin(), reg.neighbours.end());
        reg.neighbours.erase(std::unique(reg.neighbours.begin(), reg.neighbours.end()), reg.neighbours.end());
      }
    }
#pragma omp section
    {
      // Vertex labels: the vertex's own node region for the vertex graph (when that region kept faces), else
      // the region of the lowest-height node among the vertex's faces' nodes that touch it.
      assign_large(s.vertex_labels, t.vertex_count, -1);
      for (int32_t v = 0; v < t.vertex_count; ++v) {
        if (!by_edge) {
          const int32_t r = s.node_labels[v];
          if (r >= 0 && id[r] >= 0 && t.vf_offset[v] != t.vf_offset[v + 1]) {
            s.vertex_labels[v] = id[r];
            continue;
          }
        }
        int32_t best = -1;
        for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) {
          const int32_t f = t.vf[i];
          for (int k = 0; k < 3; ++k) {
            int32_t n = node(f, k);
            if (by_edge && t.edge_vertex[2 * n] != v && t.edge_vertex[2 * n + 1] != v) continue;
            if (id[s.node_labels[n]] < 0) continue;
            if (best < 0 || lower(n, best)) best = n;
          }
        }
        if (best >= 0) {
          s.vertex_labels[v] = id[s.node_labels[best]];
        } else if (t.vf_offset[v] != t.vf_offset[v + 1]) {
          s.vertex_labels[v] = s.face_labels[t.vf[t.vf_offset[v]]];
        }
      }
    }
  }
}

void apply_cut(Segmentation& s, double threshold, int regions, double min_depth) {
  s.effective_threshold = regions > 0 ? 0.0 : std::max(threshold * s.height_range, min_depth);
  s.basin_region =
      regions > 0 ? cut_by_count(s.hierarchy, regions) : cut_by_threshold(s.hierarchy, s.effective_threshold);
  const int32_t n = static_cast<int32_t>(s.basins.label.size());
  assign_large(s.node_labels, static_cast<size_t>(n), -1);
#pragma omp parallel for schedule(static) if (n > kParallelMinElements)
  for (int32_t v = 0; v < n; ++v) {
    const int32_t b = s.basins.label[v];
    s.node_labels[v] = b < 0 ? -1 : s.basin_region[b];
  }
}

}  // namespace

GraphKind auto_graph_kind(const Topology& t) {
  if (t.vertex_count < 64) return GraphKind::kEdge;
  const double limit = 30.0 * kPi / 180.0;
  std::vector<char> on_crease(t.vertex_count, 0);
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (t.edge_angle(e) > limit) on_crease[t.edge_vertex[2 * e]] = on_crease[t.edge_vertex[2 * e + 1]] = 1;
  }
  int64_t away = 0, used = 0;
  for (int32_t v = 0; v < t.vertex_count; ++v) {
    if (t.vf_offset[v] == t.vf_offset[v + 1]) continue;
    ++used;
    away += !on_crease[v];
  }
  return 4 * away < used ? GraphKind::kEdge : GraphKind::kVertex;
}

namespace {

// Beyond this magnitude the products of coordinate differences (face normals, areas, the quadric fit) overflow
// to infinity, and NaN normals and areas would reach the heights and the merge order.
constexpr double kMaxCoordinate = 1e150;

// The heights must be numbers for the watershed to order them (check_mesh keeps the inputs in range; this
// guards the estimators themselves).
void check_heights(const std::vector<double>& h, const char* node) {
  for (size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i])) throw MeshError(std::string("the height of ") + node + " " + std::to_string(i) + " is not finite");
  }
}

void check_mesh(const Mesh& mesh) {
  if (mesh.n_faces() == 0) throw MeshError("mesh has no faces");
  for (auto f : mesh.all_faces()) {
    if (mesh.status(f).deleted()) throw MeshError("mesh has deleted elements; garbage-collect first");
  }
  for (auto v : mesh.vertices()) {
    const Vec3& p = mesh.point(v);
    for (int a = 0; a < 3; ++a) {
      if (!(std::abs(p[a]) <= kMaxCoordinate)) {
        throw MeshError("vertex " + std::to_string(v.idx()) +
                        " has a coordinate that is not finite or larger than 1e150 in magnitude");
      }
    }
  }
}

// Everything segment() does after the raw vertex heights: smoothing, normalisation, graph, watershed, merge and
// labels. `given` says the raw heights came from the caller, so an edge node cannot be measured on the mesh
// in the same units and takes the mean of its two vertices' heights instead (the paper's 4.3 rule).
Segmentation segment_from_raw(std::shared_ptr<const Topology> topo, std::vector<double> raw, bool given,
                              std::vector<char> vertex_feature, const SegmentOptions& o,
                              std::chrono::steady_clock::time_point t0) {
  Segmentation s;
  const Topology& t = *topo;
  s.topology = topo;
  // One work array serves both normalisations and the smoothing (each would allocate its own).
  std::vector<double> scratch;
  // Heights of the graph's nodes: normalised, then the Fig. 12 noise (if asked; it models noise in the measured
  // curvature, so it goes in before smoothing, like any measurement error would), then smoothing guarded by
  // creases, then normalised again so that thresholds are fractions of the final height scale.
  auto prepare = [&](std::vector<double>& h, const std::vector<int32_t>& offsets, const std::vector<int32_t>& nbrs,
                     const std::vector<char>& feature, bool noisy) {
    normalise_height(h, 0.0, scratch);
    if (noisy && o.noise > 0) {
      const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
      std::mt19937 rng(o.noise_seed);
      std::uniform_real_distribution<double> u(0.0, o.noise * (*hi - *lo));
      for (double& x : h) x += u(rng);
    }
    smooth_on_graph(offsets, nbrs, feature, h, o.smooth, scratch);
    normalise_height(h, 0.0, scratch);
  };
  s.graph_kind = o.graph == GraphKind::kAuto ? auto_graph_kind(t) : o.graph;
  // Caller-given heights are read again below for the edge nodes' means; otherwise raw is done with.
  if (given && s.graph_kind == GraphKind::kEdge) {
    copy_large(s.vertex_height, raw);
  } else {
    s.vertex_height = std::move(raw);
  }
  prepare(s.vertex_height, t.vv_offset, t.vv, vertex_feature, s.graph_kind == GraphKind::kVertex);
  s.timings.height = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  report(o, 0.3, "graph");
  if (s.graph_kind == GraphKind::kVertex) {
    s.graph = vertex_graph(t);
    copy_large(s.node_height, s.vertex_height);
    // A third of each face's area to each of its vertices, gathered per vertex (its faces are listed in face
    // order, so the sums are those of a scatter over the faces) and so in parallel.
    assign_large(s.node_area, t.vertex_count, 0.0);
#pragma omp parallel for schedule(static) if (t.vertex_count > kParallelMinElements)
    for (int32_t v = 0; v < t.vertex_count; ++v) {
      double a = 0;
      for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) a += t.face_area[t.vf[i]] / 3;
      s.node_area[v] = a;
    }
  } else {
    s.graph = edge_graph(t);
    // 4.3 sets an edge node's height to the mean of its vertices' curvatures. On the sparse meshes the dual is
    // for, every vertex is a corner and vertex curvature says nothing about which edges are creases, so each
    // edge is measured itself, with the same kind of height (raw_edge_height), and smoothed on the dual with
    // the same crease guard as vertex heights. Heights given by the caller have no edge form: there the
    // paper's mean is used.
    assign_large(s.node_height, t.edge_count, 0.0);
    assign_large(s.node_area, t.edge_count, 0.0);
    const double limit = o.feature_angle_deg * kPi / 180.0;
    std::vector<char> feature(t.edge_count, 0);
    const std::vector<double> edge_raw = given ? std::vector<double>() : raw_edge_heights(t, o.height);
    check_heights(edge_raw, "edge");
    for (int32_t e = 0; e < t.edge_count; ++e) {
      s.node_height[e] = given ? 0.5 * (raw[t.edge_vertex[2 * e]] + raw[t.edge_vertex[2 * e + 1]]) : edge_raw[e];
      feature[e] = t.edge_angle(e) > limit;
      for (int k = 0; k < 2; ++k) {
        const int32_t f = t.edge_face[2 * e + k];
        if (f >= 0) s.node_area[e] += t.face_area[f] / 3;
      }
    }
    prepare(s.node_height, s.graph.offsets, s.graph.neighbors, feature, true);
  }
  if (o.flat > 0) {
    for (double& x : s.node_height) {
      if (x < o.flat) x = 0;
    }
  }
  s.timings.graph = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  report(o, 0.5, "watershed");
  s.basins = watershed(s.graph, s.node_height);
  s.timings.watershed = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  report(o, 0.7, "merge");
  s.hierarchy = build_merge_hierarchy(s.graph, s.node_height, s.basins, o.saliency, s.node_area);
  {
    const auto [lo, hi] = std::minmax_element(s.node_height.begin(), s.node_height.end());
    s.height_range = *hi - *lo;
  }
  apply_cut(s, o.threshold, o.regions, o.min_depth);
  s.timings.merge = seconds_since(t0);

  t0 = std::chrono::steady_clock::now();
  report(o, 0.9, "labels");
  label_faces_and_regions(s);
  s.timings.labels = seconds_since(t0);
  report(o, 1.0, "done");
  return s;
}

}  // namespace

Segmentation segment(const Mesh& mesh, const SegmentOptions& o) {
  validate(o);
  check_mesh(mesh);
  const auto t0 = std::chrono::steady_clock::now();
  report(o, 0.0, "height");
  auto topo = std::make_shared<const Topology>(build_topology(mesh));
  std::vector<char> feature = feature_vertices(*topo, o.feature_angle_deg);
  std::vector<double> raw = raw_vertex_height(*topo, o.height, o.feature_angle_deg, feature);
  check_heights(raw, "vertex");
  return segment_from_raw(std::move(topo), std::move(raw), false, std::move(feature), o, t0);
}

Segmentation segment_with_heights(const Mesh& mesh, std::vector<double> raw_vertex_height,
                                  const SegmentOptions& o) {
  validate(o);
  check_mesh(mesh);
  if (raw_vertex_height.size() != mesh.n_vertices()) {
    throw MeshError("got " + std::to_string(raw_vertex_height.size()) + " vertex heights for a mesh of " +
                    std::to_string(mesh.n_vertices()) + " vertices");
  }
  for (double h : raw_vertex_height) {
    if (!(h >= 0) || !std::isfinite(h)) throw MeshError("vertex heights must be finite and >= 0");
  }
  const auto t0 = std::chrono::steady_clock::now();
  report(o, 0.0, "height");
  auto topo = std::make_shared<const Topology>(build_topology(mesh));
  std::vector<char> feature = feature_vertices(*topo, o.feature_angle_deg);
  return segment_from_raw(std::move(topo), std::move(raw_vertex_height), true, std::move(feature), o, t0);
}

void recut(Segmentation& s, double threshold, int regions, double min_depth) {
  if (!(threshold >= 0)) throw OptionError("threshold must be a number >= 0");
  if (!(min_depth >= 0)) throw OptionError("minimum depth must be a number >= 0");
  if (regions < 0) throw OptionError("region count must be >= 0");
  apply_cut(s, threshold, regions, min_depth);
  label_faces_and_regions(s);
}

const char* to_string(HeightKind k) {
  switch (k) {
    case HeightKind::kCovariance: return "covariance";
    case HeightKind::kTotal: return "total";
    case HeightKind::kDihedral: return "dihedral";
    case HeightKind::kConcave: return "concave";
    case HeightKind::kConcaveDihedral: return "concave-dihedral";
  }
  return "?";
}
const char* to_string(GraphKind k) {
  switch (k) {
    case GraphKind::kVertex: return "vertex";
    case GraphKind::kEdge: return "edge";
    case GraphKind::kAuto: return "auto";
  }
  return "?";
}
const char* to_string(Saliency s) { return s == Saliency::kDepth ? "depth" : "volume"; }

HeightKind parse_height_kind(const std::string& s) {
  if (s == "covariance") return HeightKind::kCovariance;
  if (s == "total") return HeightKind::kTotal;
  if (s == "dihedral") return HeightKind::kDihedral;
  if (s == "concave") return HeightKind::kConcave;
  if (s == "concave-dihedral") return HeightKind::kConcaveDihedral;
  throw OptionError("unknown height '" + s + "' (covariance, total, dihedral, concave, concave-dihedral)");
}
GraphKind parse_graph_kind(const std::string& s) {
  if (s == "vertex") return GraphKind::kVertex;
  if (s == "edge") return GraphKind::kEdge;
  if (s == "auto") return GraphKind::kAuto;
  throw OptionError("unknown graph '" + s + "' (vertex, edge, auto)");
}
Saliency parse_saliency(const std::string& s) {
  if (s == "depth") return Saliency::kDepth;
  if (s == "volume") return Saliency::kVolume;
  throw OptionError("unknown saliency '" + s + "' (depth, volume)");
}

}  // namespace basin
