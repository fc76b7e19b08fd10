#pragma once
// Generated benchmark meshes shared by the bench files: an irregular, randomly rotated shape with about the
// asked number of faces, and the same sphere textured (normals and a UV seam), built once per (shape, size).
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>

#include "basin/attributes.hpp"
#include "basin/shapes.hpp"

namespace basin::bench {

inline const Mesh& irregular_shape(const std::string& name, int64_t faces) {
  static std::map<std::pair<std::string, int64_t>, std::unique_ptr<Mesh>> cache;
  auto& slot = cache[{name, faces}];
  if (!slot) {
    // The face count grows as density^2: calibrate on a small shape, then scale.
    ShapeOptions o;
    o.density = 20;
    const double per_density2 = static_cast<double>(make_shape(name, o).mesh.n_faces()) / (20.0 * 20.0);
    o.density = std::max(2, static_cast<int>(std::lround(std::sqrt(static_cast<double>(faces) / per_density2))));
    o.irregular = true;
    o.rotate = true;
    slot = std::make_unique<Mesh>(make_shape(name, o).mesh);
  }
  return *slot;
}

struct Textured {
  Mesh mesh;
  CornerAttributes attributes;
};

// The irregular sphere with radial normals and spherical texture coordinates (u from the longitude, v from the
// latitude); faces across the meridian u = 0 take u + 1 at their corners west of it, so the meridian is a seam.
inline const Textured& textured_sphere(int64_t faces) {
  static std::map<int64_t, Textured> cache;
  auto it = cache.find(faces);
  if (it != cache.end()) return it->second;
  Textured& t = cache[faces];
  t.mesh = irregular_shape("sphere", faces);
  CornerAttributes& a = t.attributes;
  a.add_channel("NORMAL", AttributeKind::kNormal, 3);
  a.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  constexpr double kPi = 3.14159265358979323846;
  std::map<std::pair<int, int>, int32_t> wedge;  // (vertex, shifted) -> wedge
  for (auto f : t.mesh.faces()) {
    double u[3];
    Vec3 n[3];
    int k = 0;
    for (auto v : t.mesh.fv_range(f)) {
      n[k] = t.mesh.point(v).normalized();
      u[k] = std::atan2(n[k][1], n[k][0]) / (2 * kPi) + 0.5;
      ++k;
    }
    const bool wraps = std::fabs(u[0] - u[1]) > 0.5 || std::fabs(u[1] - u[2]) > 0.5 || std::fabs(u[0] - u[2]) > 0.5;
    k = 0;
    for (auto v : t.mesh.fv_range(f)) {
      const int shifted = wraps && u[k] < 0.5 ? 1 : 0;
      const auto key = std::make_pair(v.idx(), shifted);
      auto w = wedge.find(key);
      if (w == wedge.end()) {
        w = wedge.emplace(key, static_cast<int32_t>(a.wedge_count())).first;
        const double vv = std::acos(std::max(-1.0, std::min(1.0, n[k][2]))) / kPi;
        a.values.insert(a.values.end(), {static_cast<float>(n[k][0]), static_cast<float>(n[k][1]),
                                         static_cast<float>(n[k][2]), static_cast<float>(u[k] + shifted),
                                         static_cast<float>(vv)});
      }
      a.corners.push_back(w->second);
      ++k;
    }
  }
  return t;
}

}  // namespace basin::bench
