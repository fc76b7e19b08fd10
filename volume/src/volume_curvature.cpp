// Curvature of an isosurface from its volume (paper 4.1, eqs. 1-3): finite-difference derivatives at the
// samples, interpolated trilinearly to each surface point.
#include <algorithm>
#include <cmath>

#include "basin/error.hpp"
#include "basin/volume.hpp"

namespace basin {

namespace {

// First and second partial derivatives of the field: x, y, z, xx, yy, zz, xy, xz, yz.
using Derivatives = std::array<double, 9>;

// Central differences at sample (i, j, k). A border sample takes the derivatives of its inner neighbour
// (first order accurate there), so no stencil leaves the grid.
Derivatives sample_derivatives(const Volume& v, int i, int j, int k) {
  i = std::clamp(i, 1, v.dims[0] - 2);
  j = std::clamp(j, 1, v.dims[1] - 2);
  k = std::clamp(k, 1, v.dims[2] - 2);
  const double hx = v.spacing[0], hy = v.spacing[1], hz = v.spacing[2];
  auto f = [&](int di, int dj, int dk) { return static_cast<double>(v.at(i + di, j + dj, k + dk)); };
  const double c = f(0, 0, 0);
  Derivatives d;
  d[0] = (f(1, 0, 0) - f(-1, 0, 0)) / (2 * hx);
  d[1] = (f(0, 1, 0) - f(0, -1, 0)) / (2 * hy);
  d[2] = (f(0, 0, 1) - f(0, 0, -1)) / (2 * hz);
  d[3] = (f(1, 0, 0) - 2 * c + f(-1, 0, 0)) / (hx * hx);
  d[4] = (f(0, 1, 0) - 2 * c + f(0, -1, 0)) / (hy * hy);
  d[5] = (f(0, 0, 1) - 2 * c + f(0, 0, -1)) / (hz * hz);
  d[6] = (f(1, 1, 0) - f(1, -1, 0) - f(-1, 1, 0) + f(-1, -1, 0)) / (4 * hx * hy);
  d[7] = (f(1, 0, 1) - f(1, 0, -1) - f(-1, 0, 1) + f(-1, 0, -1)) / (4 * hx * hz);
  d[8] = (f(0, 1, 1) - f(0, 1, -1) - f(0, -1, 1) + f(0, -1, -1)) / (4 * hy * hz);
  return d;
}

// Trilinear interpolation of the sample derivatives at point p. Corners of weight 0 are skipped: a marching
// cubes vertex lies on a grid edge, so it needs two samples' derivatives rather than eight.
Derivatives point_derivatives(const Volume& v, const double* p) {
  int base[3];
  double t[3];
  for (int a = 0; a < 3; ++a) {
    double u = (p[a] - v.origin[a]) / v.spacing[a];
    u = std::clamp(u, 0.0, static_cast<double>(v.dims[a] - 1));
    int i = std::min(static_cast<int>(std::floor(u)), v.dims[a] - 2);
    double frac = u - i;
    // Snap rounding residue, so a point on a grid line does not pull in the neighbouring layer of samples.
    constexpr double kSnap = 1e-9;
    if (frac < kSnap) frac = 0;
    if (frac > 1 - kSnap) {
      if (i + 2 <= v.dims[a] - 1) {
        ++i;
        frac = 0;
      } else {
        frac = 1;
      }
    }
    base[a] = i;
    t[a] = frac;
  }
  Derivatives sum{};
  for (int c = 0; c < 8; ++c) {
    const int bx = c & 1, by = (c >> 1) & 1, bz = (c >> 2) & 1;
    const double w = (bx ? t[0] : 1 - t[0]) * (by ? t[1] : 1 - t[1]) * (bz ? t[2] : 1 - t[2]);
    if (w == 0) continue;
    const Derivatives d = sample_derivatives(v, base[0] + bx, base[1] + by, base[2] + bz);
    for (int m = 0; m < 9; ++m) sum[m] += w * d[m];
  }
  return sum;
}

}  // namespace

VolumeCurvature volume_curvature(const Volume& v, const std::vector<double>& xyz,
                                 const VolumeCurvatureOptions& o) {
  for (int a = 0; a < 3; ++a) {
    if (v.dims[a] < 3) throw OptionError("curvature from a volume needs at least 3 samples along every axis");
  }
  if (v.values.size() != v.size()) throw OptionError("volume holds the wrong number of samples");
  if (xyz.size() % 3 != 0) throw OptionError("point coordinates must come in triples");
  if (!(o.flat >= 0) || !std::isfinite(o.flat)) throw OptionError("flat threshold must be a number >= 0");
  const size_t n = xyz.size() / 3;
  VolumeCurvature out;
  out.mean.assign(n, 0.0);
  out.gaussian.assign(n, 0.0);
  out.total.assign(n, 0.0);
  // Eq. 1 is written for the normal grad phi / |grad phi|, which points out of the solid only when the solid
  // is where phi is low.
  const double h_sign = o.inside == Inside::kBelow ? 1.0 : -1.0;
  for (size_t p = 0; p < n; ++p) {
    const Derivatives d = point_derivatives(v, &xyz[3 * p]);
    const double fx = d[0], fy = d[1], fz = d[2];
    const double fxx = d[3], fyy = d[4], fzz = d[5], fxy = d[6], fxz = d[7], fyz = d[8];
    const double g2 = fx * fx + fy * fy + fz * fz;
    // Eq. 1's numerator is |g|^2 tr(Hess) - g^T Hess g; eq. 2's is g^T adj(Hess) g.
    const double n1 = fx * fx * (fyy + fzz) + fy * fy * (fxx + fzz) + fz * fz * (fxx + fyy) -
                      2 * (fx * fy * fxy + fx * fz * fxz + fy * fz * fyz);
    const double n2 = fx * fx * (fyy * fzz - fyz * fyz) + fy * fy * (fxx * fzz - fxz * fxz) +
                      fz * fz * (fxx * fyy - fxy * fxy) +
                      2 * (fx * fy * (fxz * fyz - fxy * fzz) + fx * fz * (fxy * fyz - fxz * fyy) +
                           fy * fz * (fxy * fxz - fyz * fxx));
    const double mean = h_sign * n1 / (2 * g2 * std::sqrt(g2));
    const double gauss = n2 / (g2 * g2);
    if (!(g2 > 0) || !std::isfinite(mean) || !std::isfinite(gauss)) {
      ++out.degenerate;
      continue;
    }
    out.mean[p] = mean;
    out.gaussian[p] = gauss;
    const double total = std::sqrt(std::max(4 * mean * mean - 2 * gauss, 0.0));
    out.total[p] = total < o.flat ? 0.0 : total;
  }
  return out;
}

}  // namespace basin
