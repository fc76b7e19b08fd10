// Material labels through decimation (see materials.hpp).
#include "materials.hpp"

#include <algorithm>
#include <map>

#include "basin/constraints.hpp"
#include "basin/error.hpp"

namespace basin::cli {

LabelsFrom parse_labels_from(const std::string& name) {
  if (name == "auto") return LabelsFrom::kAuto;
  if (name == "materials") return LabelsFrom::kMaterials;
  if (name == "segmentation") return LabelsFrom::kSegmentation;
  throw OptionError("--labels-from must be auto, materials or segmentation, not '" + name + "'");
}

MaterialLabels::MaterialLabels(const LoadedMesh& in, LabelsFrom mode, const std::string& path) : mode_(mode) {
  std::vector<int32_t> distinct(in.face_materials);
  std::sort(distinct.begin(), distinct.end());
  count_ = static_cast<size_t>(std::unique(distinct.begin(), distinct.end()) - distinct.begin());
  if (mode == LabelsFrom::kMaterials && count_ < 2) {
    throw IoError(IoError::Kind::kParse, path,
                  "--labels-from materials, but the file's faces have " + std::to_string(count_) +
                      (count_ == 1 ? " material" : " materials") + " (2 or more needed)");
  }
  active_ = mode != LabelsFrom::kSegmentation && count_ >= 2;
  if (active_) face_materials_ = in.face_materials;
}

std::vector<int32_t> MaterialLabels::combine(const std::vector<int32_t>& labels) const {
  if (!active_) return labels;
  std::map<std::pair<int32_t, int32_t>, int32_t> id;
  std::vector<int32_t> out(face_materials_.size());
  for (size_t f = 0; f < out.size(); ++f) {
    const std::pair<int32_t, int32_t> key{labels.empty() ? 0 : labels[f], face_materials_[f]};
    out[f] = id.emplace(key, static_cast<int32_t>(id.size())).first->second;
  }
  return out;
}

std::vector<int32_t> MaterialLabels::combine_vertex_labels(const Mesh& mesh,
                                                           const std::vector<int32_t>& vertex_labels) const {
  if (!active_) return {};
  return combine(face_labels_from_vertices(mesh, vertex_labels));
}

}  // namespace basin::cli
