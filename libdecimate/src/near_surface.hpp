#pragma once
// Whether a point lies within a distance of the input surface: the question the legality stage asks of the
// points of a new face (max_surface_distance). A uniform grid of cells as wide as the distance, each holding
// the input triangles that may reach into it, answers it exactly from the cells around the point. Unlike a
// hierarchy of the whole input it is built in one pass over the triangles, with a few ids a triangle, and only
// when a run first asks: on a fine mesh whose faces stay small, never.
#include <cstdint>
#include <vector>

#include "basin/mesh.hpp"

namespace basin::detail {

class NearSurface {
 public:
  /// The input surface: `triangles` (3 corners a face) into `positions`, both kept.
  NearSurface(std::vector<Vec3> positions, std::vector<int32_t> triangles);

  /// Whether some point of the input surface is nearer to `p` than `distance` (> 0). Builds the grid on the
  /// first call, with cells `distance` wide (or the input's mean edge, if longer), and again, coarser, when
  /// `distance` has grown past twice that.
  bool within(const Vec3& p, double distance);

 private:
  void build(double cell);
  uint64_t key(int64_t i, int64_t j, int64_t k) const;
  int64_t cell_of(double x, int axis) const;
  /// The slot of a stored key (key + 1) in the table, or the empty slot where it would go.
  size_t slot_of(uint64_t stored) const;
  /// The cell's index, a new one for a cell not met yet.
  uint32_t insert(uint64_t key);
  /// The triangles listed in cell (i, j, k).
  const int32_t* cell_triangles(int64_t i, int64_t j, int64_t k, const int32_t** end) const;

  std::vector<Vec3> pos_;
  std::vector<int32_t> tri_;
  double lo_[3] = {0, 0, 0}, hi_[3] = {0, 0, 0};  ///< the input's box
  double cell_ = 0;  ///< 0: not built yet
  // Open addressing over the cells met (key + 1, 0 for an empty slot) and their indices; the triangles of
  // cell c are list_[start_[c] .. start_[c + 1]).
  std::vector<uint64_t> slot_key_;
  std::vector<uint32_t> slot_cell_;
  size_t cell_count_ = 0;
  std::vector<uint32_t> start_;
  std::vector<int32_t> list_;
};

}  // namespace basin::detail
