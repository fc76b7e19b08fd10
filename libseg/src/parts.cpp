#include "basin/parts.hpp"

#include <algorithm>
#include <functional>
#include <limits>

#include "basin/error.hpp"

namespace basin {

const char* to_string(SegmentMode m) { return m == SegmentMode::kParts ? "parts" : "features"; }

SegmentMode parse_segment_mode(const std::string& s) {
  if (s == "features") return SegmentMode::kFeatures;
  if (s == "parts") return SegmentMode::kParts;
  throw OptionError("unknown mode '" + s + "' (features, parts)");
}

SegmentOptions mode_options(SegmentMode mode) {
  SegmentOptions o;
  if (mode == SegmentMode::kParts) {
    o.height = HeightKind::kConcave;
    o.smooth = 20;
    o.threshold = 0.05;
  }
  return o;
}

void discount_small_parts(MergeHierarchy& h, double min_part_area) {
  if (!(min_part_area >= 0 && min_part_area <= 1)) throw OptionError("minimum part area must be in [0, 1]");
  if (min_part_area == 0) return;
  // Replay the events in hierarchy order: clusters are named by their root basin, as the events name them.
  std::vector<double> area = h.basin_area;
  if (static_cast<int32_t>(area.size()) != h.basin_count) area.assign(h.basin_count, 1.0 / std::max(1, h.basin_count));
  for (MergeEvent& e : h.events) {
    const double absorbed = area[e.absorbed];
    e.saliency *= std::min(1.0, absorbed / min_part_area);
    area[e.into] += absorbed;
  }
}

int automatic_region_count(const MergeHierarchy& h, const PartCountOptions& o) {
  if (o.max_parts < 1) throw OptionError("maximum part count must be >= 1");
  if (!(o.min_saliency >= 0)) throw OptionError("minimum saliency must be >= 0");
  if (!(o.relative_saliency >= 0)) throw OptionError("relative saliency must be >= 0");
  if (!(o.noise_saliency >= 0)) throw OptionError("noise saliency must be >= 0");
  // The two deepest saliencies, in one pass.
  double first = -std::numeric_limits<double>::infinity(), second = first;
  for (const MergeEvent& e : h.events) {
    if (e.saliency > first) {
      second = first;
      first = e.saliency;
    } else if (e.saliency > second) {
      second = e.saliency;
    }
  }
  if (h.events.empty() || !(first >= o.min_saliency)) return 1;
  // The bar is relative to the shape's own fold scale. A fixed bar in normalised units (the 99.9th percentile
  // of the vertex heights is 1) missed the parts of scans whose sharpest pits set that scale (Armadillo: 6
  // parts where the humans draw 18.6) and cut every fold of shapes whose many folds are all deep (Chair: 20.8
  // for 8.6). The second-deepest merge, not the deepest: one outlier fold (the whole body absorbed into a
  // deep pit, as on Armadillo 289: 0.925, then 0.026) must not set it. On the benchmark's training split the
  // Rand index error went from 0.205 to 0.166 (bench/README.md, Parts on a benchmark); the largest-gap and
  // knee rules did worse.
  const double scale = h.events.size() > 1 ? second : first;
  const double bar = std::max(o.noise_saliency, o.relative_saliency * scale);
  int salient = 0;
  for (const MergeEvent& e : h.events) salient += e.saliency >= bar;
  return std::min(salient, o.max_parts - 1) + 1;
}

namespace {

double concavity_ratio(const ConcaveHeights& c) {
  if (c.concave_scale <= 0) return 0.0;
  return c.convex_scale > 0 ? c.concave_scale / c.convex_scale : std::numeric_limits<double>::infinity();
}

}  // namespace

int cut_at_automatic_count(Segmentation& seg, const PartCountOptions& o, double ratio) {
  if (!(o.min_concavity >= 0)) throw OptionError("minimum concavity must be >= 0");
  if (!(ratio >= 0)) ratio = concavity_ratio(concave_heights_with_scales(*seg.topology));
  discount_small_parts(seg.hierarchy, o.min_part_area);
  const int count = ratio >= o.min_concavity ? automatic_region_count(seg.hierarchy, o) : 1;
  recut(seg, 0.0, count);
  return count;
}

namespace {

// A given count (options.regions > 0) or the automatic one, on a fresh segmentation.
void cut_parts(Segmentation& seg, const SegmentOptions& options, const PartCountOptions& count, double ratio) {
  if (options.regions > 0) {
    discount_small_parts(seg.hierarchy, count.min_part_area);
    recut(seg, 0.0, options.regions);
  } else {
    cut_at_automatic_count(seg, count, ratio);
  }
}

}  // namespace

Segmentation segment_parts(const Mesh& mesh, const SegmentOptions& options, const PartCountOptions& count) {
  if (options.height == HeightKind::kConcave && options.graph != GraphKind::kEdge) {
    // One quadric pass serves the heights and the concavity ratio; with the vertex graph, segment_with_heights
    // on these heights is segment() itself.
    const Topology topo = build_topology(mesh);
    if (options.graph == GraphKind::kVertex || auto_graph_kind(topo) == GraphKind::kVertex) {
      ConcaveHeights c = concave_heights_with_scales(topo, options.feature_angle_deg);
      const double ratio = concavity_ratio(c);
      Segmentation seg = segment_with_heights(mesh, std::move(c.height), options);
      cut_parts(seg, options, count, ratio);
      return seg;
    }
  }
  Segmentation seg = segment(mesh, options);
  cut_parts(seg, options, count,
            options.regions > 0
                ? 0.0
                : concavity_ratio(concave_heights_with_scales(*seg.topology, options.feature_angle_deg)));
  return seg;
}

}  // namespace basin
