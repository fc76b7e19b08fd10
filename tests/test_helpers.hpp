#pragma once
// Helpers shared by the test files: where the shared real meshes are, and small builders.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <algorithm>
#include <vector>
#include <string>

#include "basin/graph.hpp"
#include "basin/mesh.hpp"
#include "basin/shapes.hpp"
#include <random>

namespace basin::test {

/// Path of a mesh in ../shared/meshes, or "" (and the test is skipped with a message) when it is absent.
inline std::string shared_mesh(const std::string& name) {
  const std::string path = std::string(BASIN_SHARED_MESHES) + "/" + name;
  if (!std::filesystem::exists(path)) return "";
  return path;
}

#define BASIN_REQUIRE_SHARED_MESH(var, name)                                            \
  const std::string var = ::basin::test::shared_mesh(name);                             \
  if (var.empty()) GTEST_SKIP() << "shared mesh " << (name) << " not found under "      \
                                << BASIN_SHARED_MESHES << " (../shared is absent); skipped"

/// A fresh temporary directory, removed at scope exit.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    path = std::filesystem::temp_directory_path() /
           ("basin-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::string file(const std::string& name) const { return (path / name).string(); }
  static int& counter() {
    static int c = 0;
    return c;
  }
};

inline void write_text(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// The text of each warning `basin` printed in `err` (each line "basin: FILE: warning: TEXT"), in order.
inline std::vector<std::string> warnings_printed(const std::string& err) {
  std::vector<std::string> w;
  const std::string mark = ": warning: ";
  size_t line = 0;
  while (line < err.size()) {
    const size_t end = std::min(err.find('\n', line), err.size());
    const size_t at = err.find(mark, line);
    if (at < end) w.push_back(err.substr(at + mark.size(), end - at - mark.size()));
    line = end + 1;
  }
  return w;
}

inline std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

/// The faces of a mesh as vertex-index triples, in face order (each from its face's first halfedge).
inline std::vector<std::array<int, 3>> faces_of(const Mesh& m) {
  std::vector<std::array<int, 3>> out;
  for (auto f : m.faces()) {
    std::array<int, 3> t{};
    int k = 0;
    for (auto v : m.fv_range(f)) t[k++] = v.idx();
    out.push_back(t);
  }
  return out;
}

/// Number of distinct values in a labelling.
inline size_t distinct(const std::vector<int32_t>& labels) {
  std::vector<int32_t> v(labels);
  std::sort(v.begin(), v.end());
  return static_cast<size_t>(std::unique(v.begin(), v.end()) - v.begin());
}

/// Shape options for an irregular, randomly rotated tessellation (the figures' test condition).
inline ShapeOptions irregular(int density, uint32_t seed) {
  ShapeOptions o;
  o.density = density;
  o.irregular = true;
  o.rotate = true;
  o.seed = seed;
  return o;
}

/// The path 0 - 1 - ... - n-1.
inline Graph path_graph(int n) {
  std::vector<std::pair<int32_t, int32_t>> e;
  for (int i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  return graph_from_edges(n, e);
}

/// A connected random graph like a mesh's vertex graph: a path plus `chords` random extra edges.
inline Graph random_graph(int n, int chords, std::mt19937& rng) {
  std::vector<std::pair<int32_t, int32_t>> e;
  for (int i = 0; i + 1 < n; ++i) e.emplace_back(i, i + 1);
  for (int k = 0; k < chords; ++k) e.emplace_back(rng() % n, rng() % n);
  return graph_from_edges(n, e);
}

// A flat sheet with `tiles` separate squares (two faces each, which no collapse can reduce) lying a thousandth
// above it, and one more square standing a half above it, on its own.
inline Mesh tiled_sheet(int tiles) {
  MeshArrays a;
  const int n = 20;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) a.positions.insert(a.positions.end(), {i / double(n), j / double(n), 0.0});
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int32_t v = j * (n + 1) + i;
      a.triangles.insert(a.triangles.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
    }
  }
  auto square = [&a](double x, double y, double z) {
    const int32_t v = static_cast<int32_t>(a.positions.size() / 3);
    const double s = 0.05;
    a.positions.insert(a.positions.end(), {x, y, z, x + s, y, z, x + s, y + s, z, x, y + s, z});
    a.triangles.insert(a.triangles.end(), {v, v + 1, v + 2, v, v + 2, v + 3});
  };
  for (int t = 0; t < tiles; ++t) square(0.1 + 0.1 * (t % 8), 0.1 + 0.1 * (t / 8), 0.001);
  square(0.45, 0.45, 0.5);
  return from_arrays(a);
}

}  // namespace basin::test
