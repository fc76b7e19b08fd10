// The volume grid, built-in implicit volumes and noise, and the volume-to-segmentable-surface helper.
#include "basin/volume.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "basin/error.hpp"

namespace basin {

Volume make_volume(std::array<int, 3> dims, std::array<double, 3> spacing, std::array<double, 3> origin) {
  uint64_t n = 1;
  for (int a = 0; a < 3; ++a) {
    if (dims[a] < 2) throw OptionError("volume dimensions must be >= 2 along every axis");
    if (!(spacing[a] > 0) || !std::isfinite(spacing[a]))
      throw OptionError("volume spacing must be a number > 0");
    if (!std::isfinite(origin[a])) throw OptionError("volume origin must be finite");
    n *= static_cast<uint64_t>(dims[a]);
    if (n > (uint64_t{1} << 31)) throw OptionError("volume has more than 2^31 samples");
  }
  Volume v;
  v.dims = dims;
  v.spacing = spacing;
  v.origin = origin;
  v.values.assign(static_cast<size_t>(n), 0.0f);
  return v;
}

namespace {

// Signed distances (negative inside) of the built-in shapes, and their bounding boxes (half extents).
double sd_sphere(double x, double y, double z, double r) {
  return std::sqrt(x * x + y * y + z * z) - r;
}

double sd_torus(double x, double y, double z, double big_r, double small_r) {
  const double q = std::sqrt(x * x + y * y) - big_r;
  return std::sqrt(q * q + z * z) - small_r;
}

double sd_box(double x, double y, double z, double hx, double hy, double hz) {
  const double qx = std::abs(x) - hx, qy = std::abs(y) - hy, qz = std::abs(z) - hz;
  const double ox = std::max(qx, 0.0), oy = std::max(qy, 0.0), oz = std::max(qz, 0.0);
  return std::sqrt(ox * ox + oy * oy + oz * oz) + std::min(std::max(qx, std::max(qy, qz)), 0.0);
}

double sd_cylinder(double x, double y, double z, double r, double half_height) {
  const double dr = std::sqrt(x * x + y * y) - r, dz = std::abs(z) - half_height;
  const double orr = std::max(dr, 0.0), oz = std::max(dz, 0.0);
  return std::sqrt(orr * orr + oz * oz) + std::min(std::max(dr, dz), 0.0);
}

struct ImplicitShape {
  std::function<double(double, double, double)> sd;
  std::array<double, 3> lo, hi;  // bounding box
};

ImplicitShape implicit_shape(const std::string& name) {
  if (name == "sphere")
    return {[](double x, double y, double z) { return sd_sphere(x, y, z, 1.0); }, {-1, -1, -1}, {1, 1, 1}};
  if (name == "torus") {
    return {[](double x, double y, double z) { return sd_torus(x, y, z, 1.0, 0.4); },
            {-1.4, -1.4, -0.4},
            {1.4, 1.4, 0.4}};
  }
  if (name == "cube") {
    return {[](double x, double y, double z) { return sd_box(x, y, z, 1, 1, 1); }, {-1, -1, -1}, {1, 1, 1}};
  }
  if (name == "cylinder") {
    return {
        [](double x, double y, double z) { return sd_cylinder(x, y, z, 1.0, 1.0); }, {-1, -1, -1}, {1, 1, 1}};
  }
  if (name == "union") {
    // min of signed distances is the union (exact outside, a lower bound of the distance inside).
    return {[](double x, double y, double z) {
              return std::min(sd_box(x, y, z, 1, 1, 1), sd_sphere(x, y, z - 1.0, 0.75));
            },
            {-1, -1, -1},
            {1, 1, 1.75}};
  }
  throw OptionError("unknown volume shape '" + name + "' (sphere, torus, cube, cylinder, union)");
}

}  // namespace

std::vector<std::string> shape_volume_names() {
  return {"sphere", "torus", "cube", "cylinder", "union"};
}

Volume make_shape_volume(const std::string& name, const ShapeVolumeOptions& o) {
  const ImplicitShape shape = implicit_shape(name);
  if (o.resolution < 8 || o.resolution > 2048) throw OptionError("volume resolution must be in 8..2048");
  if (!(o.noise >= 0) || !std::isfinite(o.noise)) throw OptionError("volume noise must be a number >= 0");
  double longest = 0;
  for (int a = 0; a < 3; ++a) longest = std::max(longest, shape.hi[a] - shape.lo[a]);
  // The margin (10% of the longest side, then 2 samples) keeps every finite-difference stencil that a surface
  // vertex uses inside the grid.
  const double margin = 0.1 * longest;
  const double h = (longest + 2 * margin) / (o.resolution - 1 - 4);
  std::array<int, 3> dims{};
  std::array<double, 3> origin{};
  for (int a = 0; a < 3; ++a) {
    const double side = shape.hi[a] - shape.lo[a] + 2 * margin;
    dims[a] = static_cast<int>(std::ceil(side / h)) + 1 + 4;
    // Centre the grid on the box, so a symmetric shape is sampled symmetrically.
    origin[a] = 0.5 * (shape.lo[a] + shape.hi[a]) - 0.5 * (dims[a] - 1) * h;
  }
  Volume v = make_volume(dims, {h, h, h}, origin);
  for (int k = 0; k < dims[2]; ++k) {
    const double z = origin[2] + k * h;
    for (int j = 0; j < dims[1]; ++j) {
      const double y = origin[1] + j * h;
      float* row = &v.values[v.index(0, j, k)];
      for (int i = 0; i < dims[0]; ++i) row[i] = static_cast<float>(-shape.sd(origin[0] + i * h, y, z));
    }
  }
  if (o.noise > 0) add_volume_noise(v, o.noise, o.seed);
  return v;
}

void add_volume_noise(Volume& v, double amplitude, uint32_t seed) {
  if (!(amplitude >= 0) || !std::isfinite(amplitude)) throw OptionError("volume noise must be a number >= 0");
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-amplitude, amplitude);
  for (float& x : v.values) x = static_cast<float>(x + u(rng));
}

Inside parse_inside(const std::string& s) {
  if (s == "above") return Inside::kAbove;
  if (s == "below") return Inside::kBelow;
  throw OptionError("unknown inside side '" + s + "' (above, below)");
}

const char* to_string(Inside s) {
  return s == Inside::kAbove ? "above" : "below";
}

VolumeSurface volume_surface(const Volume& volume, const IsosurfaceOptions& iso, double flat) {
  Isosurface s = extract_isosurface(volume, iso);
  if (s.arrays.triangles.empty()) {
    throw MeshError("the iso-value " + std::to_string(iso.iso) +
                    " crosses no grid edge: the surface is empty");
  }
  VolumeSurface out;
  VolumeCurvatureOptions co;
  co.inside = iso.inside;
  co.flat = flat;
  out.curvature = volume_curvature(volume, s.arrays.positions, co);
  out.mesh = from_arrays(s.arrays);
  out.border_vertices = s.border_vertices;
  return out;
}

}  // namespace basin
