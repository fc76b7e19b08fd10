// `basin extract IN --face-labels FILE --out-dir DIR`: each region as its own mesh (the paper's Fig. 17; with
// --mode parts, the parts of an organic shape).
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "basin/error.hpp"
#include "basin/attributes.hpp"
#include "cli.hpp"
#include "mesh_work.hpp"

namespace basin::cli {

namespace {
/// Formats that store 32-bit float coordinates.
bool float_format(const std::string& format) { return format == "stl" || format == "gltf" || format == "glb"; }

struct ExtractArgs {
  std::string input, face_labels, out_dir, format = "ply";
  bool quiet = false;
  SegmentFlags seg;
  LoadFlags load;
};

int run_extract(const ExtractArgs& a) {
  // Each region's name ends ".FORMAT": a format save_mesh writes, said before the input is read.
  refuse_unwritable_format_name("--format", a.format);
  if (!a.face_labels.empty()) a.seg.refuse_unused("the regions are given (--face-labels)");
  LoadedMesh in = load_input(a.input, a.load, a.quiet);
  std::vector<int> labels;
  if (!a.face_labels.empty()) {
    labels = read_labels(a.face_labels);
    if (labels.size() != in.mesh.n_faces()) {
      throw IoError(IoError::Kind::kParse, a.face_labels,
                    "has " + std::to_string(labels.size()) + " labels but " + a.input + " has " +
                        std::to_string(in.mesh.n_faces()) + " faces");
    }
  } else {
    const Segmentation seg = a.seg.run(in.mesh);  // --mode parts: the parts as separate meshes
    labels.assign(seg.face_labels.begin(), seg.face_labels.end());
  }
  ensure_dir(a.out_dir);
  std::map<int, std::vector<int32_t>> faces_of;
  for (size_t f = 0; f < labels.size(); ++f) faces_of[labels[f]].push_back(static_cast<int32_t>(f));
  const std::string stem = std::filesystem::path(a.input).stem().string();
  auto region_path = [&](const std::string& label) {
    return (std::filesystem::path(a.out_dir) / (stem + "-region-" + label + "." + a.format)).string();
  };
  if (!a.quiet) {
    // What the format leaves out is the same for every region: said once, for them all.
    const std::string all_regions = region_path("*");
    for (const std::string& w : not_written(in, all_regions)) {
      std::cerr << "basin: " << all_regions << ": warning: " << w << "\n";
    }
    if (float_format(a.format) && !float_exact(in.mesh)) {
      std::cerr << "basin: " << all_regions << ": warning: coordinates rounded to 32-bit floats: " << a.format
                << " output holds no more (obj, ply and off keep them exactly)\n";
    }
  }
  const MeshArrays all = to_arrays(in.mesh);
  const CornerAttributes& attributes = in.attributes;
  for (const auto& [label, faces] : faces_of) {
    // The region's faces on their own vertices, each corner with the wedge it had; the input's exact positions.
    MeshArrays part;
    std::vector<int32_t> remap(all.vertex_count(), -1), wedge_remap(attributes.wedge_count(), -1);
    std::vector<int32_t> corner_wedges;
    CornerAttributes part_attributes;
    part_attributes.channels = attributes.channels;
    part_attributes.stride = attributes.stride;
    for (int32_t f : faces) {
      for (int k = 0; k < 3; ++k) {
        const size_t corner = 3 * static_cast<size_t>(f) + static_cast<size_t>(k);
        const int32_t v = all.triangles[corner];
        if (remap[v] < 0) {
          remap[v] = static_cast<int32_t>(part.vertex_count());
          part.positions.insert(part.positions.end(), all.positions.begin() + 3 * v, all.positions.begin() + 3 * v + 3);
        }
        part.triangles.push_back(remap[v]);
        if (attributes.empty()) continue;
        const int32_t w = attributes.corners[corner];
        if (wedge_remap[w] < 0) {
          wedge_remap[w] = static_cast<int32_t>(part_attributes.wedge_count());
          part_attributes.values.insert(part_attributes.values.end(), attributes.wedge(w),
                                        attributes.wedge(w) + attributes.stride);
        }
        corner_wedges.push_back(wedge_remap[w]);
      }
    }
    // As load_mesh builds a mesh: a face OpenMesh refuses beside the others here is kept on copies of its
    // vertices, not dropped.
    BuildReport build;
    const Mesh pm = from_arrays_keeping_faces(part, build);
    std::vector<int32_t> source_face;
    for (size_t t = 0, skip = 0; t < faces.size(); ++t) {
      if (skip < build.skipped_faces.size() && static_cast<size_t>(build.skipped_faces[skip]) == t) {
        ++skip;
        continue;
      }
      source_face.push_back(faces[t]);
    }
    if (!attributes.empty()) part_attributes.corners = corners_of_built_faces(part, pm, build, corner_wedges);
    const std::string name = region_path(std::to_string(label));
    SaveOptions so;
    so.exact_coordinates = true;  // the input's own positions
    InputCarried carried;
    carried.apply(so, in, source_face, &part_attributes, name);
    // Materials without a library or glTF assets (OBJ usemtl alone): each face's name still goes out.
    std::vector<int32_t> face_material;
    if (so.face_labels == nullptr && !in.face_materials.empty()) {
      for (int32_t f : source_face) face_material.push_back(in.face_materials[static_cast<size_t>(f)]);
      so.face_labels = &face_material;
      so.materials = &in.materials;
    }
    save_mesh(pm, name, so);
  }
  if (!a.quiet) {
    std::cout << a.input << ": " << faces_of.size() << " regions written to " << a.out_dir << "\n";
  }
  return kExitOk;
}
}  // namespace

namespace {
void add_extract_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<ExtractArgs>();
  CLI::App* sub = app.add_subcommand("extract", "Write each region of a segmentation as its own mesh (Fig. 17)");
  sub->add_option("IN", args->input, "Input mesh")->required();
  sub->add_option("--face-labels", args->face_labels, "Face label file (one id per face); segments IN if absent");
  sub->add_option("--out-dir", args->out_dir, "Directory for the region meshes")->required();
  sub->add_option("--format", args->format, "Format of the region meshes: ply, obj, off, stl, gltf, glb (each carries what it can of IN's "
                  "texture coordinates, normals and materials)")->capture_default_str();
  sub->add_flag("--quiet,-q", args->quiet, "No summary or warnings");
  args->seg.add_to(*sub);
  args->load.add_to(*sub);
  sub->callback([run, args] {
    // Named as an extension is: ".PLY" is ply (a path is left as it is, for run_extract to refuse).
    std::string& f = args->format;
    if (f.find_first_of("/\\") == std::string::npos) {
      if (!f.empty() && f[0] == '.') f.erase(0, 1);
      for (char& c : f) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    }
    *run = [args] { return run_extract(*args); };
  });
}

const CommandRegistrar kRegisterExtract(20, add_extract_command);
}  // namespace

}  // namespace basin::cli
