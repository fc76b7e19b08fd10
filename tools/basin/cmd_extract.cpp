// `basin extract IN --face-labels FILE --out-dir DIR`: each region as its own mesh (the paper's Fig. 17; with
// --mode parts, the parts of an organic shape).
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>

#include "basin/error.hpp"
#include "cli.hpp"

namespace basin::cli {

namespace {
struct ExtractArgs {
  std::string input, face_labels, out_dir, format = "ply";
  bool quiet = false;
  SegmentFlags seg;
  LoadFlags load;
};

int run_extract(const ExtractArgs& a) {
  if (a.format != "ply" && a.format != "obj" && a.format != "off" && a.format != "stl") {
    throw UsageError("--format must be ply, obj, off or stl");
  }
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
  const MeshArrays all = to_arrays(in.mesh);
  for (const auto& [label, faces] : faces_of) {
    MeshArrays part;
    std::vector<int32_t> remap(all.vertex_count(), -1);
    for (int32_t f : faces) {
      for (int k = 0; k < 3; ++k) {
        const int32_t v = all.triangles[3 * f + k];
        if (remap[v] < 0) {
          remap[v] = static_cast<int32_t>(part.vertex_count());
          part.positions.insert(part.positions.end(), all.positions.begin() + 3 * v, all.positions.begin() + 3 * v + 3);
        }
        part.triangles.push_back(remap[v]);
      }
    }
    const Mesh pm = from_arrays(part);
    const std::string name = (std::filesystem::path(a.out_dir) / (stem + "-region-" + std::to_string(label) + "." +
                                                                  a.format)).string();
    save_mesh(pm, name);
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
  sub->add_option("--format", args->format, "Format of the region meshes: ply, obj, off, stl")->capture_default_str();
  sub->add_flag("--quiet,-q", args->quiet, "No summary or warnings");
  args->seg.add_to(*sub);
  args->load.add_to(*sub);
  sub->callback([run, args] { *run = [args] { return run_extract(*args); }; });
}

const CommandRegistrar kRegisterExtract(20, add_extract_command);
}  // namespace

}  // namespace basin::cli
