#include "working_scale.hpp"

#include <cmath>

namespace basin::detail {

namespace {
constexpr int kLargestUnscaledExponent = 64;  // sides in [2^-64, 2^64]: their 8th powers are normal doubles
}  // namespace

int working_scale_exponent(const Mesh& mesh) {
  const double side = bbox_largest_side(mesh);
  if (!(side > 0) || !std::isfinite(side)) return 0;
  const int e = std::ilogb(side);
  if (e >= -kLargestUnscaledExponent && e < kLargestUnscaledExponent) return 0;
  return -e;
}

void scale_points(Mesh& mesh, int exponent) {
  for (auto v : mesh.vertices()) {
    Vec3& p = mesh.point(v);
    for (int k = 0; k < 3; ++k) p[k] = std::ldexp(p[k], exponent);
  }
}

Mesh scaled_copy(const Mesh& mesh, int exponent) {
  Mesh copy = mesh;
  scale_points(copy, exponent);
  return copy;
}

DecimateOptions scaled_options(const DecimateOptions& options, int exponent) {
  DecimateOptions o = options;
  if (o.max_error_absolute) o.max_error = std::ldexp(o.max_error, exponent);
  for (float& x : o.corner_values) x = std::ldexp(x, exponent);
  return o;
}

void unscale_report(DecimateReport& report, int exponent) {
  report.max_error = std::ldexp(report.max_error, -exponent);
  report.diagonal = std::ldexp(report.diagonal, -exponent);
}

}  // namespace basin::detail
