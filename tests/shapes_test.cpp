// The shape generators: closed, manifold, outward-oriented meshes with the patches they promise.
#include <gtest/gtest.h>

#include "basin/error.hpp"
#include "basin/shapes.hpp"
#include "basin/topology.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

double signed_volume(const Mesh& m) {
  double v = 0;
  for (auto f : m.faces()) {
    auto it = m.cfv_iter(f);
    const Vec3 a = m.point(*it), b = m.point(*++it), c = m.point(*++it);
    v += OpenMesh::dot(a, OpenMesh::cross(b, c)) / 6.0;
  }
  return v;
}

int euler_characteristic(const Mesh& m) {
  return static_cast<int>(m.n_vertices()) - static_cast<int>(m.n_edges()) + static_cast<int>(m.n_faces());
}

struct Expect {
  const char* name;
  int genus;
  int patches;
  double volume;  // exact volume of the smooth shape (the mesh is within a few percent)
};

TEST(Shapes, ClosedManifoldOrientedAtAnyDensity) {
  const double pi = 3.14159265358979;
  const Expect cases[] = {{"cube", 0, 6, 8.0},
                          {"cylinder", 0, 3, 2 * pi},
                          {"sphere", 0, 6, 4.0 / 3 * pi},
                          {"torus", 1, 2, 2 * pi * pi * 1.0 * 0.16},
                          {"cad-part", 1, 11, 4.0 - pi * 0.45 * 0.45 - 4 * (2 * 0.2 * 0.2 / 2) + 4 * 0.2 * 0.2 * 0.2 / 3}};
  for (const Expect& c : cases) {
    for (int density : {2, 9, 24}) {
      for (bool irregular : {false, true}) {
        ShapeOptions o;
        o.density = density;
        o.irregular = irregular;
        o.rotate = irregular;
        o.seed = 3;
        const Shape s = make_shape(c.name, o);
        const std::string what = std::string(c.name) + " density " + std::to_string(density) +
                                 (irregular ? " irregular" : "");
        ASSERT_GT(s.mesh.n_faces(), 0u) << what;
        EXPECT_EQ(s.patch_count, c.patches) << what;
        EXPECT_EQ(s.face_patch.size(), s.mesh.n_faces()) << what;
        for (auto e : s.mesh.edges()) ASSERT_FALSE(s.mesh.is_boundary(e)) << what << ": open edge";
        for (auto v : s.mesh.vertices()) ASSERT_TRUE(s.mesh.is_manifold(v)) << what;
        EXPECT_EQ(euler_characteristic(s.mesh), 2 - 2 * c.genus) << what;
        const double vol = signed_volume(s.mesh);
        EXPECT_GT(vol, 0) << what << ": faces must point outward";
        if (density >= 9) {
          EXPECT_NEAR(vol, c.volume, 0.06 * c.volume) << what;
        }
        for (auto f : s.mesh.faces()) ASSERT_GT(face_area(s.mesh, f), 0) << what;
      }
    }
  }
}

TEST(Shapes, SparseCubeHasTwelveTriangles) {
  const Shape s = make_sparse_cube();
  EXPECT_EQ(s.mesh.n_faces(), 12u);
  EXPECT_EQ(s.mesh.n_vertices(), 8u);
}

TEST(Shapes, DeterministicBySeed) {
  ShapeOptions o;
  o.irregular = true;
  o.rotate = true;
  o.seed = 11;
  const MeshArrays a = to_arrays(make_torus(o).mesh), b = to_arrays(make_torus(o).mesh);
  EXPECT_EQ(a.positions, b.positions);
  EXPECT_EQ(a.triangles, b.triangles);
  o.seed = 12;
  EXPECT_NE(to_arrays(make_torus(o).mesh).positions, a.positions);
}

TEST(Shapes, BadOptionsThrow) {
  ShapeOptions o;
  o.density = 0;
  EXPECT_THROW(make_cube(o), Error);
  EXPECT_THROW(make_shape("teapot"), Error);
}

}  // namespace
}  // namespace basin
