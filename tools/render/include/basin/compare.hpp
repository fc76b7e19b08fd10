#pragma once
// Reduction with and without segmentation, measured and pictured (the paper's Fig. 18 made measurable): the
// same mesh decimated to the same face count with no constraints, with `lock` and with `preserve`, each
// measured against the input (surface distance, normal deviation, how much of the region boundaries and
// creases stays on output edges), reported as Markdown and JSON, and rendered.
#include <functional>
#include <string>
#include <vector>

#include "basin/attribute_transfer.hpp"
#include "basin/decimate.hpp"
#include "basin/metrics.hpp"
#include "basin/render.hpp"
#include "basin/crease_merge.hpp"
#include "basin/segment.hpp"

namespace basin {

struct CompareOptions {
  std::vector<double> ratios{
      0.1};  ///< face ratios to decimate to, each in (0, 1]; one row of results per ratio
  /// Region labels of the input's faces; empty: segment the input with `segment`.
  std::vector<int32_t> face_labels;
  SegmentOptions segment;
  /// When segmenting: snap the boundaries onto creases and merge regions across smooth boundaries first
  /// (crease_merge.hpp), the default of `basin decimate --preserve-boundaries`.
  bool merge_smooth_boundaries = true;
  CreaseMergeOptions crease_merge;
  SampleOptions samples;              ///< surface samples each way (distance and normal deviation)
  double boundary_tolerance = 0.001;  ///< fraction of the diagonal within which a boundary counts as kept
  double boundary_spacing = 0.0005;   ///< spacing of the samples along boundaries, fraction of the diagonal
  double crease_angle_deg = 60;       ///< input edges sharper than this are the creases measured
  Placement placement = Placement::kOptimal;
  bool keep_borders = true;  ///< DecimateOptions::keep_borders of none and lock (preserve's borders move)
  /// The input's per-corner attributes (null or empty: none). With them every method decimates with the
  /// seams kept and the attributes carried (basin/attribute_transfer.hpp), and the outputs' texture
  /// coordinate and normal errors are measured (attribute_error).
  const CornerAttributes* attributes = nullptr;
};

/// One decimation and its measurements.
struct MethodResult {
  BoundaryPolicy policy = BoundaryPolicy::kNone;
  Mesh mesh;                  ///< the decimated mesh
  DecimateReport report;      ///< report.face_labels: the output faces' labels
  SurfaceComparison surface;  ///< against the input (input as reference)
  BoundaryKeeping boundary;   ///< the input's region boundaries against the output's edges (absolute units)
  BoundaryKeeping creases;    ///< the input's creases against the output's edges (absolute units)
  double seconds = 0;         ///< decimation, wall clock
  CornerAttributes attributes;  ///< the output's, with CompareOptions::attributes
  /// With attributes: the error of the first texture coordinates and of the normals, where the input has them.
  bool has_uv_error = false, has_normal_error = false;
  AttributeError uv_error, normal_error;
};

struct RatioResult {
  double ratio = 0;
  size_t target_faces = 0;
  std::vector<MethodResult> methods;  ///< none, lock, preserve
};

struct Comparison {
  size_t faces = 0, vertices = 0;
  double diagonal = 0;
  std::vector<int32_t> face_labels;  ///< the input's labels used (given or from the segmentation)
  size_t regions = 0;
  bool segmented = false;  ///< labels came from segment()
  size_t segmented_regions = 0;  ///< regions of the segmentation before the crease merge (when segmented)
  double seconds_segment = 0;
  double boundary_length = 0, crease_length = 0;  ///< of the input, absolute
  CompareOptions options;
  std::vector<RatioResult> runs;
};

/// Runs the comparison. Throws OptionError for a ratio outside (0, 1], no ratio, labels of the wrong length
/// or a tolerance or spacing <= 0; MeshError for a mesh without faces; and whatever segment() and decimate()
/// throw.
Comparison compare_decimations(const Mesh& input, const CompareOptions& options = {});

/// The report as a Markdown document: one table per ratio (method, faces, Hausdorff, RMS, normal deviation,
/// boundary kept, crease kept, time), distances in percent of the diagonal. `input_name` heads it.
std::string comparison_markdown(const Comparison& c, const std::string& input_name);
/// The same numbers as JSON (full precision; an infinite distance as null).
/// `warnings`: what the input's load said (LoadReport::warnings), the JSON's "warnings" (empty: none).
std::string comparison_json(const Comparison& c, const std::string& input_name,
                            const std::vector<std::string>& warnings = {});

/// Colour of a region id in the pictures.
using LabelColours = std::function<Rgb(int label)>;

struct ReportFiles {
  int width = 640, height = 480;  ///< of each picture
  View view = View::kIso;
  bool y_up = false;     ///< RenderOptions::y_up (a glTF input)
  LabelColours colours;  ///< null: a built-in palette
  /// Textured pictures: the input's textures and each input face's (face_textures); the outputs' faces take
  /// the texture of the input face they were. Null: region colours.
  const FaceTextures* textures = nullptr;
  /// The input's load warnings, as the CLI prints them: report.json's "warnings".
  std::vector<std::string> warnings;
};

/// Writes into `dir` (which must exist): report.md, report.json, segmentation.png (the input, one colour per
/// region, boundaries drawn), one picture per method (`none.png`, `lock.png`, `preserve.png`; with several
/// ratios `none-R.png` and so on), and overview.png (the segmentation and the methods side by side, one row
/// per ratio). All pictures frame the input, so they line up. Files are written atomically. Throws
/// IoError.
void write_comparison(const Comparison& c, const Mesh& input, const std::string& input_name,
                      const std::string& dir, const ReportFiles& files = {});

/// The picture names write_comparison uses for one method at one ratio index.
std::string method_picture_name(const Comparison& c, size_t run, size_t method);

}  // namespace basin
