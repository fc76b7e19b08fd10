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
  if (!(o.min_saliency >= 0) || !(o.jump_floor > 0)) {
    throw OptionError("minimum saliency must be >= 0 and the jump floor > 0");
  }
  std::vector<double> s(h.events.size());
  for (size_t i = 0; i < s.size(); ++i) s[i] = h.events[i].saliency;
  std::sort(s.begin(), s.end(), std::greater<double>());
  int best_k = 0;
  double best_jump = 0;
  const size_t k_max = std::min(s.size(), static_cast<size_t>(o.max_parts - 1));
  for (size_t k = 1; k <= k_max; ++k) {
    if (!(s[k - 1] >= o.min_saliency)) break;  // descending: no later k qualifies either
    const double next = k < s.size() ? s[k] : 0.0;
    const double jump = s[k - 1] / std::max(next, o.jump_floor);
    if (jump > best_jump) best_jump = jump, best_k = static_cast<int>(k);
  }
  return best_k + 1;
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

Segmentation segment_parts(const Mesh& mesh, const SegmentOptions& options, const PartCountOptions& count) {
  if (options.height == HeightKind::kConcave && options.graph != GraphKind::kEdge) {
    // One quadric pass serves the heights and the concavity ratio; with the vertex graph, segment_with_heights
    // on these heights is segment() itself.
    const Topology topo = build_topology(mesh);
    if (options.graph == GraphKind::kVertex || auto_graph_kind(topo) == GraphKind::kVertex) {
      ConcaveHeights c = concave_heights_with_scales(topo, options.feature_angle_deg);
      const double ratio = concavity_ratio(c);
      Segmentation seg = segment_with_heights(mesh, std::move(c.height), options);
      cut_at_automatic_count(seg, count, ratio);
      return seg;
    }
  }
  Segmentation seg = segment(mesh, options);
  cut_at_automatic_count(seg, count,
                         concavity_ratio(concave_heights_with_scales(*seg.topology, options.feature_angle_deg)));
  return seg;
}

}  // namespace basin
