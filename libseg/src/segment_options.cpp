// The rows of segment_options.hpp. Defaults are not written here: a row's default is the struct's own.
#include "basin/segment_options.hpp"

namespace basin {

namespace {
using S = SegmentOptions;
using C = CreaseMergeOptions;
using R = OptionRange;
constexpr double kMaxInt32 = 2147483647.0;
}  // namespace

const std::vector<OptionField<SegmentOptions>>& segment_option_table() {
  static const std::vector<OptionField<S>> table = {
      choice_row<&S::height>("height", "--height",
                             "Height function: covariance (eqs. 4-7), total (eq. 3), dihedral, concave, "
                             "concave-dihedral, auto (total; on the edge graph each edge's angle)",
                             {"covariance", "total", "dihedral", "concave", "concave-dihedral", "auto"}),
      choice_row<&S::graph>("graph", "--graph", "Watershed graph: vertex, edge (the dual of 4.3), auto",
                            {"vertex", "edge", "auto"}),
      with_short_flag(real_row<&S::threshold>("threshold", "--threshold",
                                              "Merge threshold T, a fraction of the height range",
                                              "fraction of the height range", R::at_least(0)),
                      "-T"),
      real_row<&S::min_depth>("min_depth", "--min-depth",
                              "Floor of the merge threshold, in normalised height units", "normalised height",
                              R::at_least(0)),
      with_short_flag(
          min_is_unset(integer_row<&S::regions>(
              "regions", "--regions", "Merge until this many regions remain (overrides --threshold)",
              "regions", R::closed(0, kMaxInt32))),
          "-n"),
      real_row<&S::flat>("flat", "--flat", "Flat threshold of Fig. 8 on the normalised height (0 = off)",
                         "normalised height", R::closed(0, 1)),
      integer_row<&S::smooth>("smooth", "--smooth", "Smoothing passes of the height field", "passes",
                              R::closed(0, 10000)),
      real_row<&S::feature_angle_deg>("feature_angle_deg", "--feature-angle",
                                      "Edges sharper than this (degrees) are not smoothed across", "degrees",
                                      R::closed(0, 180)),
      choice_row<&S::saliency>("saliency", "--saliency", "Merge saliency: depth, volume (depth x area)",
                               {"depth", "volume"}),
      real_row<&S::noise>(
          "noise", "--noise",
          "Noise of Fig. 12: uniform in [0, this x height range) added to every height (0 = off)",
          "fraction of the height range", R::closed(0, 10)),
      integer_row<&S::noise_seed>("noise_seed", "--noise-seed", "Seed of --noise", "",
                                  R::closed(0, 4294967295.0)),
  };
  return table;
}

const std::vector<OptionField<CreaseMergeOptions>>& crease_merge_option_table() {
  static const std::vector<OptionField<C>> table = {
      real_row<&C::min_crease_fraction>(
          "min_crease_fraction", "--crease-fraction",
          "Regions merge while less than this fraction of their shared boundary is crease, in [0, 1]",
          "fraction of the boundary length", R::closed(0, 1)),
      real_row<&C::crease_angle_deg>("crease_angle_deg", "--crease-merge-angle",
                                     "Edges sharper than this (degrees) are creases for the merge", "degrees",
                                     R{0, 180, true, true}),
  };
  return table;
}

void validate(const SegmentOptions& options) {
  validate_fields(segment_option_table(), options);
}
void validate(const CreaseMergeOptions& options) {
  validate_fields(crease_merge_option_table(), options);
}

}  // namespace basin
