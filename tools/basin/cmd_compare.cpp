// `basin compare [IN]`: decimation with no constraints, with `lock` and with `preserve`, to the same face
// count, measured against the input and pictured (report.md, report.json, PNGs). Without IN it runs on a
// generated shape.
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>

#include "basin/compare.hpp"
#include "basin/error.hpp"
#include "basin/shapes.hpp"
#include "cli.hpp"

namespace basin::cli {

namespace {
struct CompareArgs {
  std::string input, shape, out_dir, face_labels, view = "iso", size = "640x480", placement = "optimal";
  std::vector<double> ratios{0.1};
  int density = 24;
  uint32_t seed = 7;
  size_t samples = SampleOptions{}.samples;
  double tolerance = CompareOptions{}.boundary_tolerance;
  double crease_angle = CompareOptions{}.crease_angle_deg;
  bool quiet = false;
  SegmentFlags seg;
  CreaseMergeFlags crease;
  LoadFlags load;
  const CLI::App* app = nullptr;
};

int run_compare(const CompareArgs& a) {
  if (!a.input.empty() && !a.shape.empty()) throw UsageError("give an input mesh or --shape, not both");
  if (!a.input.empty()) refuse_given(*a.app, {"--density", "--seed"}, "applies to a generated shape (no IN) only");
  if (a.input.empty()) a.load.refuse_unused("no mesh file is read (the shape is generated)");
  if (!a.face_labels.empty()) {
    a.seg.refuse_unused("the regions are given (--face-labels)");
    a.crease.refuse_unused("the regions are given (--face-labels)");
  } else {
    a.crease.refuse_unused(a.seg.segment_mode());
  }
  CompareOptions co;
  co.ratios = a.ratios;
  co.segment = a.seg.to_options();
  co.merge_smooth_boundaries = a.crease.enabled(a.seg.segment_mode());
  co.crease_merge = a.crease.to_options();
  co.samples.samples = a.samples;
  co.boundary_tolerance = a.tolerance;
  co.crease_angle_deg = a.crease_angle;
  co.placement = parse_placement(a.placement);
  ReportFiles files;
  std::tie(files.width, files.height) = parse_image_size(a.size);
  files.view = parse_view(a.view);
  files.colours = region_colour;

  Mesh mesh;
  std::string name;
  LoadedMesh in;
  FaceTextures textures;
  if (!a.input.empty()) {
    refuse_overwrite(a.input, a.out_dir);
    in = load_input(a.input, a.load, a.quiet);
    mesh = in.mesh;
    name = a.input;
    files.y_up = in.report.format == "gltf" || in.report.format == "glb";  // glTF's up is +y
    files.warnings = in.report.warnings();  // (printed by load_input, unless --quiet)
    // A textured input: attributes carried and measured, pictures textured.
    if (!in.attributes.empty()) {
      co.attributes = &in.attributes;
      co.keep_borders = false;  // as basin decimate lets a textured asset's borders move (DecimateWork::for_input)
      if (in.attributes.channel("TEXCOORD_0")) {
        std::vector<int32_t> materials = in.face_materials;
        if (materials.empty()) materials.assign(mesh.n_faces(), 0);
        textures = face_textures(in, materials);
        if (textures.any()) files.textures = &textures;
      }
    }
  } else {
    // The built-in default, as `basin demo` makes it: irregular and rotated.
    ShapeOptions so;
    so.density = a.density;
    so.irregular = true;
    so.rotate = true;
    so.seed = a.seed;
    name = a.shape.empty() ? "cad-part" : a.shape;
    mesh = make_shape(name, so).mesh;
  }
  if (!a.face_labels.empty()) {
    const std::vector<int> labels = read_labels(a.face_labels);
    if (labels.size() != mesh.n_faces()) {
      throw IoError(IoError::Kind::kParse, a.face_labels,
                    std::to_string(labels.size()) + " labels for a mesh of " +
                        std::to_string(mesh.n_faces()) + " faces");
    }
    co.face_labels.assign(labels.begin(), labels.end());
  }
  ensure_dir(a.out_dir);
  const Comparison c = compare_decimations(mesh, co);
  write_comparison(c, mesh, name, a.out_dir, files);
  if (!a.quiet) {
    std::cout << name << ": " << c.faces << " faces, " << c.regions << " regions"
              << (c.segmented ? " (segmented)" : " (given labels)") << "\n";
    for (const RatioResult& run : c.runs) {
      std::cout << "  ratio " << run.ratio << " (target " << run.target_faces << " faces):\n";
      for (const MethodResult& m : run.methods) {
        std::cout << "    " << std::left << std::setw(9) << to_string(m.policy) << std::right << std::setw(8)
                  << m.report.faces_after << " faces  Hausdorff " << std::setprecision(4)
                  << m.surface.distance.hausdorff * 100 << "%  RMS " << m.surface.distance.rms * 100
                  << "%  boundary kept " << m.boundary.kept_fraction << "  crease kept "
                  << m.creases.kept_fraction << "  " << std::fixed << std::setprecision(3) << m.seconds
                  << " s" << std::defaultfloat << "\n";
      }
    }
    std::cout << "  -> " << (std::filesystem::path(a.out_dir) / "report.md").string() << ", report.json, "
              << "segmentation.png, overview.png\n";
  }
  return kExitOk;
}

void add_compare_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<CompareArgs>();
  CLI::App* sub = app.add_subcommand(
      "compare",
      "Decimate three ways (none, lock, preserve) to the same face count; measure and picture them");
  args->app = sub;
  sub->add_option("IN", args->input, "Input mesh; without it a generated shape (--shape, default cad-part)");
  sub->add_option("--out-dir", args->out_dir, "Where report.md, report.json and the PNGs go")->required();
  sub->add_option("--ratio", args->ratios, "Face ratio in (0, 1]; repeat for several")
      ->capture_default_str()
      ->check(in_range(OptionType::kReal, OptionRange::above(0, 1)));
  sub->add_option("--face-labels", args->face_labels, "One region id per face (default: segment the input)");
  sub->add_option("--shape", args->shape, "Without IN: cube, sparse-cube, cylinder, sphere, torus, cad-part");
  add_shape_flags(*sub, args->density, args->seed, "With --shape: ");
  sub->add_option("--samples", args->samples, "Surface samples each way for the distances")
      ->capture_default_str()
      ->check(in_range(OptionType::kInteger, OptionRange::closed(1, 1e8)));
  sub->add_option("--tolerance", args->tolerance,
                  "A boundary counts as kept within this fraction of the diagonal of an output edge")
      ->capture_default_str()
      ->check(in_range(OptionType::kReal, OptionRange{0, 1, true, true}));
  sub->add_option("--crease-angle", args->crease_angle, "Input edges sharper than this (degrees) are creases")
      ->capture_default_str()
      ->check(in_range(OptionType::kReal, OptionRange::closed(0, 180)));
  sub->add_option("--placement", args->placement, "optimal, endpoint")->capture_default_str();
  sub->add_option("--view", args->view, "iso, front, back, left, right, top, bottom")->capture_default_str();
  sub->add_option("--size", args->size, "Size of each picture, WxH pixels")
      ->capture_default_str()
      ->check(image_size_check());
  sub->add_flag("--quiet,-q", args->quiet, "No summary or warnings");
  args->seg.add_to(*sub);
  args->crease.add_to(*sub);
  args->load.add_to(*sub);
  sub->callback([run, args] { *run = [args] { return run_compare(*args); }; });
}

const CommandRegistrar kRegisterCompare(70, add_compare_command);
}  // namespace

}  // namespace basin::cli
