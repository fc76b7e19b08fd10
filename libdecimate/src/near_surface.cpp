// The grid of near_surface.hpp: cells keyed by their integer coordinates, each listing the triangles whose
// distance to the cell's centre is at most the cell's half-diagonal (every triangle that meets the cell, and
// a few that pass just outside it).
#include "near_surface.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "basin/internal/bvh.hpp"

namespace basin::detail {

namespace {

constexpr int kKeyBits = 21;                       // per axis in a cell's key
constexpr int64_t kMaxCells = int64_t{1} << 20;    // cells along an axis at most, well inside the key
constexpr int64_t kOffset = 2;                     // a cell index of -2 or more keys as a non-negative number

}  // namespace

NearSurface::NearSurface(std::vector<Vec3> positions, std::vector<int32_t> triangles)
    : pos_(std::move(positions)), tri_(std::move(triangles)) {
  for (int a = 0; a < 3; ++a) lo_[a] = std::numeric_limits<double>::infinity(), hi_[a] = -lo_[a];
  for (int32_t v : tri_) {
    for (int a = 0; a < 3; ++a) lo_[a] = std::min(lo_[a], pos_[v][a]), hi_[a] = std::max(hi_[a], pos_[v][a]);
  }
}

int64_t NearSurface::cell_of(double x, int axis) const {
  return static_cast<int64_t>(std::floor((x - lo_[axis]) / cell_));
}

uint64_t NearSurface::key(int64_t i, int64_t j, int64_t k) const {
  return (static_cast<uint64_t>(i + kOffset) << (2 * kKeyBits)) |
         (static_cast<uint64_t>(j + kOffset) << kKeyBits) | static_cast<uint64_t>(k + kOffset);
}

void NearSurface::build(double cell) {
  double extent = 0;
  for (int a = 0; a < 3; ++a) extent = std::max(extent, hi_[a] - lo_[a]);
  cell_ = std::max(cell, extent / static_cast<double>(kMaxCells - 8));
  if (!(cell_ > 0)) cell_ = 1;  // every corner in one point: one cell holds it all
  const double reach_sq = 0.75 * cell_ * cell_;  // (half the cell's diagonal)^2
  cells_.clear();
  const size_t faces = tri_.size() / 3;
  // Triangles much larger than a cell (a CAD part's long slivers) visit many cells each: past this many
  // visits the grid starts again twice as coarse, which only makes a query visit more triangles (any cell
  // width answers exactly).
  const size_t budget = 64 * faces + (size_t{1} << 22);
  size_t visits = 0;
  for (size_t f = 0; f < faces; ++f) {
    const Vec3& a = pos_[tri_[3 * f]];
    const Vec3& b = pos_[tri_[3 * f + 1]];
    const Vec3& c = pos_[tri_[3 * f + 2]];
    int64_t from[3], to[3];
    for (int x = 0; x < 3; ++x) {
      from[x] = cell_of(std::min({a[x], b[x], c[x]}), x);
      to[x] = cell_of(std::max({a[x], b[x], c[x]}), x);
    }
    const bool one = from[0] == to[0] && from[1] == to[1] && from[2] == to[2];
    visits += static_cast<size_t>((to[0] - from[0] + 1) * (to[1] - from[1] + 1) * (to[2] - from[2] + 1));
    if (visits > budget) {
      build(2 * cell_);
      return;
    }
    for (int64_t i = from[0]; i <= to[0]; ++i) {
      for (int64_t j = from[1]; j <= to[1]; ++j) {
        for (int64_t k = from[2]; k <= to[2]; ++k) {
          if (!one) {
            const Vec3 centre(lo_[0] + (static_cast<double>(i) + 0.5) * cell_,
                              lo_[1] + (static_cast<double>(j) + 0.5) * cell_,
                              lo_[2] + (static_cast<double>(k) + 0.5) * cell_);
            if ((closest_point_on_triangle(centre, a, b, c) - centre).sqrnorm() > reach_sq) continue;
          }
          cells_[key(i, j, k)].push_back(static_cast<int32_t>(f));
        }
      }
    }
  }
}

bool NearSurface::within(const Vec3& p, double distance) {
  if (cell_ == 0 || distance > 2 * cell_) build(distance);
  for (int a = 0; a < 3; ++a) {
    // Outside the input's box by more than the distance (or not a number): nothing is that near.
    if (!(p[a] >= lo_[a] - distance && p[a] <= hi_[a] + distance)) return false;
  }
  const double d_sq = distance * distance;
  const auto near_in = [&](int64_t i, int64_t j, int64_t k) {
    const auto it = cells_.find(key(i, j, k));
    if (it == cells_.end()) return false;
    for (int32_t f : it->second) {
      const Vec3 q = closest_point_on_triangle(p, pos_[tri_[3 * f]], pos_[tri_[3 * f + 1]], pos_[tri_[3 * f + 2]]);
      if ((q - p).sqrnorm() < d_sq) return true;
    }
    return false;
  };
  // A triangle within the distance meets a cell within the distance of p: the cells of the box around p.
  // p's own cell first, where a near triangle usually is.
  const int64_t own[3] = {cell_of(p[0], 0), cell_of(p[1], 1), cell_of(p[2], 2)};
  if (near_in(own[0], own[1], own[2])) return true;
  int64_t from[3], to[3];
  for (int a = 0; a < 3; ++a) from[a] = cell_of(p[a] - distance, a), to[a] = cell_of(p[a] + distance, a);
  for (int64_t i = from[0]; i <= to[0]; ++i) {
    for (int64_t j = from[1]; j <= to[1]; ++j) {
      for (int64_t k = from[2]; k <= to[2]; ++k) {
        if ((i != own[0] || j != own[1] || k != own[2]) && near_in(i, j, k)) return true;
      }
    }
  }
  return false;
}

}  // namespace basin::detail
