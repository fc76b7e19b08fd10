#pragma once
// Generated benchmark meshes shared by the bench files: an irregular, randomly rotated shape with about the
// asked number of faces, built once per (shape, size).
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>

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

}  // namespace basin::bench
