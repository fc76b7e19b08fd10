#pragma once
// The decimator's legality stage: may this edge collapse with this placement? The link condition keeps the
// surface a 2-manifold, the curve rule keeps every curve's course, and the face checks keep every moved face
// a proper triangle turned no further than the limits allow from before the collapse and from the input, and
// near the input surface.
#include <cstdint>
#include <limits>
#include <memory>
#include <vector>

#include "basin/decimate.hpp"
#include "boundary_curves.hpp"
#include "collapse_mesh.hpp"
#include "near_surface.hpp"

namespace basin::detail {

/// Why a collapse was refused (kOk: it was not).
enum class Verdict { kOk, kTopology, kCurve, kFlip, kDegenerate, kQuality, kDistance };

/// Adds one refusal for `v` to its reason's count.
void count_refusal(Verdict v, Refusals& refused);

/// The input's orientation, which no collapse may turn a face against.
struct InputNormals {
  std::vector<Vec3> face;    ///< per face, unit (zero for a zero-area input face)
  std::vector<Vec3> vertex;  ///< per vertex, the area-weighted sum of its faces' normals (not normalised)
};

class Legality {
 public:
  /// `input` is the mesh `mesh` was made from, the surface the distance limit is measured to: it must stay as
  /// it is while check() is called (decimate() writes its output only after the collapses). `diagonal` is
  /// its bounding-box diagonal. `surface`, if given, is measured to instead (a later stage of preserve
  /// measures to the input of the first), and must outlive the checks too.
  Legality(const CollapseMesh& mesh, const BoundaryCurves& curves, InputNormals normals,
           const DecimateOptions& options, const Mesh& input, double diagonal,
           const MeshArrays* surface = nullptr);

  /// Every check of collapsing edge (a, b), a < b, by `move` (with kFree, both ends go to `free_point`).
  Verdict check(int32_t a, int32_t b, Move move, const Vec3& free_point);

  /// Drops the drift limit (max_drift_angle_deg) to 90 degrees, for a run that has no legal collapse left
  /// under it. Returns false if it was 90 or more already (nothing to relax).
  bool relax_drift();
  /// Doubles the distance limit (max_surface_distance), for a run with no legal collapse left under it; past
  /// the diagonal it is off. Returns false if it was off already.
  bool relax_distance();
  /// The distance limit relaxes at most `doublings` times (relax_distance() then returns false).
  void hold_distance(int doublings = 0) { distance_held_after_ = doublings; }
  /// How many times relax_distance() doubled the limit.
  int distance_relaxations() const { return distance_relaxations_; }

  /// What check() reads of face f beyond the mesh arrays.
  void prefetch_face(int32_t f) const { prefetch(&normals_.face[f]); }

 private:
  Verdict check_face(int32_t f, int32_t moved, const Vec3& p, int32_t moved2, const Vec3& p2,
                     int32_t survivor);
  /// Whether face f, moved as for check_face, has its centroid or an edge midpoint farther than the limit
  /// from the input surface.
  bool far_from_input(int32_t f, int32_t moved, const Vec3& p, int32_t moved2, const Vec3& p2);
  /// Whether x lies within the distance limit of a face around edge (a, b) after its collapse (the faces of a
  /// and b but those on the edge, `moved` and `moved2` at p).
  bool near_new_faces(const Vec3& x, int32_t a, int32_t b, int32_t moved, int32_t moved2, const Vec3& p) const;
  uint32_t next_epoch();

  const CollapseMesh& mesh_;
  const BoundaryCurves& curves_;
  const InputNormals normals_;
  double cos_max_angle_ = 0.5;
  double cos_max_angle_sq_ = 0.25;
  double cos_drift_ = 0;  ///< no face may end further than acos(this) from its input normal
  double cos_drift_sq_ = 0;
  double min_quality_ = 0;
  const Mesh& input_mesh_;
  const MeshArrays* surface_ = nullptr;  ///< measured to instead of input_mesh_, if given
  double diagonal_ = 0;
  double max_distance_ = 0;  ///< in mesh units; 0: no distance limit
  int distance_held_after_ = -1;  ///< -1: relaxes until off
  int distance_relaxations_ = 0;
  static constexpr double kNoLimit = std::numeric_limits<double>::infinity();
  double max_distance_sq_ = kNoLimit;  ///< its square; infinite with no limit
  std::vector<int32_t> far_candidates_;  ///< the moved faces of the collapse being checked that need a lookup
  std::unique_ptr<NearSurface> input_;  ///< the input surface, made on the first lookup
  /// Scratch for the link condition: vertices marked with the current epoch are a's neighbours.
  std::vector<uint32_t> mark_;
  uint32_t epoch_ = 0;
  uint32_t edge_epoch_ = 0;  ///< far_from_input: vertices marked with it end an edge already looked up
};

}  // namespace basin::detail
