#include "ring_fit.hpp"
#include "basin/internal/memory.hpp"

#include <algorithm>
#include <cmath>

namespace basin::detail {

namespace {

// Four lanes of doubles: the monomial sums take points four at a time, in two SSE2 registers or, where the
// processor has AVX2, one AVX register (accumulate_sums and solve_normal_equations have a clone for each,
// without FMA, so both round alike). The lanes are added at the end in one fixed order, so the result does not
// depend on which code path built it.
#if defined(__GNUC__) || defined(__clang__)
// The vectors are passed by reference only: by value, without AVX, their ABI differs between compilers.
using Lanes = double __attribute__((vector_size(32)));
inline void load4(Lanes& x, const double* p) { __builtin_memcpy(&x, p, sizeof x); }
inline void prefetch(const void* p) { __builtin_prefetch(p); }
// The clones need GCC (clang's target_clones takes no templates) and the loader's ifunc (glibc); the
// sanitizer builds and -DBASIN_NO_SIMD_CLONES take the default path alone.
#if !defined(__clang__) && defined(__x86_64__) && defined(__GLIBC__) && !defined(__SANITIZE_ADDRESS__) && \
    !defined(BASIN_NO_SIMD_CLONES)
#define BASIN_SIMD_CLONES __attribute__((target_clones("avx2", "default")))
#endif
#else
struct Lanes {
  double v[4] = {0, 0, 0, 0};
  double operator[](int i) const { return v[i]; }
  friend Lanes operator*(Lanes a, Lanes b) {
    return {{a.v[0] * b.v[0], a.v[1] * b.v[1], a.v[2] * b.v[2], a.v[3] * b.v[3]}};
  }
  Lanes& operator+=(Lanes b) {
    for (int i = 0; i < 4; ++i) v[i] += b.v[i];
    return *this;
  }
};
inline void load4(Lanes& x, const double* p) { x = {{p[0], p[1], p[2], p[3]}}; }
inline void prefetch(const void*) {}
#endif
#ifndef BASIN_SIMD_CLONES
#define BASIN_SIMD_CLONES
#endif

inline double total(const Lanes& x) { return (x[0] + x[1]) + (x[2] + x[3]); }

// The monomial sums of `padded` points (a multiple of four) into slot `slot` of `sums` (RingQuadricFit::kSums
// rows).
template <int B>
BASIN_SIMD_CLONES void accumulate_sums(const double* X, const double* Y, const double* Z, size_t padded,
                                      double (&sums)[34][B], int slot) {
  // Every monomial sum the normal equations of the cubic need (degrees 2 to 6), then the right-
  // hand sides z * row. The quadric's system is the leading 5x5 block of the same sums.
  Lanes x2{}, xy{}, y2{}, x3{}, x2y{}, xy2{}, y3{}, x4{}, x3y{}, x2y2{}, xy3{}, y4{};
  Lanes x5{}, x4y{}, x3y2{}, x2y3{}, xy4{}, y5{}, x6{}, x5y{}, x4y2{}, x3y3{}, x2y4{}, xy5{}, y6{};
  Lanes zx2{}, zxy{}, zy2{}, zx{}, zy{}, zx3{}, zx2y{}, zxy2{}, zy3{};
  for (size_t k = 0; k < padded; k += 4) {
    Lanes x, y, z;
    load4(x, X + k), load4(y, Y + k), load4(z, Z + k);
    const Lanes sxx = x * x, sxy = x * y, syy = y * y;
    const Lanes c0 = sxx * x, c1 = sxx * y, c2 = sxy * y, c3 = syy * y;
    x2 += sxx, xy += sxy, y2 += syy;
    x3 += c0, x2y += c1, xy2 += c2, y3 += c3;
    x4 += sxx * sxx, x3y += sxx * sxy, x2y2 += sxx * syy, xy3 += sxy * syy, y4 += syy * syy;
    x5 += c0 * sxx, x4y += c0 * sxy, x3y2 += c0 * syy, x2y3 += c1 * syy, xy4 += c2 * syy, y5 += c3 * syy;
    x6 += c0 * c0, x5y += c0 * c1, x4y2 += c0 * c2, x3y3 += c0 * c3, x2y4 += c1 * c3, xy5 += c2 * c3,
        y6 += c3 * c3;
    zx2 += sxx * z, zxy += sxy * z, zy2 += syy * z, zx += x * z, zy += y * z;
    zx3 += c0 * z, zx2y += c1 * z, zxy2 += c2 * z, zy3 += c3 * z;
  }
  const Lanes all[34] = {x2,  xy,   y2,   x3,   x2y, xy2,  y3,   x4,   x3y, x2y2, xy3,  y4,
                         x5,  x4y,  x3y2, x2y3, xy4, y5,   x6,   x5y,  x4y2, x3y3, x2y4, xy5,
                         y6,  zx2,  zxy,  zy2,  zx,  zy,   zx3,  zx2y, zxy2, zy3};
  for (int i = 0; i < 34; ++i) sums[i][slot] = total(all[i]);
}

}  // namespace

RingQuadricFit::RingQuadricFit(const Topology& t, const std::vector<char>& feature)
    : t_(t), feature_(feature), sums_(), inv_scale_() {
  assign_large(stamp_, t.vertex_count, -1);
  ring_.resize(64);
  local_.resize(3 * 64);
}

RingQuadricFit::Gathered RingQuadricFit::gather_sums(int32_t v, const Vec3& n, int slot) {
  const int32_t* off = t_.vv_offset.data();
  const int32_t* vv = t_.vv.data();
  const int32_t b = off[v], e = off[v + 1];
  if (b == e) return Gathered::kNoFit;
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
  if (m < 5) return Gathered::kNoFit;

  // Coordinates in units of the 1-ring's RMS distance, so the normal equations neither overflow nor underflow
  // at any model scale (the pivot test below does not depend on the unit).
  const Vec3& p = t_.position[v];
  double r2 = 0;
  for (size_t k = 0; k < one_ring; ++k) r2 += (t_.position[ring[k]] - p).sqrnorm();
  if (!(r2 > 0)) return Gathered::kNoFit;
  const double inv = 1.0 / std::sqrt(r2 / static_cast<double>(one_ring));
  Vec3 t1 = std::abs(n[0]) < 0.9 ? OpenMesh::cross(n, Vec3(1, 0, 0)) : OpenMesh::cross(n, Vec3(0, 1, 0));
  t1.normalize();
  const Vec3 ax = t1 * inv, ay = OpenMesh::cross(n, t1) * inv, az = n * inv;
  // Local coordinates, one array per axis and padded to a multiple of four with points at the origin (which
  // add nothing to any sum).
  const size_t padded = (m + 3) & ~size_t(3);
  if (local_.size() < 3 * padded) local_.resize(6 * padded);
  double* X = local_.data();
  double* Y = X + padded;
  double* Z = Y + padded;
  double height = 0;
  for (size_t k = 0; k < m; ++k) {
    const Vec3 d = t_.position[ring[k]] - p;
    X[k] = OpenMesh::dot(d, ax), Y[k] = OpenMesh::dot(d, ay), Z[k] = OpenMesh::dot(d, az);
    height = std::max(height, std::abs(Z[k]));
  }
  if (height < kFlatRing) return Gathered::kFlat;
  for (size_t k = m; k < padded; ++k) X[k] = Y[k] = Z[k] = 0;
  accumulate_sums(X, Y, Z, padded, sums_, slot);
  inv_scale_[slot] = inv;
  points_[slot] = static_cast<int>(m);
  return Gathered::kQueued;
}

namespace {

// The unknowns' monomials x^a y^b (exponents a, b): the quadric's five (a, b, c, d, e of the fit), then the
// cubic's four.
constexpr int kRowExp[9][2] = {{2, 0}, {1, 1}, {0, 2}, {1, 0}, {0, 1}, {3, 0}, {2, 1}, {1, 2}, {0, 3}};

// Index in the sums of monomial x^a y^b, 2 <= a + b <= 6: degree d starts at 0, 3, 7, 12, 18 for d = 2..6,
// then y's power.
constexpr int monomial(int a, int b) {
  const int d = a + b;
  return (d == 2 ? 0 : d == 3 ? 3 : d == 4 ? 7 : d == 5 ? 12 : 18) + b;
}
constexpr int kRhs = 25;  // first right-hand side sum

// The normal matrix's entry (i, j): the index of the sum of monomial row_i * row_j.
struct MatrixIndex {
  int at[9][9];
};
constexpr MatrixIndex matrix_index() {
  MatrixIndex m{};
  for (int i = 0; i < 9; ++i)
    for (int j = 0; j < 9; ++j) m.at[i][j] = monomial(kRowExp[i][0] + kRowExp[j][0], kRowExp[i][1] + kRowExp[j][1]);
  return m;
}
constexpr MatrixIndex kIndex = matrix_index();

// Solves the n x n normal equations of the batch (n = 5: the quadric, 9: the cubic) side by side by
// A = L D L^T (L unit lower triangular): no square roots, one division per pivot. A pivot that vanishes against
// its diagonal entry means the ring spans no such surface (good[b] false). q[i][b]: the coefficients.
template <int n, int B>
BASIN_SIMD_CLONES void solve_normal_equations(const double (&sums)[34][B], double (&q)[9][B], bool (&good)[B]) {
  // W = L D below the diagonal, kept so that each update is one product (the loops over b innermost: one
  // vector operation per two or four slots).
  double L[n][n][B], W[n][n][B], invD[n][B];
  for (int b = 0; b < B; ++b) good[b] = true;
  for (int j = 0; j < n; ++j) {
    const int jj = kIndex.at[j][j];
    double d[B];
    for (int b = 0; b < B; ++b) d[b] = sums[jj][b];
    for (int k = 0; k < j; ++k)
      for (int b = 0; b < B; ++b) d[b] -= W[j][k][b] * L[j][k][b];
    for (int b = 0; b < B; ++b) {
      good[b] = good[b] && d[b] > 1e-12 * sums[jj][b] && d[b] > 0;
      invD[j][b] = 1.0 / (good[b] ? d[b] : 1.0);
    }
    for (int i = j + 1; i < n; ++i) {
      const int ij = kIndex.at[i][j];
      double x[B];
      for (int b = 0; b < B; ++b) x[b] = sums[ij][b];
      for (int k = 0; k < j; ++k)
        for (int b = 0; b < B; ++b) x[b] -= W[i][k][b] * L[j][k][b];
      for (int b = 0; b < B; ++b) {
        W[i][j][b] = x[b];
        L[i][j][b] = x[b] * invD[j][b];
      }
    }
  }
  // Forward substitution (L y = r), scaling (D z = y), back substitution (L^T q = z).
  for (int i = 0; i < n; ++i) {
    for (int b = 0; b < B; ++b) q[i][b] = sums[kRhs + i][b];
    for (int k = 0; k < i; ++k)
      for (int b = 0; b < B; ++b) q[i][b] -= L[i][k][b] * q[k][b];
  }
  for (int i = 0; i < n; ++i)
    for (int b = 0; b < B; ++b) q[i][b] *= invD[i][b];
  for (int i = n - 1; i >= 0; --i) {
    for (int k = i + 1; k < n; ++k)
      for (int b = 0; b < B; ++b) q[i][b] -= L[k][i][b] * q[k][b];
  }
}

}  // namespace

void RingQuadricFit::solve_batch(int count, RingCurvature* out, bool* ok) {
  constexpr int B = kBatch;
  // Unused slots get a system whose numbers are finite (its result is dropped): the monomials of the
  // diagonal set to 1.
  for (int b = count; b < B; ++b) {
    for (int i = 0; i < kSums; ++i) sums_[i][b] = 0;
    for (const auto& e : kRowExp) sums_[monomial(2 * e[0], 2 * e[1])][b] = 1;
    inv_scale_[b] = 0;
  }
  // The cubic where the ring has the points for it and spans one, the quadric elsewhere.
  double q[9][B], q5[9][B];
  bool good[B], good5[B];
  solve_normal_equations<9, B>(sums_, q, good);
  bool any_quadric = false;
  for (int b = 0; b < count; ++b) {
    good[b] = good[b] && points_[b] >= kMinCubicPoints;
    any_quadric = any_quadric || !good[b];
  }
  if (any_quadric) {
    solve_normal_equations<5, B>(sums_, q5, good5);
    for (int b = 0; b < count; ++b) {
      if (good[b]) continue;
      good[b] = good5[b];
      for (int i = 0; i < 5; ++i) q[i][b] = q5[i][b];
    }
  }
  // Fundamental forms of the graph surface at the origin: only the first and second derivatives count; the
  // cubic terms are there so that they do not bias those (see ring_fit.hpp).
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
