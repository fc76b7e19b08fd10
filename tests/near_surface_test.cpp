// The decimator's surface distance grid (libdecimate/src/near_surface.hpp) against the metrics' exact
// closest-point hierarchy: the same answer for every point, at the grid's own cell width and at the larger
// distances a run relaxes to (which rebuild it coarser).
#include <gtest/gtest.h>

#include <random>

#include "../libdecimate/src/near_surface.hpp"
#include "basin/detail/bvh.hpp"
#include "basin/mesh.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

void expect_agrees(const Mesh& mesh, uint32_t seed) {
  const MeshArrays a = to_arrays(mesh);
  std::vector<Vec3> pos(a.positions.size() / 3);
  for (size_t v = 0; v < pos.size(); ++v) {
    pos[v] = Vec3(a.positions[3 * v], a.positions[3 * v + 1], a.positions[3 * v + 2]);
  }
  detail::NearSurface near(pos, a.triangles);
  const detail::TriangleBvh bvh(mesh);
  const double diagonal = bbox_diagonal(mesh);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.6, 1.6);
  size_t inside = 0, total = 0;
  for (const double limit : {0.01, 0.02, 0.04, 0.16, 0.64}) {
    const double d = limit * diagonal;
    for (int i = 0; i < 3000; ++i) {
      // Points near the surface (a vertex moved by up to twice the distance) and anywhere in the box.
      Vec3 p;
      if (i % 2 == 0) {
        const Vec3& v = pos[rng() % pos.size()];
        std::uniform_real_distribution<double> off(-2 * d, 2 * d);
        p = v + Vec3(off(rng), off(rng), off(rng));
      } else {
        p = Vec3(u(rng), u(rng), u(rng));
      }
      const bool expect = bvh.closest(p).distance < d;
      ASSERT_EQ(near.within(p, d), expect) << "limit " << limit << " point " << p;
      inside += expect;
      ++total;
    }
  }
  // Both answers occur often enough for the comparison to mean something.
  EXPECT_GT(inside, total / 10);
  EXPECT_LT(inside, total - total / 10);
}

TEST(NearSurface, AgreesWithTheClosestPointHierarchy) {
  expect_agrees(make_torus(test::irregular(12, 5)).mesh, 1);
  expect_agrees(make_cad_part().mesh, 2);
  // Large faces, many cells each: the 12-triangle cube.
  expect_agrees(make_sparse_cube().mesh, 3);
}

}  // namespace
}  // namespace basin
