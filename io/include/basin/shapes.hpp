#pragma once
// Shape generators for tests, benchmarks and the built-in default input. Every shape is closed, manifold,
// consistently oriented (outward normals) and comes with the id of the smooth patch each face was made on
// (the cube's six sides, the cylinder's side and caps, ...), which is the ground truth a crease-aware
// segmentation should find.
#include <cstdint>
#include <string>
#include <vector>

#include "basin/mesh.hpp"

namespace basin {

struct ShapeOptions {
  int density = 16;         ///< grid cells along one side of the shape's unit (cube edge, circle quarter); >= 1
  bool irregular = false;   ///< jitter grid points inside each patch and pick quad diagonals at random
  /// With `irregular`: largest displacement, as a fraction of a grid cell (0..0.45). Above about 0.3 some
  /// triangles on curved patches come out nearly degenerate, with normals that are noise.
  double jitter = 0.25;
  bool rotate = false;      ///< apply a random rotation (from `seed`) about the origin
  uint32_t seed = 1;        ///< seed of every random choice; the same options give the same mesh
};

struct Shape {
  Mesh mesh;
  std::vector<int> face_patch;  ///< per face: the smooth patch it lies on (0..patch_count-1)
  int patch_count = 0;
};

/// Cube [-1,1]^3, `density` cells per edge on each side; 6 patches.
Shape make_cube(const ShapeOptions& options = {});
/// The 12-triangle cube (8 vertices): the sparse mesh of the paper's 4.3; 6 patches.
Shape make_sparse_cube();
/// Cylinder of radius 1 and height 2 with flat caps; 3 patches (side, top, bottom).
Shape make_cylinder(const ShapeOptions& options = {});
/// Unit sphere made from a cube (6 patches whose borders lie on great circles, no poles).
Shape make_sphere(const ShapeOptions& options = {});
/// Torus with tube centre radius 1 and tube radius 0.4; patch 0 the upper half, 1 the lower half (the two
/// basins of total curvature, separated at the outer and inner equators).
Shape make_torus(const ShapeOptions& options = {});
/// CAD-like part: a 2 x 2 x 1 block with a vertical hole of radius 0.45 drilled through it and a 0.2 chamfer
/// around its top edge (genus 1); 11 patches: top, 4 chamfer faces, 4 side walls, bottom, hole wall.
Shape make_cad_part(const ShapeOptions& options = {});

/// Names accepted by make_shape: cube, sparse-cube, cylinder, sphere, torus, cad-part.
std::vector<std::string> shape_names();
/// Builds a shape by name; throws OptionError for an unknown name or a density < 1.
Shape make_shape(const std::string& name, const ShapeOptions& options = {});

}  // namespace basin
