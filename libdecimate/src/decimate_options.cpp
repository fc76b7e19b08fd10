// The rows of decimate_options.hpp. Defaults are not written here: a row's default is DecimateOptions' own.
#include "basin/decimate_options.hpp"

namespace basin {

namespace {
using D = DecimateOptions;
using R = OptionRange;
}  // namespace

const std::vector<OptionField<DecimateOptions>>& decimate_option_table() {
  static const std::vector<OptionField<D>> table = {
      with_short_flag(real_row<&D::ratio>("ratio", "--ratio", "Keep this fraction of the faces, in (0, 1]",
                                          "fraction of the faces", R::above(0, 1)),
                      "-r"),
      with_short_flag(
          min_is_unset(integer_row<&D::target_faces>("target_faces", "--faces", "Stop at this many faces",
                                                     "faces", R::closed(0, 2147483647.0))),
          "-f"),
      real_row<&D::max_error>("max_error", "--max-error",
                              "Stop before an error above this (a fraction of the bounding-box diagonal)",
                              "fraction of the diagonal, or mesh units", R::closed(0, R{}.max)),
      bool_row<&D::max_error_absolute>("max_error_absolute", "--absolute", "--max-error is in mesh units"),
      choice_row<&D::policy>("policy", "--preserve-boundaries",
                             "Keep region boundaries: lock (no edge across them collapses) or preserve (they "
                             "move only along themselves)",
                             {"none", "lock", "preserve"}),
      choice_row<&D::placement>("placement", "--placement",
                                "optimal (3x3 solve) or endpoint (keep input positions)",
                                {"optimal", "endpoint"}),
      choice_row<&D::cost>("cost", "--cost",
                           "Collapse cost: quadric, or curvature (quadric error x (1 + weight x curvature))",
                           {"quadric", "curvature"}),
      real_row<&D::curvature_weight>("curvature_weight", "--curvature-weight",
                                     "With --cost curvature: the weight of the curvature", "",
                                     R::at_least(0)),
      bool_row<&D::keep_borders>("keep_borders", "--keep-borders",
                                 "Mesh border vertices never move (--keep-borders=false: they move along the "
                                 "border)"),
      real_row<&D::curve_weight>("curve_weight", "--curve-weight",
                                 "Weight of the curves (movable borders, boundaries under preserve): their "
                                 "planes and their deviation",
                                 "", R::at_least(0)),
      real_row<&D::crease_weight>("crease_weight", "--crease-weight",
                                  "Weight of the deviation along a curve that is a crease", "",
                                  R::at_least(0)),
      real_row<&D::seam_weight>("seam_weight", "--seam-weight",
                                "Weight of the deviation along a texture or normal seam", "",
                                R::at_least(0)),
      real_row<&D::uv_weight>("uv_weight", "--uv-weight",
                              "With attributes: how much a change of the texture coordinates costs (1 "
                              "texture width as this times the diagonal; 0: not in the cost)",
                              "", R::at_least(0)),
      real_row<&D::normal_weight>("normal_weight", "--normal-weight",
                                  "With attributes: the same for normals (a difference of 1 is 60 degrees)", "",
                                  R::at_least(0)),
      real_row<&D::color_weight>("color_weight", "--color-weight",
                                 "With attributes: the same for colours (channels in [0, 1])", "",
                                 R::at_least(0)),
      real_row<&D::curve_tolerance>(
          "curve_tolerance", "--curve-tolerance",
          "Under preserve, a boundary on smooth surface simplifies as freely as the surface "
          "while it stays within this fraction of the diagonal of its course (0: always "
          "held back)",
          "fraction of the diagonal", R::closed(0, 1)),
      real_row<&D::curve_vertex_share>(
          "curve_vertex_share", "--curve-vertex-share",
          "Under preserve, where the curves need more than this share of the output's vertices to stay within "
          "the curve tolerance, their deviation weighs as the surface's (1: only where they need more than "
          "the output has; 1e9: never)",
          "", R::at_least(0)),
      real_row<&D::corner_angle_deg>(
          "corner_angle_deg", "--corner-angle",
          "A curve vertex where its curve turns more than this (degrees) never moves", "degrees",
          R::closed(0, 180)),
      real_row<&D::seam_corner_angle_deg>(
          "seam_corner_angle_deg", "--seam-corner-angle",
          "The same for a vertex on texture or normal seams only (no region boundary or crease there)",
          "degrees", R::closed(0, 180)),
      real_row<&D::feature_angle_deg>(
          "feature_angle_deg", "--preserve-feature-angle",
          "Under preserve, edges sharper than this (degrees) are kept like region boundaries (180: off)",
          "degrees", R::closed(0, 180)),
      real_row<&D::crease_angle_deg>(
          "crease_angle_deg", "--crease-angle",
          "Edges sharper than this (degrees) that are not kept as curves hold their vertices with "
          "constraint planes (180: off)",
          "degrees", R::closed(0, 180)),
      real_row<&D::crease_plane_weight>("crease_plane_weight", "--crease-plane-weight",
                                        "Weight of those planes (0: off)", "", R::at_least(0)),
      real_row<&D::max_normal_angle_deg>("max_normal_angle_deg", "--max-normal-angle",
                                         "No face normal may turn more than this (degrees) in one collapse",
                                         "degrees", R::above(0, 180)),
      real_row<&D::max_drift_angle_deg>(
          "max_drift_angle_deg", "--max-drift-angle",
          "No face may end further than this (degrees) from its input orientation while other collapses "
          "remain (then 90)",
          "degrees", R::above(0, 180)),
      real_row<&D::max_surface_distance>(
          "max_surface_distance", "--max-surface-distance",
          "No face may end farther than this fraction of the diagonal from the input surface, nor a vertex "
          "that goes from the faces that replace it, while other collapses remain (then it doubles; 0: off)",
          "fraction of the diagonal", R::zero_or(0.001, 1)),
      bool_row<&D::remove_parts>("remove_parts", "--remove-parts",
                                 "With no collapse left above the target, remove separate parts lying within "
                                 "--max-surface-distance of the rest, smallest first (--remove-parts=false: "
                                 "stop short)"),
      real_row<&D::min_quality>(
          "min_quality", "--min-quality",
          "No collapse may make a face of lower quality (1: equilateral; 0 refuses only "
          "zero-area faces)",
          "", R::below(0, 1)),
      same_output_for_any(integer_row<&D::threads>(
          "threads", "--threads",
          "Threads for costing edges (0: OMP_NUM_THREADS or every core); the output is the same for any",
          "threads", R::closed(0, 1024))),
  };
  return table;
}

void validate(const DecimateOptions& options) {
  validate_fields(decimate_option_table(), options);
}

}  // namespace basin
