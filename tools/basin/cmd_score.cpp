// `basin score PRED REF [REF ...]`: a face labelling scored against reference labellings (Chen, Golovinskiy and
// Funkhouser 2009: Rand index error, Hamming distance and its directed parts, GCE, LCE), as a table and JSON.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <iostream>
#include <memory>

#include "basin/error.hpp"
#include "basin/score.hpp"
#include "cli.hpp"

namespace basin::cli {

namespace {
struct ScoreArgs {
  std::string pred, mesh, json;
  std::vector<std::string> refs;
  bool quiet = false;
  LoadFlags load;
};

std::vector<int32_t> read_face_labels(const std::string& path, size_t faces) {
  const std::vector<int> l = read_labels(path);
  if (l.empty()) throw IoError(IoError::Kind::kParse, path, "has no labels");
  if (faces > 0 && l.size() != faces) {
    throw IoError(IoError::Kind::kParse, path,
                  "has " + std::to_string(l.size()) + " labels but the mesh has " + std::to_string(faces) + " faces");
  }
  return std::vector<int32_t>(l.begin(), l.end());
}

nlohmann::json score_json(const SegmentationScore& s) {
  return {{"rand_index_error", s.rand_index_error}, {"hamming", s.hamming}, {"hamming_rm", s.hamming_rm},
          {"hamming_rf", s.hamming_rf},             {"gce", s.gce},         {"lce", s.lce}};
}

int run_score(const ScoreArgs& a) {
  if (a.refs.empty()) throw UsageError("score needs at least one reference labelling");
  if (a.mesh.empty()) a.load.refuse_unused("no mesh is read without --mesh");
  if (!a.json.empty()) {
    refuse_overwrite(a.pred, a.json);
    for (const std::string& r : a.refs) refuse_overwrite(r, a.json);
  }
  std::vector<double> area;
  if (!a.mesh.empty()) {
    const LoadedMesh in = load_input(a.mesh, a.load, a.quiet);
    for (auto f : in.mesh.faces()) area.push_back(in.mesh.calc_face_area(f));
  }
  const std::vector<int32_t> pred = read_face_labels(a.pred, area.size());
  std::vector<std::vector<int32_t>> refs;
  for (const std::string& r : a.refs) {
    refs.push_back(read_face_labels(r, area.size()));
    if (refs.back().size() != pred.size()) {
      throw IoError(IoError::Kind::kParse, r,
                    "has " + std::to_string(refs.back().size()) + " labels but " + a.pred + " has " +
                        std::to_string(pred.size()));
    }
  }
  std::vector<SegmentationScore> each;
  for (const auto& r : refs) each.push_back(score_segmentation(pred, r, area));
  const SegmentationScore mean = score_segmentation(pred, refs, area);
  if (!a.json.empty()) {
    nlohmann::json j;
    j["prediction"] = a.pred;
    j["references"] = a.refs;
    j["weights"] = area.empty() ? "faces" : "area";
    if (!a.mesh.empty()) j["mesh"] = a.mesh;
    j["faces"] = pred.size();
    j["mean"] = score_json(mean);
    nlohmann::json per = nlohmann::json::array();
    for (size_t i = 0; i < each.size(); ++i) per.push_back({{"reference", a.refs[i]}, {"score", score_json(each[i])}});
    j["per_reference"] = per;
    write_file_atomic(a.json, j.dump(2) + "\n");
  }
  if (!a.quiet) {
    std::printf("%s against %zu reference(s), %zu faces, weighted by %s\n", a.pred.c_str(), refs.size(),
                pred.size(), area.empty() ? "face count" : "face area");
    std::printf("%-18s %8s\n", "metric", "mean");
    const std::pair<const char*, double> rows[] = {{"rand-index-error", mean.rand_index_error},
                                                   {"hamming", mean.hamming},
                                                   {"hamming-rm", mean.hamming_rm},
                                                   {"hamming-rf", mean.hamming_rf},
                                                   {"gce", mean.gce},
                                                   {"lce", mean.lce}};
    for (const auto& [name, value] : rows) std::printf("%-18s %8.4f\n", name, value);
  }
  return kExitOk;
}

void add_score_command(CLI::App& app, std::function<int()>* run) {
  auto args = std::make_shared<ScoreArgs>();
  CLI::App* sub = app.add_subcommand(
      "score", "Score a face labelling against references (Rand index error, Hamming, GCE, LCE; Chen et al. 2009)");
  sub->add_option("PRED", args->pred, "Predicted face labels (one integer per face line)")->required();
  sub->add_option("REF", args->refs, "Reference face label files; scores are averaged over them")->required();
  sub->add_option("--mesh", args->mesh, "Mesh the labels belong to: weight faces by area (else by count)");
  sub->add_option("--json", args->json, "Write the mean and per-reference scores as JSON");
  sub->add_flag("--quiet,-q", args->quiet, "No table");
  args->load.add_to(*sub);
  sub->callback([run, args] { *run = [args] { return run_score(*args); }; });
}

const CommandRegistrar kRegisterScore(25, add_score_command);
}  // namespace

}  // namespace basin::cli
