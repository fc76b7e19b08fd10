// The grid of near_surface.hpp: cells keyed by their integer coordinates, each listing the triangles whose box
// holds the cell and whose plane passes within the cell's half-diagonal of its centre (every triangle that
// meets the cell, and some that pass near it).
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
  const size_t faces = tri_.size() / 3;
  // No narrower than the input's mean edge: a cell then holds a few triangles each way, and a triangle
  // meets a few cells (coarse inputs under a small limit were listed in dozens of cells a triangle).
  double edges = 0;
  for (size_t f = 0; f < faces; ++f) {
    for (int k = 0; k < 3; ++k) edges += (pos_[tri_[3 * f + k]] - pos_[tri_[3 * f + (k + 1) % 3]]).norm();
  }
  const double mean_edge = faces > 0 ? edges / static_cast<double>(3 * faces) : 0;
  cell_ = std::max({cell, mean_edge, extent / static_cast<double>(kMaxCells - 8)});
  if (!(cell_ > 0)) cell_ = 1;  // every corner in one point: one cell holds it all
  const auto box = [&](size_t f, int64_t from[3], int64_t to[3]) {
    const Vec3& a = pos_[tri_[3 * f]];
    const Vec3& b = pos_[tri_[3 * f + 1]];
    const Vec3& c = pos_[tri_[3 * f + 2]];
    for (int x = 0; x < 3; ++x) {
      from[x] = cell_of(std::min({a[x], b[x], c[x]}), x);
      to[x] = cell_of(std::max({a[x], b[x], c[x]}), x);
    }
  };
  // Triangles much larger than a cell (a CAD part's long slivers, a limit far below the faces' size) would
  // visit many cells each, and the grid would hold them many times over: past 8 visits a triangle on average
  // it is made twice as coarse, which only makes a query test more triangles (any cell width answers
  // exactly).
  const double budget = 8.0 * static_cast<double>(faces) + 1048576.0;
  for (;;) {
    double visits = 0;
    for (size_t f = 0; f < faces && visits <= budget; ++f) {
      int64_t from[3], to[3];
      box(f, from, to);
      visits += static_cast<double>(to[0] - from[0] + 1) * static_cast<double>(to[1] - from[1] + 1) *
                static_cast<double>(to[2] - from[2] + 1);
    }
    if (visits <= budget) break;
    cell_ *= 2;
  }
  const double reach_sq = 0.75 * cell_ * cell_;  // (half the cell's diagonal)^2
  slot_key_.assign(size_t{1} << 10, 0);
  slot_cell_.assign(slot_key_.size(), 0);
  cell_count_ = 0;
  std::vector<std::pair<uint32_t, int32_t>> pairs;  // (cell, triangle)
  pairs.reserve(faces + faces / 2);
  for (size_t f = 0; f < faces; ++f) {
    const Vec3& a = pos_[tri_[3 * f]];
    const Vec3& b = pos_[tri_[3 * f + 1]];
    const Vec3& c = pos_[tri_[3 * f + 2]];
    int64_t from[3], to[3];
    box(f, from, to);
    // The cells of the triangle's box its plane passes near (a cell farther from the plane than its
    // half-diagonal is farther from the triangle too); a degenerate triangle takes its whole box.
    const Vec3 n = cross(b - a, c - a);
    const double nn = n.sqrnorm();
    const bool one = from[0] == to[0] && from[1] == to[1] && from[2] == to[2];
    for (int64_t i = from[0]; i <= to[0]; ++i) {
      for (int64_t j = from[1]; j <= to[1]; ++j) {
        for (int64_t k = from[2]; k <= to[2]; ++k) {
          if (!one && nn > 0) {
            const Vec3 centre(lo_[0] + (static_cast<double>(i) + 0.5) * cell_,
                              lo_[1] + (static_cast<double>(j) + 0.5) * cell_,
                              lo_[2] + (static_cast<double>(k) + 0.5) * cell_);
            const double h = dot(n, centre - a);
            if (h * h > reach_sq * nn) continue;
          }
          pairs.emplace_back(insert(key(i, j, k)), static_cast<int32_t>(f));
        }
      }
    }
  }
  // A counting sort by cell.
  start_.assign(cell_count_ + 1, 0);
  for (const auto& [cell_index, f] : pairs) ++start_[cell_index + 1];
  for (size_t c = 0; c < cell_count_; ++c) start_[c + 1] += start_[c];
  list_.resize(pairs.size());
  std::vector<uint32_t> at(start_.begin(), start_.end() - 1);
  for (const auto& [cell_index, f] : pairs) list_[at[cell_index]++] = f;
}

size_t NearSurface::slot_of(uint64_t stored) const {
  // A multiplicative hash (Knuth's golden ratio constant), its high bits folded down: the keys' low bits
  // alone repeat along an axis.
  const uint64_t h = stored * 0x9E3779B97F4A7C15ull;
  const size_t mask = slot_key_.size() - 1;
  size_t s = static_cast<size_t>(h ^ (h >> 29)) & mask;
  while (slot_key_[s] != stored && slot_key_[s] != 0) s = (s + 1) & mask;
  return s;
}

uint32_t NearSurface::insert(uint64_t key) {
  size_t s = slot_of(key + 1);
  if (slot_key_[s] == key + 1) return slot_cell_[s];
  if (2 * (cell_count_ + 1) > slot_key_.size()) {
    // Grow to keep the table at most half full, then place every key anew.
    std::vector<uint64_t> keys(2 * slot_key_.size(), 0);
    std::vector<uint32_t> cells(keys.size(), 0);
    keys.swap(slot_key_);
    cells.swap(slot_cell_);
    for (size_t t = 0; t < keys.size(); ++t) {
      if (keys[t] == 0) continue;
      const size_t u = slot_of(keys[t]);
      slot_key_[u] = keys[t];
      slot_cell_[u] = cells[t];
    }
    s = slot_of(key + 1);
  }
  slot_key_[s] = key + 1;
  slot_cell_[s] = static_cast<uint32_t>(cell_count_);
  return static_cast<uint32_t>(cell_count_++);
}

const int32_t* NearSurface::cell_triangles(int64_t i, int64_t j, int64_t k, const int32_t** end) const {
  const size_t s = slot_of(key(i, j, k) + 1);
  if (slot_key_[s] == 0) {
    *end = nullptr;
    return nullptr;
  }
  const uint32_t c = slot_cell_[s];
  *end = list_.data() + start_[c + 1];
  return list_.data() + start_[c];
}

bool NearSurface::within(const Vec3& p, double distance) {
  if (cell_ == 0 || distance > 2 * cell_) build(distance);
  for (int a = 0; a < 3; ++a) {
    // Outside the input's box by more than the distance (or not a number): nothing is that near.
    if (!(p[a] >= lo_[a] - distance && p[a] <= hi_[a] + distance)) return false;
  }
  const double d_sq = distance * distance;
  const auto near_in = [&](int64_t i, int64_t j, int64_t k) {
    const int32_t* end = nullptr;
    for (const int32_t* t = cell_triangles(i, j, k, &end); t != end; ++t) {
      const int32_t f = *t;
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
