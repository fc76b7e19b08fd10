// `basin segment IN OUT`: watershed segmentation, written as a mesh with one colour per region.
#include <chrono>
#include <iomanip>
#include <iostream>
#include <memory>

#include "basin/error.hpp"
#include "cli.hpp"
#include "mesh_work.hpp"
#include "volume_input.hpp"

namespace basin::cli {

namespace {
struct SegmentArgs {
  std::string input, output, face_labels, vertex_labels, json;
  bool quiet = false;
  SegmentWork work;
  VolumeFlags volume;
};

int run_segment(const SegmentArgs& a) {
  const SegmentFlags& seg_flags = a.work.seg;
  const SegmentOptions options = seg_flags.to_options();
  refuse_mesh_output(a.input, a.output);
  for (const std::string* p : {&a.face_labels, &a.vertex_labels, &a.json}) {
    if (!p->empty()) refuse_output(a.input, *p);
  }
  refuse_same_outputs({{"OUT", a.output},
                       {"--face-labels", a.face_labels},
                       {"--vertex-labels", a.vertex_labels},
                       {"--json", a.json}});
  const auto t0 = std::chrono::steady_clock::now();
  std::vector<double> volume_height;
  LoadedMesh in = load_mesh_or_volume(a.input, a.work.load, a.volume, a.quiet, volume_height);
  const double load_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  Segmentation seg = seg_flags.run(in.mesh, std::move(volume_height));
  const std::vector<Rgb> colours = region_colours(seg.face_labels);
  SaveOptions so;
  so.binary = a.work.binary;
  so.exact_coordinates = in.report.beyond_float;  // the input's own positions, as precise as they matter
  so.face_colors = &colours;
  save_mesh(in.mesh, a.output, so);
  if (!a.face_labels.empty()) write_labels(a.face_labels, seg.face_labels);
  if (!a.vertex_labels.empty()) write_labels(a.vertex_labels, seg.vertex_labels);
  if (!a.json.empty()) {
    write_file_atomic(a.json, segmentation_json(seg, options, a.input, seg_flags.segment_mode(),
                                                seg_flags.automatic_count(), in.report.warnings()));
  }
  if (!a.quiet) {
    std::cout << a.input << ": " << in.mesh.n_faces() << " faces, " << seg.basins.count << " basins, "
              << seg.regions.size() << " regions (mode " << seg_flags.mode << ", height " << to_string(options.height)
              << ", graph " << to_string(seg.graph_kind) << ", "
              << (seg_flags.automatic_count() ? std::string("automatic count")
                  : options.regions > 0   ? "regions " + std::to_string(options.regions)
                                          : "threshold " + std::to_string(options.threshold))
              << "); load " << std::fixed << std::setprecision(3) << load_s << " s, segment "
              << seg.timings.total() << " s -> " << a.output << "\n";
  }
  return kExitOk;
}
}  // namespace

namespace {
void add_segment_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<SegmentArgs>();
  CLI::App* sub = app.add_subcommand("segment", "Segment a mesh into regions (watershed, Mangan & Whitaker 1999)");
  sub->add_option("IN", args->input, "Input mesh (obj, off, ply, stl, gltf, glb); with --volume or --shape, OUT")
      ->required();
  sub->add_option("OUT", args->output, "Output mesh with one colour per region (ply keeps face colours)");
  sub->add_option("--face-labels", args->face_labels, "Write one region id per face, one per line");
  sub->add_option("--vertex-labels", args->vertex_labels, "Write one region id per vertex (-1: unused vertex)");
  sub->add_option("--json", args->json, "Write regions, options and timings as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No summary or warnings");
  args->work.add_to(*sub);
  args->volume.add_to(*sub);
  sub->callback([run, args] {
    *run = [args] {
      args->volume.resolve_positionals(args->input, args->output);
      return run_segment(*args);
    };
  });
}

const CommandRegistrar kRegisterSegment(10, add_segment_command);
}  // namespace

}  // namespace basin::cli
