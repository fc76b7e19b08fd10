#include "ring_fit.hpp"
#include "basin/internal/memory.hpp"

#include <cmath>

namespace basin::detail {

namespace {

// Two lanes of doubles: the monomial sums take points two at a time (one SSE2 register each), half the
// arithmetic instructions of one point at a time. The lanes are added at the end, in the same order on every
// compiler, so the result does not depend on which code path built it.
#if defined(__GNUC__) || defined(__clang__)
using Lanes = double __attribute__((vector_size(16)));
inline Lanes load2(const double* p) {
  Lanes x;
  __builtin_memcpy(&x, p, sizeof x);
  return x;
}
inline void prefetch(const void* p) { __builtin_prefetch(p); }
#else
struct Lanes {
  double v[2] = {0, 0};
  double operator[](int i) const { return v[i]; }
  friend Lanes operator*(Lanes a, Lanes b) { return {{a.v[0] * b.v[0], a.v[1] * b.v[1]}}; }
  Lanes& operator+=(Lanes b) { v[0] += b.v[0], v[1] += b.v[1]; return *this; }
};
inline Lanes load2(const double* p) { return {{p[0], p[1]}}; }
inline void prefetch(const void*) {}
#endif

inline double total(Lanes x) { return x[0] + x[1]; }

}  // namespace

RingQuadricFit::RingQuadricFit(const Topology& t, const std::vector<char>& feature)
    : t_(t), feature_(feature), sums_(), inv_scale_() {
  assign_large(stamp_, t.vertex_count, -1);
  ring_.resize(64);
  local_.resize(3 * 64);
}

bool RingQuadricFit::gather_sums(int32_t v, const Vec3& n, int slot) {
  const int32_t* off = t_.vv_offset.data();
  const int32_t* vv = t_.vv.data();
  const int32_t b = off[v], e = off[v + 1];
  if (b == e) return false;
  // Room for every candidate (the 1-ring and each neighbour's 1-ring): members are written before the stamp
  // says whether they count, so the gather has no branch on membership (half of those would be mispredicted).
  size_t room = static_cast<size_t>(e - b);
  for (int32_t i = b; i < e; ++i) room += static_cast<size_t>(off[vv[i] + 1] - off[vv[i]]);
  if (ring_.size() < room) ring_.resize(2 * room);
  int32_t* ring = ring_.data();
  int32_t* stamp = stamp_.data();
  size_t m = 0;
  stamp[v] = v;
  const Vec3* position = t_.position.data();
  for (int32_t i = b; i < e; ++i) {
    const int32_t u = vv[i];
    prefetch(position + u);  // read for the coordinates below
    ring[m] = u;
    m += stamp[u] != v;
    stamp[u] = v;
  }
  const size_t one_ring = m;
  const bool on_crease = feature_[v] != 0;
  for (size_t k = 0; k < one_ring; ++k) {
    const int32_t u = ring[k];
    if (feature_[u] && !on_crease) continue;
    for (int32_t i = off[u]; i < off[u + 1]; ++i) {
      const int32_t w = vv[i];
      prefetch(position + w);
      ring[m] = w;
      m += stamp[w] != v;
      stamp[w] = v;
    }
  }
  if (m < 5) return false;

  // Coordinates in units of the 1-ring's RMS distance, so the normal equations neither overflow nor underflow
  // at any model scale (the pivot test below does not depend on the unit).
  const Vec3& p = t_.position[v];
  double r2 = 0;
  for (size_t k = 0; k < one_ring; ++k) r2 += (t_.position[ring[k]] - p).sqrnorm();
  if (!(r2 > 0)) return false;
  const double inv = 1.0 / std::sqrt(r2 / static_cast<double>(one_ring));
  Vec3 t1 = std::abs(n[0]) < 0.9 ? OpenMesh::cross(n, Vec3(1, 0, 0)) : OpenMesh::cross(n, Vec3(0, 1, 0));
  t1.normalize();
  const Vec3 ax = t1 * inv, ay = OpenMesh::cross(n, t1) * inv, az = n * inv;
  // Local coordinates, one array per axis and padded to an even count with a point at the origin (which adds
  // nothing to any sum).
  const size_t padded = (m + 1) & ~size_t(1);
  if (local_.size() < 3 * padded) local_.resize(6 * padded);
  double* X = local_.data();
  double* Y = X + padded;
  double* Z = Y + padded;
  for (size_t k = 0; k < m; ++k) {
    const Vec3 d = t_.position[ring[k]] - p;
    X[k] = OpenMesh::dot(d, ax), Y[k] = OpenMesh::dot(d, ay), Z[k] = OpenMesh::dot(d, az);
  }
  if (padded != m) X[m] = Y[m] = Z[m] = 0;
  // Normal equations of the 5 unknowns (a, b, c, d, e): with the row (x^2, xy, y^2, x, y) the matrix holds only
  // 12 distinct monomial sums and the right-hand side 5.
  Lanes x4{}, x3y{}, x2y2{}, xy3{}, y4{}, x3{}, x2y{}, xy2{}, y3{}, x2{}, xy{}, y2{};
  Lanes zx2{}, zxy{}, zy2{}, zx{}, zy{};
  for (size_t k = 0; k < padded; k += 2) {
    const Lanes x = load2(X + k), y = load2(Y + k), z = load2(Z + k);
    const Lanes sxx = x * x, sxy = x * y, syy = y * y;
    x4 += sxx * sxx, x3y += sxx * sxy, x2y2 += sxx * syy, xy3 += sxy * syy, y4 += syy * syy;
    x3 += sxx * x, x2y += sxx * y, xy2 += sxy * y, y3 += syy * y;
    x2 += sxx, xy += sxy, y2 += syy;
    zx2 += sxx * z, zxy += sxy * z, zy2 += syy * z, zx += x * z, zy += y * z;
  }
  const Lanes all[17] = {x4, x3y, x2y2, xy3, y4, x3, x2y, xy2, y3, x2, xy, y2, zx2, zxy, zy2, zx, zy};
  for (int i = 0; i < 17; ++i) sums_[i][slot] = total(all[i]);
  inv_scale_[slot] = inv;
  return true;
}

void RingQuadricFit::solve_batch(int count, RingCurvature* out, bool* ok) {
  constexpr int B = kBatch;
  // Unused slots get a system whose numbers are finite (its result is dropped).
  for (int b = count; b < B; ++b) {
    for (int i = 0; i < 17; ++i) sums_[i][b] = 0;
    sums_[0][b] = sums_[2][b] = sums_[4][b] = sums_[9][b] = sums_[11][b] = 1;
    inv_scale_[b] = 0;
  }
  // The normal matrix's entry (i, j) is the sum at index kA[i][j]: with the row (x^2, xy, y^2, x, y) it holds
  // only 12 distinct monomial sums.
  static constexpr int kA[5][5] = {{0, 1, 2, 5, 6}, {1, 2, 3, 6, 7}, {2, 3, 4, 7, 8}, {5, 6, 7, 9, 10}, {6, 7, 8, 10, 11}};
  // A = L D L^T (L unit lower triangular): no square roots, one division per pivot. A pivot that vanishes
  // against its diagonal entry means the ring spans no quadric.
  double L[5][5][B], D[5][B], invD[5][B], q[5][B];
  bool good[B];
  for (int b = 0; b < B; ++b) good[b] = true;
  for (int j = 0; j < 5; ++j) {
    for (int b = 0; b < B; ++b) {
      double d = sums_[kA[j][j]][b];
      for (int k = 0; k < j; ++k) d -= L[j][k][b] * L[j][k][b] * D[k][b];
      good[b] = good[b] && d > 1e-12 * sums_[kA[j][j]][b] && d > 0;
      D[j][b] = d;
      invD[j][b] = 1.0 / (good[b] ? d : 1.0);
    }
    for (int i = j + 1; i < 5; ++i) {
      for (int b = 0; b < B; ++b) {
        double x = sums_[kA[j][i]][b];
        for (int k = 0; k < j; ++k) x -= L[i][k][b] * L[j][k][b] * D[k][b];
        L[i][j][b] = x * invD[j][b];
      }
    }
  }
  // Forward substitution (L y = r), scaling (D z = y), back substitution (L^T q = z).
  for (int i = 0; i < 5; ++i) {
    for (int b = 0; b < B; ++b) {
      double x = sums_[12 + i][b];
      for (int k = 0; k < i; ++k) x -= L[i][k][b] * q[k][b];
      q[i][b] = x;
    }
  }
  for (int i = 0; i < 5; ++i)
    for (int b = 0; b < B; ++b) q[i][b] *= invD[i][b];
  for (int i = 4; i >= 0; --i) {
    for (int b = 0; b < B; ++b) {
      double x = q[i][b];
      for (int k = i + 1; k < 5; ++k) x -= L[k][i][b] * q[k][b];
      q[i][b] = x;
    }
  }
  // Fundamental forms of the graph surface at the origin.
  for (int b = 0; b < count; ++b) {
    ok[b] = good[b];
    const double fx = q[3][b], fy = q[4][b], fxx = 2 * q[0][b], fxy = q[1][b], fyy = 2 * q[2][b];
    const double E = 1 + fx * fx, F = fx * fy, G = 1 + fy * fy;
    const double iw = 1.0 / std::sqrt(1 + fx * fx + fy * fy);
    const double LL = fxx * iw, M = fxy * iw, N = fyy * iw;
    const double idet = 1.0 / (E * G - F * F);
    out[b].K = (LL * N - M * M) * idet;
    out[b].H = (E * N - 2 * F * M + G * LL) * (0.5 * idet);
    out[b].inv_scale = inv_scale_[b];
  }
}

}  // namespace basin::detail
