// `basin demo`: the main job end to end on a built-in CAD-like part, no input file needed.
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "basin/decimate.hpp"
#include "basin/error.hpp"
#include "basin/shapes.hpp"
#include "cli.hpp"

namespace basin::cli {

namespace {
struct DemoArgs {
  std::string out_dir = "demo-out", shape = "cad-part";
  int density = 24;
  bool irregular = true, rotate = true;
  uint32_t seed = 7;
  SegmentFlags seg;
};

int run_demo(const DemoArgs& a) {
  const SegmentOptions options = a.seg.to_options();
  ShapeOptions so;
  so.density = a.density;
  so.irregular = a.irregular;
  so.rotate = a.rotate;
  so.seed = a.seed;
  const Shape shape = make_shape(a.shape, so);
  ensure_dir(a.out_dir);
  namespace fs = std::filesystem;
  const std::string input = (fs::path(a.out_dir) / (a.shape + ".ply")).string();
  save_mesh(shape.mesh, input);
  const Segmentation seg = segment(shape.mesh, options);
  std::vector<Rgb> colours(seg.face_labels.size());
  for (size_t f = 0; f < colours.size(); ++f) colours[f] = region_colour(seg.face_labels[f]);
  const std::string segmented = (fs::path(a.out_dir) / (a.shape + "-segmented.ply")).string();
  SaveOptions save;
  save.face_colors = &colours;
  save_mesh(shape.mesh, segmented, save);
  write_labels((fs::path(a.out_dir) / (a.shape + "-face-labels.txt")).string(), seg.face_labels);
  write_file_atomic((fs::path(a.out_dir) / (a.shape + "-segmentation.json")).string(),
                    segmentation_json(seg, options, input));
  std::cout << "basin demo: generated " << a.shape << " (" << shape.mesh.n_faces() << " faces, "
            << shape.patch_count << " smooth patches) -> " << input << "\n"
            << "  segmentation: " << seg.basins.count << " basins before merging, " << seg.regions.size()
            << " regions after (graph " << to_string(seg.graph_kind) << ", height "
            << to_string(options.height) << ") in " << std::fixed << std::setprecision(3)
            << seg.timings.total() << " s -> " << segmented << "\n";
  // The main job's last step: reduce to 10% keeping the region boundaries in place.
  Mesh reduced = shape.mesh;
  DecimateOptions dec;
  dec.ratio = 0.1;
  dec.policy = BoundaryPolicy::kPreserve;
  dec.face_labels = seg.face_labels;
  const DecimateReport r = decimate(reduced, dec);
  std::vector<Rgb> reduced_colours(r.face_labels.size());
  for (size_t f = 0; f < reduced_colours.size(); ++f) reduced_colours[f] = region_colour(r.face_labels[f]);
  const std::string decimated = (fs::path(a.out_dir) / (a.shape + "-decimated.ply")).string();
  save.face_colors = &reduced_colours;
  save_mesh(reduced, decimated, save);
  std::cout << "  decimation (preserve boundaries): " << r.faces_before << " -> " << r.faces_after
            << " faces, largest collapse error " << std::setprecision(6) << r.max_error_relative
            << " of the diagonal, " << to_string(r.stop) << ", in " << std::setprecision(3) << r.seconds()
            << " s -> " << decimated << "\n";
  return kExitOk;
}
}  // namespace

namespace {
void add_demo_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<DemoArgs>();
  CLI::App* sub =
      app.add_subcommand("demo", "Run the whole job on a generated CAD-like part (no input needed)");
  sub->add_option("--out-dir", args->out_dir, "Where to write the results")->capture_default_str();
  sub->add_option("--shape", args->shape, "cube, sparse-cube, cylinder, sphere, torus, cad-part")
      ->capture_default_str();
  add_shape_flags(*sub, args->density, args->seed, "");
  args->seg.add_to(*sub);
  sub->callback([run, args] { *run = [args] { return run_demo(*args); }; });
}

const CommandRegistrar kRegisterDemo(90, add_demo_command);
}  // namespace

}  // namespace basin::cli
