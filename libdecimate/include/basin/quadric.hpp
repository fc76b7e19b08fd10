#pragma once
// Garland-Heckbert error quadrics (Garland & Heckbert, "Surface Simplification Using Quadric Error Metrics",
// SIGGRAPH 1997): the sum of squared distances from a point to a set of planes, stored as the symmetric 4x4
// matrix sum(w * p p^T) of the planes p = (n, d) with n.x + d = 0. Ten coefficients plus the total weight, so
// that an error can be turned into a weighted mean squared distance (units: mesh units squared).
#include <cmath>

#include "basin/mesh.hpp"

namespace basin {

struct Quadric {
  // Upper triangle of the 3x3 block A, the vector b and the constant c of  Q(x) = x'Ax + 2b'x + c.
  double a00 = 0, a01 = 0, a02 = 0, a11 = 0, a12 = 0, a22 = 0;
  double b0 = 0, b1 = 0, b2 = 0, c = 0;
  double weight = 0;  ///< sum of the plane weights (areas): Q(x) / weight is a mean squared distance

  /// The plane through `point` with unit normal `n`, weighted by `w`.
  static Quadric plane(const Vec3& n, const Vec3& point, double w) {
    const double d = -(n[0] * point[0] + n[1] * point[1] + n[2] * point[2]);
    Quadric q;
    q.a00 = w * n[0] * n[0], q.a01 = w * n[0] * n[1], q.a02 = w * n[0] * n[2];
    q.a11 = w * n[1] * n[1], q.a12 = w * n[1] * n[2], q.a22 = w * n[2] * n[2];
    q.b0 = w * n[0] * d, q.b1 = w * n[1] * d, q.b2 = w * n[2] * d;
    q.c = w * d * d;
    q.weight = w;
    return q;
  }

  Quadric& operator+=(const Quadric& o) {
    a00 += o.a00, a01 += o.a01, a02 += o.a02, a11 += o.a11, a12 += o.a12, a22 += o.a22;
    b0 += o.b0, b1 += o.b1, b2 += o.b2, c += o.c, weight += o.weight;
    return *this;
  }
  friend Quadric operator+(const Quadric& x, const Quadric& y) {
    // Built in place (not a copy of x and then +=): this sum is on the decimator's hottest path.
    Quadric q;
    q.a00 = x.a00 + y.a00, q.a01 = x.a01 + y.a01, q.a02 = x.a02 + y.a02;
    q.a11 = x.a11 + y.a11, q.a12 = x.a12 + y.a12, q.a22 = x.a22 + y.a22;
    q.b0 = x.b0 + y.b0, q.b1 = x.b1 + y.b1, q.b2 = x.b2 + y.b2, q.c = x.c + y.c;
    q.weight = x.weight + y.weight;
    return q;
  }

  /// Weighted sum of squared plane distances at x (>= 0 up to rounding; clamped).
  double error(const Vec3& x) const {
    const double e = x[0] * (a00 * x[0] + 2 * (a01 * x[1] + a02 * x[2] + b0)) +
                     x[1] * (a11 * x[1] + 2 * (a12 * x[2] + b1)) + x[2] * (a22 * x[2] + 2 * b2) + c;
    return e > 0 ? e : 0;
  }

  /// The minimiser of Q: solves A x = -b. Returns false when A is (near) singular, i.e. the planes do not pin a
  /// point down (a flat or cylindrical neighbourhood), where the caller falls back to endpoints or midpoint.
  bool minimiser(Vec3& x) const {
    // Cofactors of the symmetric A; the determinant is tested against the scale of A so the test is unitless.
    const double c00 = a11 * a22 - a12 * a12, c01 = a02 * a12 - a01 * a22, c02 = a01 * a12 - a02 * a11;
    const double det = a00 * c00 + a01 * c01 + a02 * c02;
    const double scale = a00 + a11 + a22;
    // 1e-6 (1e-9 before): below it the solve follows noise along a weakly pinned direction (a crease line, a
    // cylinder's axis) and can move a vertex a long way for almost no error. With legality's drift limit it
    // took plain mode from 10 of 52 corpus cells worse than OpenMesh to 7 (bench/results/quality.md). Its
    // cost: on the dense 1M-face sphere at 10% the error rises from 2.5e-5 to 4.6e-5 of the diagonal
    // (OpenMesh 4.5e-5), where nearly flat patches now take an endpoint or the midpoint (bench/README.md).
    if (!(std::fabs(det) > 1e-6 * scale * scale * scale)) return false;
    const double c11 = a00 * a22 - a02 * a02, c12 = a01 * a02 - a00 * a12, c22 = a00 * a11 - a01 * a01;
    const double inv = -1.0 / det;
    x = Vec3(inv * (c00 * b0 + c01 * b1 + c02 * b2), inv * (c01 * b0 + c11 * b1 + c12 * b2),
             inv * (c02 * b0 + c12 * b1 + c22 * b2));
    // One test for the three: a sum is finite only if each term is (a finite sum that overflows is refused too,
    // harmlessly: the caller falls back to the endpoints and the midpoint).
    return std::isfinite(x[0] + x[1] + x[2]);
  }
};

}  // namespace basin
