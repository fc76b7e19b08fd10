// `basin decimate IN OUT`: quadric edge-collapse decimation, optionally keeping region boundaries (segmenting
// first when no label file is given).
#include <nlohmann/json.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <unistd.h>

#include "basin/attribute_transfer.hpp"
#include "basin/decimate.hpp"
#include "basin/error.hpp"
#include "cli.hpp"
#include "mesh_work.hpp"
#include "volume_input.hpp"

namespace basin::cli {

namespace {
struct DecimateArgs {
  std::string input, output, face_labels, vertex_labels, write_labels, json;
  bool quiet = false;
  DecimateWork work;
  VolumeFlags volume;
};

std::vector<int32_t> read_label_file(const std::string& path, size_t expected, const char* what) {
  std::vector<int> raw = read_labels(path);
  if (raw.size() != expected) {
    throw IoError(IoError::Kind::kParse, path,
                  std::to_string(raw.size()) + " labels, but the mesh has " + std::to_string(expected) + " " + what);
  }
  return std::vector<int32_t>(raw.begin(), raw.end());
}

/// Prints `warnings` about `file` as the load's are printed: what the output's format leaves out (about OUT)
/// and the run's own (run_warnings, about IN).
void warn(const std::string& file, const std::vector<std::string>& warnings) {
  for (const std::string& w : warnings) std::cerr << "basin: " << file << ": warning: " << w << "\n";
}

std::string report_json(const DecimateReport& r, const DecimateOptions& o, const std::string& input,
                        double load_s, double segment_s, const CornerAttributes& attributes, size_t wedges_in,
                        const std::vector<std::string>& warnings) {
  using nlohmann::json;
  json j;
  j["input"] = input;
  j["warnings"] = warnings;
  j["options"] = {{"ratio", o.ratio},
                  {"target_faces", r.target_faces},
                  {"max_error", std::isfinite(o.max_error) ? json(o.max_error) : json(nullptr)},
                  {"max_error_absolute", o.max_error_absolute},
                  {"policy", to_string(o.policy)},
                  {"placement", to_string(o.placement)},
                  {"curve_tolerance", o.curve_tolerance}};
  j["faces"] = {{"before", r.faces_before}, {"after", r.faces_after}};
  j["vertices"] = {{"before", r.vertices_before}, {"after", r.vertices_after}};
  j["collapses"] = r.collapses;
  j["max_error"] = r.max_error;
  j["max_error_relative"] = r.max_error_relative;
  j["stop"] = to_string(r.stop);
  j["parts_removed"] = {{"parts", r.parts_removed}, {"faces", r.part_faces_removed}};
  if (!attributes.empty()) {
    json names = json::array();
    for (const AttributeChannel& c : attributes.channels) names.push_back(c.name);
    j["attributes"] = {{"channels", names},
                       {"wedges", {{"before", wedges_in}, {"after", attributes.wedge_count()}}},
                       {"seam_edges_after", seam_edge_count(r.seam_edges)},
                       {"hard_edges_given_up", r.hard_edges_given_up},
                       {"texture_seams_given_up", r.texture_seams_given_up}};
  }
  if (o.policy == BoundaryPolicy::kPreserve) {
    j["given_up"] = {{"relaxation", to_string(r.relaxation)},
                     {"regions_merged", r.regions_merged},
                     {"corners_removed", r.corners_removed},
                     {"boundary_vertices_removed", r.boundary_vertices_removed},
                     {"boundary_deviation", r.boundary_deviation},
                     {"regions_beyond_tolerance", r.regions_beyond_tolerance},
                     {"curve_vertices_needed", r.curve_vertices_needed},
                     {"curve_weights_lowered", r.curve_weights_lowered}};
  }
  j["refused"] = {{"locked", r.refused.locked},         {"boundary", r.refused.boundary},
                  {"border", r.refused.border},         {"topology", r.refused.topology},
                  {"normal_flip", r.refused.normal_flip}, {"degenerate", r.refused.degenerate},
                  {"quality", r.refused.quality},       {"curve", r.refused.curve},
                  {"distance", r.refused.distance}};
  json kinds;
  for (int k = 0; k < 5; ++k) kinds[to_string(static_cast<VertexKind>(k))] = r.vertex_kinds[k];
  j["vertex_kinds"] = kinds;
  j["timings_s"] = {{"load", load_s},
                    {"segment", segment_s},
                    {"decimate_setup", r.seconds_setup},
                    {"decimate_collapse", r.seconds_collapse},
                    {"decimate_output", r.seconds_output}};
  return j.dump(2) + "\n";
}

// --lods: every level written beside OUT (lod_path), with its labels where asked; the JSON is the deepest
// level's report with a "lods" list of every level.

int run_lod_chain(const DecimateArgs& a, LoadedMesh& in, const DecimateOptions& o,
                  double load_s, double segment_s, size_t wedges_in) {
  const auto t0 = std::chrono::steady_clock::now();
  const std::vector<Lod> levels = a.work.run_lods(in, o, a.input, a.output);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (size_t i = 0; i < levels.size() && !a.write_labels.empty(); ++i) {
    const std::vector<int32_t>& l = levels[i].report.face_labels;
    write_labels(lod_path(a.write_labels, i), std::vector<int>(l.begin(), l.end()));
  }
  const Lod& deepest = levels.back();
  const std::vector<std::string> lost = not_written(in, a.output);
  const std::vector<std::string> ran = run_warnings(levels, o);
  if (!a.json.empty()) {
    nlohmann::json j =
        nlohmann::json::parse(report_json(deepest.report, o, a.input, load_s, segment_s, deepest.attributes,
                                          wedges_in, all_warnings(in, lost, ran)));
    nlohmann::json list = nlohmann::json::array();
    for (size_t i = 0; i < levels.size(); ++i) {
      const DecimateReport& r = levels[i].report;
      list.push_back({{"file", lod_path(a.output, i)},
                      {"target_faces", r.target_faces},
                      {"faces", r.faces_after},
                      {"vertices", r.vertices_after},
                      {"max_error_relative", r.max_error_relative},
                      {"stop", to_string(r.stop)},
                      {"parts_removed", {{"parts", r.parts_removed}, {"faces", r.part_faces_removed}}}});
    }
    j["lods"] = list;
    j["timings_s"]["lods"] = seconds;
    write_file_atomic(a.json, j.dump(2) + "\n");
  }
  if (!a.quiet) {
    warn(a.output, lost);
    warn(a.input, ran);
    std::cout << std::fixed << a.input << ": " << deepest.report.faces_before << " faces ->";
    for (size_t i = 0; i < levels.size(); ++i) {
      std::cout << (i ? ", " : " ") << levels[i].report.faces_after << " (" << lod_path(a.output, i) << ")";
    }
    std::cout << "; deepest stop: " << to_string(deepest.report.stop) << ", largest collapse error " << std::setprecision(6)
              << deepest.report.max_error_relative << " of the diagonal; " << std::setprecision(3) << seconds
              << " s\n";
  }
  return kExitOk;
}

int run_decimate(const DecimateArgs& a) {
  DecimateOptions o = a.work.to_options();
  const SegmentOptions seg_options = a.work.seg.to_options();
  a.work.refuse_unused_segmentation(!a.face_labels.empty()     ? "the regions are given (--face-labels)"
                                    : !a.vertex_labels.empty() ? "the regions are given (--vertex-labels)"
                                                               : a.work.why_unsegmented(!a.write_labels.empty(), "--write-labels"));
  a.work.refuse_overwriting_input(a.input, a.output);
  for (const std::string* p : {&a.write_labels, &a.json}) {
    if (!p->empty()) refuse_output(a.input, *p);
  }
  {
    // Each file the run writes (with --lods, every level's mesh and labels) is its own.
    std::vector<std::pair<std::string, std::string>> outputs;
    const size_t levels = a.work.lod_ratios().size();
    for (size_t i = 0; i < std::max<size_t>(levels, 1); ++i) {
      const std::string level = levels ? " (LOD" + std::to_string(i + 1) + ")" : "";
      outputs.emplace_back("OUT" + level, levels ? lod_path(a.output, i) : a.output);
      if (!a.write_labels.empty()) {
        outputs.emplace_back("--write-labels" + level, levels ? lod_path(a.write_labels, i) : a.write_labels);
      }
    }
    outputs.emplace_back("--json", a.json);
    refuse_same_outputs(outputs);
  }

  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> volume_height;
  LoadedMesh in = load_mesh_or_volume(a.input, a.work.load, a.volume, a.quiet, volume_height);
  MaterialLabels materials(in, parse_labels_from(a.work.labels_source), a.input);
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  double segment_s = 0;
  size_t regions = 0;
  if (!a.face_labels.empty()) {
    o.face_labels = read_label_file(a.face_labels, in.mesh.n_faces(), "faces");
  } else if (!a.vertex_labels.empty()) {
    o.vertex_labels = read_label_file(a.vertex_labels, in.mesh.n_vertices(), "vertices");
  } else if ((o.policy != BoundaryPolicy::kNone || !a.write_labels.empty()) && !materials.replaces_segmentation()) {
    const auto ts = std::chrono::steady_clock::now();
    const Segmentation seg = segment_input(in.mesh, std::move(volume_height), seg_options);
    o.face_labels = a.work.labels_from(in.mesh, seg, &regions);
    segment_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - ts).count();
  }
  if (!o.vertex_labels.empty() && materials.active()) {
    // The materials are face labels: the vertex labels become the faces' (as the decimator reads them), each
    // split by material, so that the material boundaries are kept too.
    o.face_labels = materials.combine_vertex_labels(in.mesh, o.vertex_labels);
    o.vertex_labels.clear();
  } else if (o.vertex_labels.empty()) {
    o.face_labels = materials.combine(o.face_labels);
  }
  // A progress bar only where a person watches: stderr a terminal, not --quiet.
  if (!a.quiet && isatty(STDERR_FILENO)) {
    o.progress = [](double f) {
      const int w = 40, filled = static_cast<int>(f * w);
      std::fprintf(stderr, "\rdecimate [%s%s] %3d%%", std::string(filled, '#').c_str(),
                   std::string(w - filled, ' ').c_str(), static_cast<int>(f * 100));
      if (f >= 1.0) std::fprintf(stderr, "\n");
      return true;
    };
  }
  o = a.work.for_input(std::move(o), in);
  const size_t wedges_in = in.attributes.wedge_count();
  if (!a.work.lods.empty()) return run_lod_chain(a, in, o, load_s, segment_s, wedges_in);
  const DecimateReport r = decimate_loaded(in, o);
  a.work.save(in.mesh, r, a.output, &in);
  const std::vector<std::string> lost = not_written(in, a.output);
  const std::vector<std::string> ran = run_warnings(r, o);
  if (!a.write_labels.empty()) {
    write_labels(a.write_labels, std::vector<int>(r.face_labels.begin(), r.face_labels.end()));
  }
  if (!a.json.empty()) {
    write_file_atomic(a.json, report_json(r, o, a.input, load_s, segment_s, in.attributes, wedges_in,
                                          all_warnings(in, lost, ran)));
  }
  if (!a.quiet) {
    warn(a.output, lost);
    warn(a.input, ran);
    std::cout << std::fixed << std::setprecision(3) << a.input << ": " << r.faces_before << " -> " << r.faces_after
              << " faces (" << r.vertices_before << " -> " << r.vertices_after << " vertices), boundaries "
              << to_string(o.policy);
    if (regions > 0) std::cout << " (" << regions << " regions from segmentation)";
    if (materials.active()) {
      // Without a policy the labels constrain nothing: the materials go with the faces, merged where they meet.
      std::cout << " (" << materials.material_count()
                << (o.policy == BoundaryPolicy::kNone ? " materials carried, kept apart only with --preserve-boundaries)"
                                                      : " materials kept apart)");
    }
    std::cout << ", largest collapse error " << std::setprecision(6) << r.max_error_relative << " of the diagonal, stop: "
              << to_string(r.stop) << ", " << r.refused.total() << " collapses refused; load "
              << std::setprecision(3) << load_s << " s, segment " << segment_s << " s, decimate " << r.seconds()
              << " s -> " << a.output << "\n";
  }
  return kExitOk;
}

void add_decimate_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<DecimateArgs>();
  CLI::App* sub = app.add_subcommand("decimate", "Reduce a mesh by quadric edge collapse, keeping region boundaries");
  sub->add_option("IN", args->input, "Input mesh (obj, off, ply, stl, gltf, glb); with --volume or --shape, OUT")
      ->required();
  sub->add_option("OUT", args->output, "Output mesh");
  auto* fl = sub->add_option("--face-labels", args->face_labels, "Region id per face (instead of segmenting)");
  sub->add_option("--vertex-labels", args->vertex_labels, "Region id per vertex (instead of segmenting)")
      ->excludes(fl);
  sub->add_option("--write-labels", args->write_labels, "Write one region id per output face");
  sub->add_option("--json", args->json, "Write the report as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No progress, summary or warnings");
  args->work.add_to(*sub);
  args->volume.add_to(*sub);
  sub->callback([run, args] {
    args->work.finish_parse();
    *run = [args] {
      args->volume.resolve_positionals(args->input, args->output);
      try {
        return run_decimate(*args);
      } catch (const MeshError& e) {
        // The library's mesh errors (a coordinate its arithmetic cannot take) name no file: the input's.
        const std::string what = e.what();
        if (args->input.empty() || what.rfind(args->input + ":", 0) == 0) throw;
        throw MeshError(args->input + ": " + what);
      }
    };
  });
}

const CommandRegistrar kRegisterDecimate(20, add_decimate_command);
}  // namespace

}  // namespace basin::cli
