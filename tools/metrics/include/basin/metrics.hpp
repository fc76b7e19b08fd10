#pragma once
// How far apart two meshes are: two-sided surface distance (Hausdorff, mean, RMS) by area-weighted sampling
// and exact point-to-triangle distance, normal deviation, and how much of a set of feature curves (region
// boundaries, creases) another mesh keeps. Shared by the CLI (`basin compare`), the tests and the benchmarks.
//
// Distances of mesh_distance are fractions of the reference's bounding-box diagonal; boundary_keeping works
// in absolute units. Everything here is deterministic: the same meshes and options give the same numbers.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "basin/attributes.hpp"
#include "basin/mesh.hpp"

namespace basin {

struct SampleOptions {
  size_t samples = 200000;  ///< surface samples on each mesh (each way); >= 1
  uint32_t seed = 1;        ///< seed of the sample positions
};

/// Distances from the samples of one mesh to the other surface, as fractions of the reference's diagonal.
struct OneSided {
  double max = 0, mean = 0, rms = 0;
};

struct DistanceReport {
  OneSided forward;   ///< samples on the reference, distance to the other mesh
  OneSided backward;  ///< samples on the other mesh, distance to the reference
  double hausdorff = 0, mean = 0,
         rms = 0;       ///< both ways: max of the two maxima; mean and RMS over all samples
  double diagonal = 0;  ///< the reference's bounding-box diagonal (absolute units)
  size_t samples = 0;   ///< samples taken each way
};

/// Two-sided distance between the surfaces of `reference` and `other`. Samples are spread over each surface
/// in proportion to area (jittered strata of the cumulative area, then a uniform point inside the face), and
/// each is measured exactly against the other mesh's triangles. Deleted faces are ignored. Throws MeshError
/// when either mesh has no face of positive area or the reference's diagonal is 0, OptionError for 0 samples.
DistanceReport mesh_distance(const Mesh& reference, const Mesh& other, const SampleOptions& options = {});

/// Angle between the reference's face normal at a sample and the other mesh's face normal at the closest
/// point (orientation counts: a flipped face deviates by 180 degrees). Degrees.
struct NormalDeviation {
  double mean_deg = 0, p95_deg = 0, max_deg = 0;
  size_t samples = 0;
};

/// Normal deviation over `options.samples` area-weighted samples of the reference (the same samples as the
/// forward pass of mesh_distance). Throws as mesh_distance.
NormalDeviation normal_deviation(const Mesh& reference, const Mesh& other, const SampleOptions& options = {});

/// Both of the above from one set of hierarchies and samples (what `basin compare` uses).
struct SurfaceComparison {
  DistanceReport distance;
  NormalDeviation normals;
};
SurfaceComparison compare_surfaces(const Mesh& reference, const Mesh& other,
                                   const SampleOptions& options = {});

/// How far the attributes of `other` (a decimated `reference`) are from the reference's: at area-weighted
/// samples of `other`, the difference between its interpolated attribute and the reference's at the closest
/// point of the reference surface (Euclidean, in the attribute's units: texture widths for texture
/// coordinates, unit-vector lengths for normals). A sample stands for the reference within its own distance
/// from it: where the reference surface within twice that distance of the sample (walked from the closest
/// point, at most 256 faces) holds other values, across a seam, the difference is to the nearest of them. So
/// a seam that the output moved by no more than its geometric error there (which the distances report) is
/// no error, while one moved on the surface, or a face whose corners take values from both sides of a seam
/// (a torn texture), is. The same search starts too from the closest point of the reference surface that
/// faces the sample's way (its normal within 60 degrees of the sample face's), and the nearer values count:
/// an output moved off its input by its error can be nearer another part than the surface it stands for (a
/// button beside a casing, a wall standing on a plate).
struct AttributeError {
  double mean = 0, p95 = 0, max = 0;
  size_t samples = 0;
};
/// Throws OptionError when either mesh lacks the channel or its attributes do not fit it, MeshError as
/// mesh_distance.
AttributeError attribute_error(const Mesh& reference, const CornerAttributes& reference_attributes,
                               const Mesh& other, const CornerAttributes& other_attributes,
                               const std::string& channel, const SampleOptions& options = {});

/// Points on a mesh surface, spread by area (see mesh_distance); `faces[i]` is the face handle index of point
/// i.
struct SurfaceSamples {
  std::vector<Vec3> points;
  std::vector<int32_t> faces;
};
/// Throws MeshError when the mesh has no face of positive area, OptionError for count 0.
SurfaceSamples sample_surface(const Mesh& mesh, size_t count, uint32_t seed);

/// A line segment in space.
struct Segment3 {
  Vec3 a, b;
};

/// Edges between two faces of different labels (the region boundaries), one segment each. Throws MeshError
/// when `face_labels` does not hold one label per face (indexed by face handle index).
std::vector<Segment3> label_boundary_segments(const Mesh& mesh, const std::vector<int>& face_labels);
/// Interior edges whose two face normals differ by more than `angle_deg` degrees (creases). Mesh borders are
/// not included. Throws OptionError for an angle outside [0, 180].
std::vector<Segment3> sharp_edge_segments(const Mesh& mesh, double angle_deg);
/// Every (non-deleted) edge of the mesh.
std::vector<Segment3> mesh_edge_segments(const Mesh& mesh);

/// How many vertices an output needs to keep a mesh's region boundaries within a tolerance on their own
/// vertices, as `preserve` keeps them (a boundary vertex moves only onto a neighbour along its boundary): every
/// junction (a vertex where other than two boundary edges meet) and, along each chain of boundary edges between
/// junctions, the fewest vertices whose chords pass within the tolerance of every input vertex between their
/// ends (then of every point of the input edges between them too). A chord is tried up to the first vertex it
/// misses and over at most kMaxChordEdges input edges, so a chain may be counted a vertex or so high where a
/// longer chord would also hold; a closed loop without junctions starts at one of its vertices and keeps 3 or
/// more. Compare it with an output's vertex count: an output with fewer vertices cannot keep every boundary.
struct BoundaryVertexNeeds {
  static constexpr size_t kMaxChordEdges = 128;
  size_t boundary_vertices = 0;  ///< input vertices on a region boundary
  size_t junctions = 0;          ///< of those, where other than two boundary edges meet
  size_t needed = 0;             ///< junctions and the chains' kept vertices
};

/// BoundaryVertexNeeds of `mesh` with `face_labels` (one per face, else MeshError) and an absolute
/// `tolerance` (>= 0, else OptionError).
BoundaryVertexNeeds boundary_vertex_needs(const Mesh& mesh, const std::vector<int>& face_labels,
                                          double tolerance);

/// How much of a set of reference curves another set keeps.
struct BoundaryKeeping {
  double kept_fraction =
      0;                 ///< length fraction of the reference within the tolerance of the output (1 if empty)
  double hausdorff = 0;  ///< largest distance from a reference sample to the output (absolute; inf if none)
  double length = 0;     ///< total length of the reference segments
};

/// Samples every reference segment at about `sample_spacing` (at least one sample per segment, at the centres
/// of equal sub-intervals, each standing for its share of the length) and measures each sample's distance to
/// the nearest output segment. `tolerance` and `sample_spacing` are absolute. An empty reference keeps
/// everything (fraction 1, Hausdorff 0); an empty output keeps nothing (fraction 0, Hausdorff infinite).
/// Throws OptionError for a negative tolerance or a spacing <= 0.
BoundaryKeeping boundary_keeping(const std::vector<Segment3>& reference, const std::vector<Segment3>& output,
                                 double tolerance, double sample_spacing);

}  // namespace basin
