#pragma once
// Height functions for the watershed (paper, section 4.2): a curvature-like value per vertex, >= 0, high on
// creases and curved parts, low on flat or evenly curved parts.
#include <cstdint>
#include <vector>

#include "basin/topology.hpp"

namespace basin {

enum class HeightKind {
  /// Spectral norm (largest eigenvalue) of the covariance of the normals of the faces around a vertex
  /// (eqs. 4-7). C is symmetric positive semi-definite, so its spectral norm is its largest eigenvalue: the
  /// variance of the normals along the direction they spread most. It is rotation invariant and, unlike the
  /// Frobenius norm, does not add the (small) spread across a crease to the spread along it, so a crease and a
  /// corner of the same sharpness rank alike.
  kCovariance,
  /// Total curvature sqrt(k1^2 + k2^2) = sqrt(4H^2 - 2K) (eq. 3; the paper prints 2K^2, a typo: the
  /// identity is k1^2 + k2^2 = (k1 + k2)^2 - 2 k1 k2). H and K come from a least-squares quadric fitted over
  /// each vertex's 2-ring in a local frame; see DESIGN.md for why not angle-deficit or cotangent estimates.
  kTotal,
  /// Largest exterior (dihedral) angle, in radians, of the edges at a vertex: the paper's first method.
  kDihedral,
  /// Concavity for part segmentation (the minima rule): max(0, -k_min), k_min the smaller principal curvature
  /// of the same 2-ring quadric fit as kTotal, with outward normals (convex positive; see concavity.cpp for
  /// how the orientation is made robust). Zero on convex and saddle-free convex parts, high in concave folds.
  kConcave,
  /// Largest exterior angle, in radians, of the concave edges at a vertex (0 if it has none).
  kConcaveDihedral,
  /// segment()'s default: kTotal on the vertex graph; on the edge graph (sparse meshes, CAD exports) each
  /// edge's own exterior angle in units of a right angle, clamped to 1, and not rescaled by its maximum.
  /// There a curvature (angle per length) would let the smallest hole or pin set the scale and every large
  /// crease would come out shallow; an angle has the same scale on every part, so the merge threshold means
  /// the same angle everywhere. Outside segment() (raw_vertex_height, raw_edge_height) it is kTotal.
  kAuto,
};

struct HeightOptions {
  HeightKind kind = HeightKind::kTotal;
  /// Jacobi smoothing passes of the height field over the vertex graph (uniform weights). Vertices on a
  /// feature edge (see `feature_angle_deg`) keep their value so smoothing does not blur creases.
  int smooth_iterations = 2;
  /// Edges with an exterior angle above this (degrees) are features for smoothing; 180 disables the guard.
  double feature_angle_deg = 40.0;
  /// Fig. 8: normalised heights below this are set to exactly 0 (flat). 0 disables it.
  double flat = 0.0;
};

/// Raw height per vertex (not normalised). Isolated vertices get 0. Edges sharper than `feature_angle_deg`
/// are creases: for kTotal the quadric's 2-ring does not reach across a crease from a vertex off it (so a
/// narrow band between two creases still looks flat from inside), and a vertex on a crease takes at least the
/// crease's own curvature (raw_edge_height), which a quadric fitted across a crease underestimates; not where
/// the sharp edges are a point defect (a connected set of fewer than 5 vertices: a sliver or folded triangle on
/// a smooth surface), whose angle is no curvature of the surface.
std::vector<double> raw_vertex_height(const Topology& topo, HeightKind kind, double feature_angle_deg = 40.0);

/// raw_vertex_height with `feature` = feature_vertices(topo, feature_angle_deg) already at hand (segment()
/// needs it for the smoothing too).
std::vector<double> raw_vertex_height(const Topology& topo, HeightKind kind, double feature_angle_deg,
                                      const std::vector<char>& feature);

/// Per vertex: 1 if the vertex lies on an edge sharper than `feature_angle_deg`.
std::vector<char> feature_vertices(const Topology& topo, double feature_angle_deg);

/// Jacobi smoothing over any CSR graph: each node takes the mean of itself and those neighbours of its own
/// class (feature nodes along their crease, others among themselves). `feature` may be empty (one class).
void smooth_on_graph(const std::vector<int32_t>& offsets, const std::vector<int32_t>& neighbors,
                     const std::vector<char>& feature, std::vector<double>& height, int iterations);

/// smooth_on_graph with the caller's work array (any content; resized to height.size()), so that the passes
/// of one segmentation share one array instead of each allocating a fresh one.
void smooth_on_graph(const std::vector<int32_t>& offsets, const std::vector<int32_t>& neighbors,
                     const std::vector<char>& feature, std::vector<double>& height, int iterations,
                     std::vector<double>& scratch);

/// The edge's own crease measure in the units of `kind` (covariance of its two face normals, its exterior
/// angle, or its angle over the distance between the two face centroids, which approximates the normal
/// curvature across it). Used by the edge-node graph.
double raw_edge_height(const Topology& topo, int32_t edge, HeightKind kind);

/// Smooths in place (see HeightOptions::smooth_iterations).
void smooth_vertex_height(const Topology& topo, std::vector<double>& height, int iterations,
                          double feature_angle_deg);

/// Divides by a robust maximum (the 99.9th percentile; values above it clamp to 1, so heights lie in [0, 1]) and
/// applies the flat threshold. Dividing by the maximum rather than the range keeps a near-constant field (a
/// sphere) near-constant; see DESIGN.md.
void normalise_height(std::vector<double>& height, double flat);

/// normalise_height with the caller's work array (any content; may be overwritten), as for smooth_on_graph.
void normalise_height(std::vector<double>& height, double flat, std::vector<double>& scratch);

/// The 99.9th percentile of `values` (the element at index floor(0.999 n), clamped to n - 1, in ascending
/// order): the robust maximum normalise_height divides by. 0 for no values. `scratch` is a work array as
/// above.
double robust_max(const std::vector<double>& values);
double robust_max(const std::vector<double>& values, std::vector<double>& scratch);

/// Per face: +1 if its normal points out of the solid, -1 if its component is inverted (concavity.cpp). A
/// closed component (no border edge) whose signed volume is negative is inverted; an open component keeps its
/// faces' own orientation (an open surface has no inside, so its normals are taken as outward).
std::vector<int8_t> outward_face_sign(const Topology& topo);

/// kConcave or kConcaveDihedral per vertex (raw_vertex_height's branch for those kinds; concavity.cpp).
std::vector<double> concave_vertex_height(const Topology& topo, HeightKind kind, double feature_angle_deg);
/// concave_vertex_height with `feature` = feature_vertices(topo, feature_angle_deg) already at hand.
std::vector<double> concave_vertex_height(const Topology& topo, HeightKind kind, double feature_angle_deg,
                                          const std::vector<char>& feature);

/// Per edge, the concave kinds' edge measure for the edge-node graph: for a concave edge its exterior angle
/// (kConcaveDihedral) or that angle over the distance between the face centroids (kConcave), 0 for a convex,
/// flat or border edge. Orientation as outward_face_sign.
std::vector<double> concave_edge_height(const Topology& topo, HeightKind kind);

/// raw_edge_height for every edge at once (the concave kinds need the orientation of the whole component).
std::vector<double> raw_edge_heights(const Topology& topo, HeightKind kind);

/// raw_vertex_height, then smoothing, then normalise_height.
std::vector<double> vertex_height(const Topology& topo, const HeightOptions& options);

}  // namespace basin
