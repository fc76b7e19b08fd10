#pragma once
// Keeping an input's materials through decimation (`basin decimate`, `basin batch`): the material of each face
// (glTF primitives, OBJ usemtl) joins the labels the decimator keeps apart, so two materials never merge, and
// goes back onto the output's faces.
#include <string>
#include <vector>

#include "basin/io.hpp"

namespace basin::cli {

/// --labels-from: `auto` keeps material boundaries as well as the usual labels (the segmentation's, or a label
/// file's) when the input has two or more materials; `materials` uses the materials alone (no segmentation);
/// `segmentation` ignores materials (the output gets generic per-region materials).
enum class LabelsFrom { kAuto, kMaterials, kSegmentation };
LabelsFrom parse_labels_from(const std::string& name);  ///< throws OptionError

class MaterialLabels {
 public:
  /// Active when `mode` is not kSegmentation and the input's faces carry at least two distinct materials
  /// (`kMaterials` on an input without them throws IoError naming it).
  MaterialLabels(const LoadedMesh& in, LabelsFrom mode, const std::string& path);
  bool active() const { return active_; }
  /// Materials alone are the labels: the caller does not segment.
  bool replaces_segmentation() const { return active_ && mode_ == LabelsFrom::kMaterials; }
  size_t material_count() const { return count_; }
  /// The labels to decimate with: one id per distinct (label, material) pair of a face, numbered in face order;
  /// `labels` is one per face, or empty (every face label 0). Inactive: `labels` unchanged.
  std::vector<int32_t> combine(const std::vector<int32_t>& labels);
  /// Points `so` at each output face's material (from its decimated label) and at the input's materials, so a
  /// glTF output keeps them. Inactive: leaves `so` alone. `so` then refers to `storage` and to this object,
  /// so that several outputs can be saved at once.
  void apply(const std::vector<int32_t>& output_labels, SaveOptions& so, std::vector<int32_t>& storage) const;

 private:
  LabelsFrom mode_;
  bool active_ = false;
  size_t count_ = 0;
  std::vector<int32_t> face_materials_;
  std::vector<MaterialInfo> materials_;
  std::vector<int32_t> material_of_label_;  ///< per combined label: its material
};

}  // namespace basin::cli
