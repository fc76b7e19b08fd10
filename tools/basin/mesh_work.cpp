// The per-file work of `basin decimate` and `basin segment` (see mesh_work.hpp).
#include "mesh_work.hpp"

#include "basin/error.hpp"
#include "volume_input.hpp"

namespace basin::cli {

std::vector<Rgb> region_colours(const std::vector<int32_t>& labels) {
  std::vector<Rgb> colours(labels.size());
  for (size_t f = 0; f < colours.size(); ++f) colours[f] = region_colour(labels[f]);
  return colours;
}

void SegmentWork::add_to(CLI::App& app) {
  app.add_flag("--binary", binary, "Binary output where the format has it (ply, stl)");
  seg.add_to(app);
  load.add_to(app);
}

FileResult SegmentWork::run(const std::string& input, const std::string& output) const {
  seg.to_options();  // bad flags fail before the file is read
  refuse_overwrite(input, output);
  const LoadedMesh in = load_mesh(input, load.to_options());
  const Segmentation s = seg.run(in.mesh);
  const std::vector<Rgb> colours = region_colours(s.face_labels);
  SaveOptions so;
  so.binary = binary;
  so.face_colors = &colours;
  save_mesh(in.mesh, output, so);
  FileResult r;
  r.faces_in = r.faces_out = in.mesh.n_faces();
  r.regions = s.regions.size();
  r.warnings = in.report.warnings();
  return r;
}

void DecimateWork::add_to(CLI::App& app) {
  auto* ratio_option = app.add_option("--ratio,-r", ratio, "Keep this fraction of the faces, in (0, 1]")
                           ->capture_default_str();
  app.add_option("--faces,-f", faces, "Stop at this many faces")->excludes(ratio_option);
  max_error_option_ = app.add_option("--max-error", max_error,
                                     "Stop before an error above this (a fraction of the bounding-box diagonal)");
  app.add_flag("--absolute", absolute, "--max-error is in mesh units");
  preserve_option_ = app.add_option("--preserve-boundaries", preserve,
                                    "Keep region boundaries: lock (no edge across them collapses) or preserve (they "
                                    "move only along themselves)")
                         ->expected(0, 1);
  app.add_option("--placement", placement, "optimal (3x3 solve) or endpoint (keep input positions)")
      ->capture_default_str();
  app.add_flag("--binary", binary, "Binary output where the format has it (ply, stl)");
  app.add_option("--labels-from", labels_source,
                 "An input with 2+ materials (glTF, OBJ usemtl): auto keeps their boundaries besides the regions', "
                 "materials keeps theirs alone (no segmentation), segmentation ignores them")
      ->capture_default_str();
  app.add_option("--threads", threads,
                 "Threads for costing edges (0: OMP_NUM_THREADS or every core); the output is the same for any")
      ->capture_default_str();
  app.add_option("--curve-tolerance", curve_tolerance,
                 "Under preserve, a boundary on smooth surface simplifies as freely as the surface while it stays "
                 "within this fraction of the diagonal of its course (0: always held back)")
      ->capture_default_str();
  seg.add_to(app);
  crease.add_to(app);
  load.add_to(app);
}

std::vector<int32_t> DecimateWork::labels_from(const Mesh& mesh, const Segmentation& s, size_t* regions) const {
  if (!crease.enabled(seg.segment_mode())) {
    if (regions) *regions = s.region_count();
    return s.face_labels;
  }
  CreaseMergeReport report;
  std::vector<int32_t> labels = merge_smooth_boundaries(mesh, s.face_labels, crease.to_options(), &report);
  if (regions) *regions = report.regions_after;
  return labels;
}

void DecimateWork::finish_parse() {
  max_error_given_ = max_error_option_ != nullptr && max_error_option_->count() > 0;
  if (preserve_option_ != nullptr && preserve_option_->count() > 0 && preserve.empty()) preserve = "preserve";
}

DecimateOptions DecimateWork::to_options() const {
  DecimateOptions o;
  o.ratio = ratio;
  o.target_faces = faces;
  if (max_error_given_) {
    if (!(max_error >= 0)) throw OptionError("--max-error must be >= 0");
    o.max_error = max_error;
  }
  o.max_error_absolute = absolute;
  o.placement = parse_placement(placement);
  o.policy = preserve.empty() ? BoundaryPolicy::kNone : parse_boundary_policy(preserve);
  if (threads < 0 || threads > 1024) throw OptionError("--threads must be in [0, 1024]");
  o.threads = threads;
  if (!(curve_tolerance >= 0 && curve_tolerance <= 1)) throw OptionError("--curve-tolerance must be in [0, 1]");
  o.curve_tolerance = curve_tolerance;
  crease.to_options();  // bad crease-merge flags fail before the file is read
  parse_labels_from(labels_source);
  if (!(ratio > 0 && ratio <= 1)) throw OptionError("--ratio must be in (0, 1]");
  if (absolute && !max_error_given_) throw UsageError("--absolute needs --max-error");
  return o;
}

void DecimateWork::save(const Mesh& mesh, const DecimateReport& report, const std::string& output,
                        MaterialLabels* materials) const {
  SaveOptions so;
  so.binary = binary;
  std::vector<Rgb> colours;
  if (!report.face_labels.empty()) {
    colours = region_colours(report.face_labels);
    so.face_colors = &colours;
  }
  if (materials) materials->apply(report.face_labels, so);
  save_mesh(mesh, output, so);
}

FileResult DecimateWork::run(const std::string& input, const std::string& output) const {
  DecimateOptions o = to_options();
  const SegmentOptions seg_options = seg.to_options();
  refuse_overwrite(input, output);
  LoadedMesh in = load_mesh(input, load.to_options());
  FileResult r;
  MaterialLabels materials(in, parse_labels_from(labels_source), input);
  if (segments() && !materials.replaces_segmentation()) {
    // As `basin decimate` does without label files: the segmentation's options, never the automatic count.
    const Segmentation s = segment_input(in.mesh, {}, seg_options);
    o.face_labels = labels_from(in.mesh, s, &r.regions);
  }
  o.face_labels = materials.combine(o.face_labels);
  const DecimateReport d = decimate(in.mesh, o);
  save(in.mesh, d, output, &materials);
  r.faces_in = d.faces_before;
  r.faces_out = d.faces_after;
  r.error = d.max_error_relative;
  r.stop = to_string(d.stop);
  r.warnings = in.report.warnings();
  return r;
}

}  // namespace basin::cli
