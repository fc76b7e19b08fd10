#pragma once
// Segmentation modes: `features` (every crease is a boundary: what decimation must keep) and `parts` (only
// concave folds and creases are boundaries, the "minima rule": the parts a person sees), as presets of
// SegmentOptions on one watershed, plus an automatic region count for `parts` read off the merge hierarchy.
#include <string>
#include <vector>

#include "basin/mesh.hpp"
#include "basin/segment.hpp"

namespace basin {

enum class SegmentMode {
  kFeatures,  ///< SegmentOptions' own defaults (total curvature, 2 smoothing passes, T = 0.03)
  kParts,     ///< concavity height (kConcave), 20 smoothing passes, T = 0.05; see mode_options
};

const char* to_string(SegmentMode m);
/// "features" or "parts"; throws OptionError otherwise.
SegmentMode parse_segment_mode(const std::string& s);

/// SegmentOptions{} with the mode's preset applied. kParts: height kConcave, smooth 20, threshold 0.05
/// (used only when a threshold is asked for explicitly; otherwise automatic_region_count decides), every
/// other field as SegmentOptions{}. The smoothing was chosen on a benchmark of human part segmentations
/// (bench/README.md, Parts).
SegmentOptions mode_options(SegmentMode mode);

/// The concave height (HeightKind::kConcave, as raw_vertex_height gives it) with the robust maxima (99.9th
/// percentiles) of the two sides of the curvature, from one pass of the quadric fit: max(0, -k_min) and
/// max(0, k_max), creases included on their own side. Their ratio says whether the shape has concavity worth
/// cutting at all, in its own terms: normalised heights cannot, since normalising blows the estimator noise
/// of a convex shape (a cube's faces) up to the full range.
struct ConcaveHeights {
  std::vector<double> height;
  double concave_scale = 0, convex_scale = 0;
};
ConcaveHeights concave_heights_with_scales(const Topology& topo, double feature_angle_deg = 40.0);

/// The rule behind the automatic region count, and the small-part discount a given count uses too.
struct PartCountOptions {
  /// Clusters smaller than this fraction of the total area count as less salient in proportion: their merge
  /// saliency is multiplied by area / min_part_area, so slivers and noise pockets merge before real parts.
  double min_part_area = 0.03;
  /// The shape is one part unless its deepest (discounted) merge reaches this, in normalised height units:
  /// the torus's deepest merge is 0.014 (estimator noise on a smooth ring), under the bar.
  double min_saliency = 0.02;
  /// A merge separates two parts when its (discounted) saliency is at least this fraction of the shape's
  /// fold scale, the second-deepest merge's saliency (the median of the three deepest; the deepest alone when
  /// there is one merge). Parts are measured against the shape's own folds, not against the 99.9th percentile
  /// of its vertex heights that normalises them, which a few sharp pits (a scan's pores) can set.
  double relative_saliency = 0.2;
  /// ... and at least this, in normalised height units: a shape with one deep fold (a second merge of 0.001)
  /// keeps its estimator noise merged.
  double noise_saliency = 0.01;
  int max_parts = 30;  ///< the count never exceeds this (>= 1)
  /// The shape is one part unless its concavity's robust maximum is at least this fraction of its convex
  /// curvature's (ConcaveHeights). On a convex shape the robust maximum is 0 (under 0.1% of its vertices have
  /// any concave curvature from the estimator); every model of the benchmark's training split is at 0.02 or
  /// above (bench/README.md, Parts on a benchmark).
  double min_concavity = 0.01;
};

/// Multiplies each merge event's saliency by min(1, absorbed area / min_part_area), the absorbed cluster's
/// area (fraction of the total) taken when the event happens in the hierarchy. cut_by_count then merges
/// small clusters early; cut_by_threshold is unaffected (it recomputes saliency from the spill heights).
void discount_small_parts(MergeHierarchy& hierarchy, double min_part_area);

/// The automatic count (documented rule): 1 when no merge event's saliency reaches min_saliency (a sphere, a
/// torus: one part); otherwise 1 + the number of events whose saliency is at least max(noise_saliency,
/// relative_saliency x the second-deepest event's saliency), at most max_parts. Each such merge joins two
/// clusters that a concave fold at least that deep keeps apart; with the defaults the deepest always counts.
/// Read the hierarchy after discount_small_parts. Throws OptionError for options out of range.
int automatic_region_count(const MergeHierarchy& hierarchy, const PartCountOptions& options = {});

/// discount_small_parts on seg's hierarchy, then recut at automatic_region_count, or at 1 region per
/// connected component when `concavity_ratio` (ConcaveHeights' concave_scale / convex_scale) is below
/// options.min_concavity. A negative ratio means: compute it from seg's topology (one quadric pass).
/// Returns the count asked of the cut.
int cut_at_automatic_count(Segmentation& seg, const PartCountOptions& options = {},
                           double concavity_ratio = -1);

/// segment(mesh, options), then cut_at_automatic_count: parts without knowing their count. `options` is
/// usually mode_options(SegmentMode::kParts); its threshold is not used. With `options.regions` > 0 the count
/// is given instead: the hierarchy gets the same small-part discount (so slivers and noise pockets merge
/// before parts) and is cut at that count, with no concavity gate. With kConcave on the vertex graph the
/// heights and the concavity ratio come from one quadric pass.
Segmentation segment_parts(const Mesh& mesh,
                           const SegmentOptions& options = mode_options(SegmentMode::kParts),
                           const PartCountOptions& count = {});

}  // namespace basin
