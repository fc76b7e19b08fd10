// Material labels through decimation (see materials.hpp).
#include "materials.hpp"

#include <algorithm>
#include <map>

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
  if (active_) {
    face_materials_ = in.face_materials;
    materials_ = in.materials;
  }
}

std::vector<int32_t> MaterialLabels::combine(const std::vector<int32_t>& labels) {
  if (!active_) return labels;
  std::map<std::pair<int32_t, int32_t>, int32_t> id;
  std::vector<int32_t> out(face_materials_.size());
  for (size_t f = 0; f < out.size(); ++f) {
    const std::pair<int32_t, int32_t> key{labels.empty() ? 0 : labels[f], face_materials_[f]};
    const auto it = id.emplace(key, static_cast<int32_t>(id.size())).first;
    if (static_cast<size_t>(it->second) == material_of_label_.size()) material_of_label_.push_back(key.second);
    out[f] = it->second;
  }
  return out;
}

void MaterialLabels::apply(const std::vector<int32_t>& output_labels, SaveOptions& so,
                           std::vector<int32_t>& storage) const {
  if (!active_) return;
  storage.resize(output_labels.size());
  for (size_t f = 0; f < output_labels.size(); ++f) {
    const int32_t l = output_labels[f];
    storage[f] = l >= 0 && static_cast<size_t>(l) < material_of_label_.size() ? material_of_label_[l] : -1;
  }
  so.face_labels = &storage;
  so.materials = &materials_;
}

}  // namespace basin::cli
