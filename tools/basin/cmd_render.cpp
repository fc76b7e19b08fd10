// `basin render IN OUT.png`: a picture of a mesh (software z-buffer, no display needed).
#include <cctype>
#include <filesystem>
#include <iostream>
#include <memory>

#include "basin/error.hpp"
#include "basin/render.hpp"
#include "cli.hpp"

namespace basin::cli {

namespace {
struct RenderArgs {
  std::string input, output, face_labels, view = "iso", shading = "flat", size = "800x600";
  bool wireframe = false, boundaries = false, quiet = false, untextured = false;
  LoadFlags load;
};

int run_render(const RenderArgs& a) {
  RenderOptions ro;
  std::tie(ro.width, ro.height) = parse_image_size(a.size);
  ro.view = parse_view(a.view);
  ro.shading = parse_shading(a.shading);
  ro.wireframe = a.wireframe;
  if (a.boundaries && a.face_labels.empty()) throw UsageError("--boundaries needs --face-labels");
  if (a.untextured && !a.face_labels.empty()) {
    throw UsageError("--untextured has no effect with --face-labels (region colours are drawn untextured)");
  }
  refuse_output(a.input, a.output);
  {
    std::string ext = std::filesystem::path(a.output).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (ext != ".png") throw UsageError(a.output + ": render writes PNG; name the output .png");
  }
  LoadedMesh in = load_input(a.input, a.load, a.quiet);
  ro.y_up = in.report.format == "gltf" || in.report.format == "glb";  // glTF's up is +y, its front +z
  std::vector<Rgb> colours;
  if (!a.face_labels.empty()) {
    const std::vector<int> labels = read_labels(a.face_labels);
    if (labels.size() != in.mesh.n_faces()) {
      throw IoError(IoError::Kind::kParse, a.face_labels,
                    std::to_string(labels.size()) + " labels for a mesh of " +
                        std::to_string(in.mesh.n_faces()) + " faces");
    }
    colours.resize(labels.size());
    for (size_t f = 0; f < labels.size(); ++f) colours[f] = region_colour(labels[f]);
    ro.face_colours = &colours;
    if (a.boundaries) ro.lines.push_back({label_boundary_segments(in.mesh, labels), {0, 0, 0}, 2});
  }
  // A textured mesh is drawn with its base colour textures (unless region colours are asked for).
  FaceTextures textures;
  if (colours.empty() && !a.untextured && in.attributes.channel("TEXCOORD_0")) {
    std::vector<int32_t> materials = in.face_materials;
    if (materials.empty()) materials.assign(in.mesh.n_faces(), 0);
    textures = face_textures(in, materials);
    for (const std::string& w : textures.warnings) {
      if (!a.quiet) std::cerr << "basin: " << a.input << ": warning: " << w << "\n";
    }
    if (textures.any()) {
      ro.attributes = &in.attributes;
      ro.textures = &textures.textures;
      ro.face_texture = &textures.face_texture;
    }
  }
  write_png(a.output, render(in.mesh, ro));
  if (!a.quiet) {
    std::cout << a.input << ": " << in.mesh.n_faces() << " faces, view " << a.view << ", " << ro.width << "x"
              << ro.height << " -> " << a.output << "\n";
  }
  return kExitOk;
}

void add_render_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand("render", "Render a mesh to PNG (software z-buffer, no display needed)");
  sub->add_option("IN", args->input, "Input mesh (obj, off, ply, stl, gltf, glb)")->required();
  sub->add_option("OUT", args->output, "Output PNG")->required();
  sub->add_option("--face-labels", args->face_labels, "One region id per face: one colour per region");
  sub->add_flag("--boundaries", args->boundaries, "With --face-labels: draw the region boundaries");
  sub->add_flag("--wireframe", args->wireframe, "Draw every edge, so the vertex layout shows");
  sub->add_flag("--untextured", args->untextured,
                "Draw a textured mesh (texture coordinates and a base colour texture) in plain grey");
  sub->add_option("--view", args->view, "iso (front-right-top corner), front, back, left, right, top, bottom")
      ->capture_default_str();
  sub->add_option("--shading", args->shading, "flat, smooth (across edges below 40 degrees), unlit")
      ->capture_default_str();
  sub->add_option("--size", args->size, "Image size, WxH pixels")
      ->capture_default_str()
      ->check(image_size_check());
  sub->add_flag("--quiet,-q", args->quiet, "No summary or warnings");
  args->load.add_to(*sub);
  sub->callback([run, args] { *run = [args] { return run_render(*args); }; });
}

const CommandRegistrar kRegisterRender(60, add_render_command);
}  // namespace

}  // namespace basin::cli
