#pragma once
// The one mesh type of the project: OpenMesh's array-kernel triangle mesh in double precision, plus conversion
// from and to the plain index buffers that asset pipelines hold.
#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include <cstdint>
#include <vector>

namespace basin {

struct MeshTraits : public OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  VertexAttributes(OpenMesh::Attributes::Status);
  EdgeAttributes(OpenMesh::Attributes::Status);
  HalfedgeAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status | OpenMesh::Attributes::Normal);
};

using Mesh = OpenMesh::TriMesh_ArrayKernelT<MeshTraits>;
using Vec3 = OpenMesh::Vec3d;

/// A triangle mesh as flat buffers: `positions` holds x,y,z per vertex, `triangles` three vertex indices per face.
struct MeshArrays {
  std::vector<double> positions;
  std::vector<int32_t> triangles;
  size_t vertex_count() const { return positions.size() / 3; }
  size_t face_count() const { return triangles.size() / 3; }
};

/// What from_arrays could not take over as given.
struct BuildReport {
  size_t faces_in = 0;
  size_t degenerate_faces = 0;   ///< faces with a repeated vertex index (skipped)
  size_t nonmanifold_faces = 0;  ///< faces OpenMesh refused (complex edge or vertex; skipped)
  size_t faces_added = 0;
  /// Input indices of the skipped faces (degenerate or non-manifold), ascending: the mesh's face k is the k-th
  /// input face not listed here, so per-face data of the buffers can follow the faces that were added.
  std::vector<int32_t> skipped_faces;
  /// With from_arrays_keeping_faces: the faces kept on copies of their vertices, and the faces dropped as
  /// duplicates of an earlier one (same corners, same order; among the skipped faces).
  size_t faces_kept_apart = 0;
  size_t duplicate_faces = 0;
};

/// Builds a mesh from flat buffers. Throws MeshError for a length not a multiple of 3, an index out of range,
/// or a NaN/Inf coordinate. Faces with repeated indices and faces that would make the mesh non-manifold are
/// skipped and counted in `report` (if given); they never vanish silently.
Mesh from_arrays(const MeshArrays& arrays, BuildReport* report = nullptr);

/// from_arrays for a caller that needs faces to work on (the C API, the Python module): also throws MeshError,
/// saying why, when no face is left (every one had a repeated index or was non-manifold).
Mesh from_arrays_with_faces(const MeshArrays& arrays, BuildReport& report);

/// from_arrays_with_faces keeping the faces OpenMesh refuses to join to the rest (one whose edge already has a
/// face on the same side: a neighbour wound the other way, a third face on an edge; one whose corner's fan
/// cannot take it, as where two parts touch at an edge), as load_mesh does: each on copies of its vertices,
/// joined to the others refused where it can be and apart from the rest, instead of dropped (they were holes
/// in the output). A face with the corners of an earlier one in the same order adds nothing and is dropped
/// (report.duplicate_faces). The copies are appended to `arrays` (its triangles renumbered to the mesh's);
/// `copy_of`, if given, gets the buffers' vertex each copy copies, in order (mesh vertex arrays.vertex_count()
/// as given + i copies (*copy_of)[i]).
Mesh from_arrays_keeping_faces(MeshArrays& arrays, BuildReport& report, std::vector<int32_t>* copy_of = nullptr);

/// The step of from_arrays_keeping_faces on a mesh from_arrays built from `arrays` with `build` its report:
/// reindexes `arrays`, rebuilds `mesh` and `build`; returns the faces kept apart and counts the duplicates in
/// `duplicates`.
size_t keep_refused_faces(MeshArrays& arrays, Mesh& mesh, BuildReport& build, size_t& duplicates,
                          std::vector<int32_t>* copy_of = nullptr);

/// Per-face values of the buffers (one per input face) for the faces from_arrays added, in the mesh's order.
std::vector<int32_t> values_of_added_faces(const std::vector<int32_t>& input_face_values, const BuildReport& report);

/// Per-face values of the mesh (one per face it got) spread back over the input faces; `skipped` fills the
/// faces from_arrays skipped.
std::vector<int32_t> values_of_input_faces(const std::vector<int32_t>& mesh_face_values, const BuildReport& report,
                                           int32_t skipped = -1);

/// Flat buffers of a mesh, in its vertex and face order (deleted elements must be garbage-collected first).
MeshArrays to_arrays(const Mesh& mesh);

/// Axis-aligned bounding-box diagonal length (0 for an empty mesh).
double bbox_diagonal(const Mesh& mesh);

/// The longest side of the axis-aligned bounding box (0 for an empty mesh). Unlike the diagonal it squares
/// nothing, so it is the mesh's size at any scale (a diagonal of 1e-200 squared is 0 in a double).
double bbox_largest_side(const Mesh& mesh);

/// Area of one triangle face.
double face_area(const Mesh& mesh, Mesh::FaceHandle f);

}  // namespace basin
