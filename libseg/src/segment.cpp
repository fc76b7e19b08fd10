#include "basin/segment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <random>

#include "basin/error.hpp"
#include "basin/internal/memory.hpp"
#include "basin/internal/threads.hpp"
#include "basin/refine.hpp"
#include "basin/segment_options.hpp"

namespace basin {

namespace {

constexpr double kPi = 3.14159265358979323846;

void report(const SegmentOptions& o, double fraction, const char* stage) {
  if (o.progress && !o.progress(fraction, stage)) throw Cancelled();
}

// Beyond this magnitude the products of coordinate differences (face normals, areas, the quadric fit)
// overflow to infinity, and NaN normals and areas would reach the heights and the merge order.
constexpr double kMaxCoordinate = 1e150;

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

// The heights must be numbers for the watershed to order them (check_mesh keeps the inputs in range; this
// guards the estimators themselves).
void check_heights(const std::vector<double>& h, const char* node) {
  for (size_t i = 0; i < h.size(); ++i) {
    if (!std::isfinite(h[i]))
      throw MeshError(std::string("the height of ") + node + " " + std::to_string(i) + " is not finite");
  }
}

// Wall time of each stage: lap() returns the seconds since the previous lap (or since construction).
class Stopwatch {
 public:
  double lap() {
    const auto now = std::chrono::steady_clock::now();
    const double s = std::chrono::duration<double>(now - last_).count();
    last_ = now;
    return s;
  }

 private:
  std::chrono::steady_clock::time_point last_ = std::chrono::steady_clock::now();
};

// A raw height field made ready for the watershed: normalised, then the Fig. 12 noise (if asked; it models
// noise in the measured curvature, so it goes in before smoothing, like any measurement error would), then
// smoothing over the graph guarded by creases, then normalised again so that thresholds are fractions of the
// final height scale. One work array serves both normalisations and the smoothing.
void prepare_heights(std::vector<double>& h, const std::vector<int32_t>& offsets,
                     const std::vector<int32_t>& nbrs, const std::vector<char>& feature, bool noisy,
                     const SegmentOptions& o) {
  std::vector<double> scratch;
  normalise_height(h, 0.0, scratch);
  if (noisy && o.noise > 0) {
    const auto [lo, hi] = std::minmax_element(h.begin(), h.end());
    std::mt19937 rng(o.noise_seed);
    std::uniform_real_distribution<double> u(0.0, o.noise * (*hi - *lo));
    for (double& x : h) x += u(rng);
  }
  smooth_on_graph(offsets, nbrs, feature, h, o.smooth, scratch);
  normalise_height(h, 0.0, scratch);
}

// Stage 2: the height field (4.2).
struct Heights {
  std::vector<double>
      vertex;  ///< per vertex, prepared (prepare_heights); the noise only for the vertex graph
  /// Edge graph only: per edge, the raw height the graph stage prepares on the dual
  std::vector<double> edge;
  /// `edge` holds exterior angles on the fixed scale of HeightKind::kAuto (not rescaled by their maximum)
  bool edge_angles = false;
};

// Vertex heights are measured on the mesh (options.height), or `given` by the caller. For the edge graph, 4.3
// sets an edge node's height to the mean of its vertices' curvatures. On the sparse meshes the dual is for,
// every vertex is a corner and vertex curvature says nothing about which edges are creases, so each edge is
// measured itself, with the same kind of height (raw_edge_heights), and smoothed on the dual with the same
// crease guard as vertex heights. Heights given by the caller have no edge form: there the paper's mean of
// the raw vertex heights is used.
Heights compute_heights(const Topology& t, GraphKind kind, std::optional<std::vector<double>> given,
                        const SegmentOptions& o) {
  Heights out;
  const std::vector<char> feature = feature_vertices(t, o.feature_angle_deg);
  if (given) {
    out.vertex = std::move(*given);
  } else {
    out.vertex = raw_vertex_height(t, o.height, o.feature_angle_deg, feature);
    check_heights(out.vertex, "vertex");
  }
  if (kind == GraphKind::kEdge) {
    if (given) {
      out.edge.resize(t.edge_count);
      for (int32_t e = 0; e < t.edge_count; ++e) {
        out.edge[e] = 0.5 * (out.vertex[t.edge_vertex[2 * e]] + out.vertex[t.edge_vertex[2 * e + 1]]);
      }
    } else {
      // kAuto measures each edge by its own angle (HeightKind::kAuto).
      out.edge_angles = o.height == HeightKind::kAuto;
      out.edge = raw_edge_heights(t, out.edge_angles ? HeightKind::kDihedral : o.height);
      check_heights(out.edge, "edge");
    }
  }
  prepare_heights(out.vertex, t.vv_offset, t.vv, feature, kind == GraphKind::kVertex, o);
  return out;
}

// Stage 3: the graph the watershed runs on, with a height and an area per node.
struct NodeGraph {
  Graph graph;
  std::vector<double> height;  ///< per node, prepared, after the Fig. 8 flat threshold
  std::vector<double> area;    ///< per node: a third of the area of each face it is a corner or side of
};

NodeGraph build_node_graph(const Topology& t, GraphKind kind, const Heights& heights,
                           const SegmentOptions& o) {
  NodeGraph g;
  if (kind == GraphKind::kVertex) {
    g.graph = vertex_graph(t);
    copy_large(g.height, heights.vertex);
    // Gathered per vertex (its faces are listed in face order, so the sums are those of a scatter over the
    // faces) and so in parallel.
    assign_large(g.area, t.vertex_count, 0.0);
#pragma omp parallel for schedule(static) if (t.vertex_count > kParallelMinElements)
    for (int32_t v = 0; v < t.vertex_count; ++v) {
      double a = 0;
      for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) a += t.face_area[t.vf[i]] / 3;
      g.area[v] = a;
    }
  } else {
    g.graph = edge_graph(t);
    copy_large(g.height, heights.edge);
    assign_large(g.area, t.edge_count, 0.0);
    const double limit = o.feature_angle_deg * kPi / 180.0;
    std::vector<char> feature(t.edge_count, 0);
    for (int32_t e = 0; e < t.edge_count; ++e) {
      feature[e] = t.edge_angle(e) > limit;
      for (int k = 0; k < 2; ++k) {
        const int32_t f = t.edge_face[2 * e + k];
        if (f >= 0) g.area[e] += t.face_area[f] / 3;
      }
    }
    if (heights.edge_angles) {
      // Angles in units of a right angle, on one scale for every mesh (HeightKind::kAuto): not divided by
      // their maximum, so a part with no crease keeps its low heights and its facets do not become basins
      // as deep as a box's edges.
      for (double& x : g.height) x = std::min(1.0, x / (kPi / 2));
      std::vector<double> scratch;
      smooth_on_graph(g.graph.offsets, g.graph.neighbors, feature, g.height, o.smooth, scratch);
    } else {
      prepare_heights(g.height, g.graph.offsets, g.graph.neighbors, feature, true, o);
    }
  }
  if (o.flat > 0) {
    for (double& x : g.height) {
      if (x < o.flat) x = 0;
    }
  }
  return g;
}

// A cut of the merge hierarchy: which region each basin and each node ends in.
struct Cut {
  double effective_threshold = 0;     ///< see Segmentation
  bool by_count = false;              ///< cut at a region count rather than a threshold
  std::vector<int32_t> basin_region;  ///< basin -> region
  std::vector<int32_t> node_labels;   ///< node -> region, -1 for isolated nodes
};

Cut cut_hierarchy(const MergeHierarchy& h, const Basins& basins, double height_range, double threshold,
                  int regions, double min_depth) {
  Cut c;
  c.by_count = regions > 0;
  c.effective_threshold = regions > 0 ? 0.0 : std::max(threshold * height_range, min_depth);
  c.basin_region = regions > 0 ? cut_by_count(h, regions) : cut_by_threshold(h, c.effective_threshold);
  const int32_t n = static_cast<int32_t>(basins.label.size());
  assign_large(c.node_labels, static_cast<size_t>(n), -1);
#pragma omp parallel for schedule(static) if (n > kParallelMinElements)
  for (int32_t v = 0; v < n; ++v) {
    const int32_t b = basins.label[v];
    c.node_labels[v] = b < 0 ? -1 : c.basin_region[b];
  }
  return c;
}

// Stage 5: the merge hierarchy (3.5) and its cut at the options' threshold or region count.
struct Merged {
  MergeHierarchy hierarchy;
  double height_range = 0;  ///< max - min of the node heights
  Cut cut;
};

Merged merge_basins(const NodeGraph& g, const Basins& basins, const SegmentOptions& o) {
  Merged m;
  m.hierarchy = build_merge_hierarchy(g.graph, g.height, basins, o.saliency, g.area);
  const auto [lo, hi] = std::minmax_element(g.height.begin(), g.height.end());
  m.height_range = *hi - *lo;
  m.cut = cut_hierarchy(m.hierarchy, basins, m.height_range, o.threshold, o.regions, o.min_depth);
  return m;
}

// Stage 6: face labels, vertex labels and region records.
struct Labels {
  std::vector<int32_t> face, vertex;
  std::vector<Region> regions;
  RefineReport refinement;
};

// `crease_strips`: whether to split off the crease strips (split_crease_strips, refine.hpp).
Labels label_regions(const Topology& t, GraphKind kind, const std::vector<double>& nh,
                     const MergeHierarchy& h, const Cut& cut, const std::vector<double>& sharpness,
                     bool crease_strips) {
  const bool by_edge = kind == GraphKind::kEdge;
  const std::vector<int32_t>& node_labels = cut.node_labels;
  // The node of face f's k-th corner (vertex) or side (edge).
  auto node = [&](int32_t f, int k) { return by_edge ? t.face_edge[3 * f + k] : t.tri[3 * f + k]; };
  auto lower = [&](int32_t a, int32_t b) { return nh[a] < nh[b] || (nh[a] == nh[b] && a < b); };

  // Each face's node region first, then renumbered in place by first face; node regions that received no face
  // are dropped.
  Labels out;
  std::vector<int32_t>& labels = out.face;
  assign_large(labels, t.face_count, 0);
#pragma omp parallel for schedule(static) if (t.face_count > kParallelMinElements)
  for (int32_t f = 0; f < t.face_count; ++f) {
    const int32_t a = node(f, 0), b = node(f, 1), c = node(f, 2);
    const int32_t la = node_labels[a], lb = node_labels[b], lc = node_labels[c];
    if (la == lb && lb == lc) {
      labels[f] = la;
      continue;
    }
    int32_t low = a;
    if (lower(b, low)) low = b;
    if (lower(c, low)) low = c;
    labels[f] = node_labels[low];
  }
  // A face whose corners (sides) all lie on ridges has no node inside a region, and the rule above may give
  // it the region across a crease: the boundary refinement puts such boundaries back on the sharp edges.
  out.refinement = refine_boundaries(t, sharpness, labels);
  const int32_t node_regions =
      cut.basin_region.empty() ? 0 : 1 + *std::max_element(cut.basin_region.begin(), cut.basin_region.end());
  // A bevel between a crease the watershed found and one beside it has no node of the vertex graph inside
  // it, and no move of the refinement separates both creases: such strips become regions of their own, each
  // labelled after the node regions. Not when a region count is asked for (the count would not hold).
  std::vector<int32_t> strip_parent;
  if (crease_strips && !cut.by_count) {
    const int32_t first = 1 + *std::max_element(labels.begin(), labels.end());
    strip_parent = split_crease_strips(t, sharpness, kStripCreaseDeg * kPi / 180.0, labels);
    out.refinement.strips = strip_parent.size();
    // Strip k is numbered node_regions + k here (node regions that lost every face may lie above `first`).
    if (!strip_parent.empty()) {
      for (int32_t& l : labels) {
        if (l >= first) l = node_regions + (l - first);
      }
    }
  }
  std::vector<int32_t> id(node_regions + strip_parent.size(), -1);
  int32_t count = 0;
  for (int32_t f = 0; f < t.face_count; ++f) {
    int32_t& r = id[labels[f]];
    if (r < 0) r = count++;
    labels[f] = r;
  }

  // Per-region depth and minimum are those of the node regions (the merge's own quantities).
  const std::vector<double> depth = region_depths(h, cut.basin_region, node_regions);
  const std::vector<double> lo = region_minima(h, cut.basin_region, node_regions);
  out.regions.assign(count, Region{});
  for (int32_t r = 0; r < node_regions; ++r) {
    if (id[r] < 0) continue;
    Region& reg = out.regions[id[r]];
    reg.id = id[r];
    reg.min_height = lo[r];
    reg.depth = depth[r];
  }
  // A strip is no basin: it reports the depth and minimum of the node region it was split from.
  for (size_t k = 0; k < strip_parent.size(); ++k) {
    Region& reg = out.regions[id[node_regions + k]];
    reg.id = id[node_regions + k];
    reg.min_height = lo[strip_parent[k]];
    reg.depth = depth[strip_parent[k]];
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
      for (int32_t f = 0; f < t.face_count; ++f) ++faces_of[labels[f]];
      for (int32_t r = 0; r < count; ++r) out.regions[r].faces.reserve(faces_of[r]);
      for (int32_t f = 0; f < t.face_count; ++f) {
        Region& reg = out.regions[labels[f]];
        reg.faces.push_back(f);
        reg.area += t.face_area[f];
      }
    }
#pragma omp section
    {
      for (int32_t e = 0; e < t.edge_count; ++e) {
        const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
        if (f0 < 0 || f1 < 0) continue;
        const int32_t a = labels[f0], b = labels[f1];
        if (a == b) continue;
        out.regions[a].neighbours.push_back(b);
        out.regions[b].neighbours.push_back(a);
      }
      for (Region& reg : out.regions) {
        std::sort(reg.neighbours.begin(), reg.neighbours.end());
        reg.neighbours.erase(std::unique(reg.neighbours.begin(), reg.neighbours.end()), reg.neighbours.end());
      }
    }
#pragma omp section
    {
      // Vertex labels: the vertex's own node region for the vertex graph (when that region kept faces), else
      // the region of the lowest-height node among the vertex's faces' nodes that touch it.
      assign_large(out.vertex, t.vertex_count, -1);
      for (int32_t v = 0; v < t.vertex_count; ++v) {
        if (!by_edge) {
          const int32_t r = node_labels[v];
          if (r >= 0 && id[r] >= 0 && t.vf_offset[v] != t.vf_offset[v + 1]) {
            out.vertex[v] = id[r];
            continue;
          }
        }
        int32_t best = -1;
        for (int32_t i = t.vf_offset[v]; i < t.vf_offset[v + 1]; ++i) {
          const int32_t f = t.vf[i];
          for (int k = 0; k < 3; ++k) {
            int32_t n = node(f, k);
            if (by_edge && t.edge_vertex[2 * n] != v && t.edge_vertex[2 * n + 1] != v) continue;
            if (id[node_labels[n]] < 0) continue;
            if (best < 0 || lower(n, best)) best = n;
          }
        }
        if (best >= 0) {
          out.vertex[v] = id[node_labels[best]];
        } else if (t.vf_offset[v] != t.vf_offset[v + 1]) {
          out.vertex[v] = labels[t.vf[t.vf_offset[v]]];
        }
      }
    }
  }
  return out;
}

// The cut and labels into the segmentation (segment() and recut()).
void store_cut(Segmentation& s, Cut cut, Labels labels) {
  s.effective_threshold = cut.effective_threshold;
  s.basin_region = std::move(cut.basin_region);
  s.node_labels = std::move(cut.node_labels);
  s.face_labels = std::move(labels.face);
  s.vertex_labels = std::move(labels.vertex);
  s.regions = std::move(labels.regions);
  s.refinement = labels.refinement;
}

bool sparse_by_creases(const Topology& t);

// segment() and segment_with_heights() after their checks: paper 3.2's steps in order, each stage called once
// on the results of those before it: topology (topology.hpp), heights, graph, watershed (watershed.hpp),
// merge, labels. `given` holds the caller's raw vertex heights, if any.
Segmentation run_stages(const Mesh& mesh, std::optional<std::vector<double>> given, const SegmentOptions& o) {
  Segmentation s;
  Stopwatch clock;
  report(o, 0.0, "height");
  s.topology = std::make_shared<const Topology>(build_topology(mesh));
  const Topology& t = *s.topology;
  // Heights given per vertex (an isosurface's, whose sides extruded along a grid axis are planar strips) keep
  // to the vertex graph unless the mesh is sparse by its creases: the planar-patch test is for heights
  // measured on the triangles (segment_with_heights in segment.hpp).
  if (o.graph != GraphKind::kAuto) {
    s.graph_kind = o.graph;
  } else if (given) {
    s.graph_kind = sparse_by_creases(t) ? GraphKind::kEdge : GraphKind::kVertex;
  } else {
    s.graph_kind = auto_graph_kind(t);
  }
  Heights heights = compute_heights(t, s.graph_kind, std::move(given), o);
  s.timings.height = clock.lap();

  report(o, 0.3, "graph");
  NodeGraph graph = build_node_graph(t, s.graph_kind, heights, o);
  s.timings.graph = clock.lap();

  report(o, 0.5, "watershed");
  Basins basins = watershed(graph.graph, graph.height);
  s.timings.watershed = clock.lap();

  report(o, 0.7, "merge");
  Merged merged = merge_basins(graph, basins, o);
  s.timings.merge = clock.lap();

  report(o, 0.9, "labels");
  // The concave heights cut along concave folds, so their boundaries move onto concave edges only.
  if (o.height == HeightKind::kConcave || o.height == HeightKind::kConcaveDihedral) {
    s.boundary_sharpness = concave_edge_height(t, HeightKind::kConcaveDihedral);
  }
  // Crease strips are split off by the edge angles only: the concave heights' boundaries are parts.
  Labels labels = label_regions(t, s.graph_kind, graph.height, merged.hierarchy, merged.cut,
                                s.boundary_sharpness.empty() ? t.edge_angles : s.boundary_sharpness,
                                s.boundary_sharpness.empty());
  s.timings.labels = clock.lap();

  s.vertex_height = std::move(heights.vertex);
  s.graph = std::move(graph.graph);
  s.node_height = std::move(graph.height);
  s.node_area = std::move(graph.area);
  s.basins = std::move(basins);
  s.hierarchy = std::move(merged.hierarchy);
  s.height_range = merged.height_range;
  store_cut(s, std::move(merged.cut), std::move(labels));
  report(o, 1.0, "done");
  return s;
}

}  // namespace

namespace {

// The share of the area in planar patches (faces joined across edges flat to within 0.05 degrees) of at
// least three faces with no vertex inside: a CAD program triangulates each planar face from its outline alone
// (fans and long slivers), so such a face holds no vertex to form a basin on the vertex graph, whatever the
// share of vertices on creases (fillets and cylinders add vertices away from every crease). A quad split in
// two on a smooth tessellation is a patch of two. 0.05 degrees is far above the rounding of a planar face
// written in single precision and below the angle between neighbouring faces of a smooth mesh (a 128,000-face
// torus has 1-degree patches over 93% of its area, 0.05-degree ones over 1%). Below one half the value
// returned may be an upper bound instead (the caller only compares it with one half).
double hollow_planar_area_fraction(const Topology& t) {
  const double flat = 0.05 * kPi / 180.0;
  auto is_flat = [&](int32_t e) {
    return t.edge_face[2 * e] >= 0 && t.edge_face[2 * e + 1] >= 0 && t.edge_angle(e) <= flat;
  };
  // Jittered and scanned meshes often have no flat edge at all: then there is no patch to find, and the
  // passes over every face and vertex below are skipped.
  bool any_flat = false;
  for (int32_t e = 0; e < t.edge_count && !any_flat; ++e) any_flat = is_flat(e);
  if (!any_flat) return 0.0;
  std::vector<char> bent(t.vertex_count, 0);  // on an edge that is not flat (or on a border)
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (!is_flat(e)) bent[t.edge_vertex[2 * e]] = bent[t.edge_vertex[2 * e + 1]] = 1;
  }
  // A face of a patch with no vertex inside has its three corners bent. The area of such faces bounds the
  // answer from above; on a dense mesh (planar parts with vertices inside them, a million faces of the
  // generated CAD part) it is far below one half, and the patches need not be found.
  double bound = 0, total = 0;
  for (int32_t f = 0; f < t.face_count; ++f) {
    total += t.face_area[f];
    const int32_t* c = &t.tri[3 * f];
    if (bent[c[0]] && bent[c[1]] && bent[c[2]]) bound += t.face_area[f];
  }
  if (!(bound >= 0.5 * total)) return total > 0 ? bound / total : 0.0;  // an upper bound, below one half
  std::vector<int32_t> parent(t.face_count);
  for (int32_t f = 0; f < t.face_count; ++f) parent[f] = f;
  auto find = [&](int32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (int32_t e = 0; e < t.edge_count; ++e) {
    if (is_flat(e)) parent[find(t.edge_face[2 * e])] = find(t.edge_face[2 * e + 1]);
  }
  std::vector<int32_t> size(t.face_count, 0);
  std::vector<char> has_inside(t.face_count, 0);
  for (int32_t f = 0; f < t.face_count; ++f) ++size[find(f)];
  for (int32_t v = 0; v < t.vertex_count; ++v) {
    if (t.vf_offset[v] < t.vf_offset[v + 1] && !bent[v]) has_inside[find(t.vf[t.vf_offset[v]])] = 1;
  }
  double hollow = 0;
  for (int32_t f = 0; f < t.face_count; ++f) {
    const int32_t r = find(f);
    if (size[r] >= 3 && !has_inside[r]) hollow += t.face_area[f];
  }
  return hollow / total;
}

// The first two tests of GraphKind::kAuto: too few vertices, or most of them on creases.
bool sparse_by_creases(const Topology& t) {
  if (t.vertex_count < 64) return true;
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
  return 4 * away < used;
}

}  // namespace

GraphKind auto_graph_kind(const Topology& t) {
  if (sparse_by_creases(t)) return GraphKind::kEdge;
  return hollow_planar_area_fraction(t) >= 0.5 ? GraphKind::kEdge : GraphKind::kVertex;
}

Segmentation segment(const Mesh& mesh, const SegmentOptions& o) {
  validate(o);
  check_mesh(mesh);
  return run_stages(mesh, std::nullopt, o);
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
  return run_stages(mesh, std::move(raw_vertex_height), o);
}

void recut(Segmentation& s, double threshold, int regions, double min_depth) {
  if (!(threshold >= 0)) throw OptionError("threshold must be a number >= 0");
  if (!(min_depth >= 0)) throw OptionError("minimum depth must be a number >= 0");
  if (regions < 0) throw OptionError("region count must be >= 0");
  Cut cut = cut_hierarchy(s.hierarchy, s.basins, s.height_range, threshold, regions, min_depth);
  Labels labels = label_regions(*s.topology, s.graph_kind, s.node_height, s.hierarchy, cut,
                                s.boundary_sharpness.empty() ? s.topology->edge_angles : s.boundary_sharpness,
                                s.boundary_sharpness.empty());
  store_cut(s, std::move(cut), std::move(labels));
}

const char* to_string(HeightKind k) {
  switch (k) {
    case HeightKind::kCovariance:
      return "covariance";
    case HeightKind::kTotal:
      return "total";
    case HeightKind::kDihedral:
      return "dihedral";
    case HeightKind::kConcave:
      return "concave";
    case HeightKind::kConcaveDihedral:
      return "concave-dihedral";
    case HeightKind::kAuto:
      return "auto";
  }
  return "?";
}
const char* to_string(GraphKind k) {
  switch (k) {
    case GraphKind::kVertex:
      return "vertex";
    case GraphKind::kEdge:
      return "edge";
    case GraphKind::kAuto:
      return "auto";
  }
  return "?";
}
const char* to_string(Saliency s) {
  return s == Saliency::kDepth ? "depth" : "volume";
}

HeightKind parse_height_kind(const std::string& s) {
  if (s == "covariance") return HeightKind::kCovariance;
  if (s == "total") return HeightKind::kTotal;
  if (s == "dihedral") return HeightKind::kDihedral;
  if (s == "concave") return HeightKind::kConcave;
  if (s == "concave-dihedral") return HeightKind::kConcaveDihedral;
  if (s == "auto") return HeightKind::kAuto;
  throw OptionError("unknown height '" + s + "' (covariance, total, dihedral, concave, concave-dihedral, auto)");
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
