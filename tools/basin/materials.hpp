#pragma once
// Keeping an input's materials apart through decimation (`basin decimate`, `basin batch`): the material of
// each face (glTF primitives, OBJ usemtl) joins the labels the decimator keeps apart, so two materials never
// merge. Each output face gets back the material of the input face it was (InputCarried, mesh_work.hpp).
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
  std::vector<int32_t> combine(const std::vector<int32_t>& labels) const;
  /// The same from labels per vertex (`vertex_labels`, one per vertex of `mesh`): each face takes the label
  /// the decimator would give it (face_labels_from_vertices), split by material, so that the run keeps the
  /// material boundaries too. Inactive: empty (the vertex labels are used as they are).
  std::vector<int32_t> combine_vertex_labels(const Mesh& mesh, const std::vector<int32_t>& vertex_labels) const;

 private:
  LabelsFrom mode_;
  bool active_ = false;
  size_t count_ = 0;
  std::vector<int32_t> face_materials_;
};

}  // namespace basin::cli
