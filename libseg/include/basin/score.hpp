#pragma once
// Scores of a segmentation against reference (human) segmentations: the four metrics of Chen, Golovinskiy and
// Funkhouser, "A Benchmark for 3D Mesh Segmentation" (SIGGRAPH 2009), on per-face labels, weighted by face
// area. With every face of the same area they are the paper's face-count definitions exactly. All are in
// [0, 1], 0 for identical segmentations (up to renaming the labels).
#include <cstdint>
#include <vector>

namespace basin {

struct SegmentationScore {
  /// 1 - Rand index: over unordered pairs of distinct faces (weighted by the product of their areas), the
  /// fraction that one segmentation puts in one region and the other in two. Symmetric.
  double rand_index_error = 0;
  /// Hamming distance (Rm + Rf) / 2. Symmetric.
  double hamming = 0;
  /// Rm = D_H(pred => ref) / area: for every reference region, the area outside the predicted region that
  /// overlaps it most, summed. High when the prediction splits reference regions (over-segmentation).
  double hamming_rm = 0;
  /// Rf = D_H(ref => pred) / area: the same with the roles swapped. High when the prediction joins reference
  /// regions (under-segmentation).
  double hamming_rf = 0;
  /// Global consistency error: min over the two directions of the area-weighted mean of the local
  /// refinement error E(S1, S2, f) = |R(S1, f) \ R(S2, f)| / |R(S1, f)|. Symmetric.
  double gce = 0;
  /// Local consistency error: the area-weighted mean over faces of min(E(S1, S2, f), E(S2, S1, f)).
  /// Symmetric.
  double lce = 0;
};

/// Scores `pred` against one reference. Labels are any integers (one per face); `face_area` is one weight
/// per face, or empty for unit weights (the paper's face counts). Ties in the best-overlap choice of the
/// Hamming distance go to the smaller label (it does not change the value). Throws OptionError when the
/// sizes differ, a labelling is empty, or an area is negative, not finite, or all areas are 0.
SegmentationScore score_segmentation(const std::vector<int32_t>& pred, const std::vector<int32_t>& ref,
                                     const std::vector<double>& face_area = {});

/// The mean of score_segmentation over the references (the benchmark averages over the human segmentations
/// of each model). Throws OptionError for no reference, and as score_segmentation.
SegmentationScore score_segmentation(const std::vector<int32_t>& pred,
                                     const std::vector<std::vector<int32_t>>& refs,
                                     const std::vector<double>& face_area = {});

// ---------------------------------------------------------------------------------------------------------
// Scores of a segmentation against the mesh's own creases, for parts whose regions are faces that meet at
// sharp edges (CAD exports): no reference needed.

struct Topology;

struct CreaseAgreement {
  /// The share of the length of sharp edges (exterior angle above `sharp_deg`) that lies between two regions;
  /// 1 when the mesh has no sharp edge.
  double crease_recall = 1;
  /// The share of the region-boundary length that lies on bent edges (exterior angle above `bent_deg`): 1
  /// when no boundary crosses a flat face; 1 when there is no boundary.
  double boundary_precision = 1;
  double sharp_deg = 0, bent_deg = 0;  ///< the angles the figures were taken at
  double sharp_length = 0;     ///< total length of the sharp edges
  double boundary_length = 0;  ///< total length of the region boundaries
};

/// Crease recall and boundary precision of one labelling (a label per face of `topo`). Edges on a mesh
/// border are neither sharp nor boundaries. Throws OptionError when the label count differs from the face
/// count or an angle is outside [0, 180].
CreaseAgreement crease_agreement(const Topology& topo, const std::vector<int32_t>& face_labels,
                                 double sharp_deg = 60.0, double bent_deg = 1.0);

}  // namespace basin
