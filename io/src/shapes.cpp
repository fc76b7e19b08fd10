#include "basin/shapes.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <functional>
#include <random>

#include "basin/error.hpp"
#include "basin/io.hpp"

namespace basin {

namespace {

constexpr double kPi = 3.14159265358979323846;

// Accumulates grid patches into flat arrays; shared borders are welded at the end. Each patch is a map from
// (u, v) in [0,1]^2 to the surface, sampled on an nu x nv grid. With irregular sampling the interior grid points
// move by a random offset in parameter space (so they stay on the patch's surface and its creases stay
// straight) and each quad takes a random diagonal.
class PatchBuilder {
 public:
  explicit PatchBuilder(const ShapeOptions& o) : opt_(o), rng_(o.seed) {}

  // `flip` reverses the winding so that the face normal (d/du x d/dv by default) points outward.
  void add(int nu, int nv, const std::function<Vec3(double, double)>& f, bool flip, int patch) {
    std::uniform_real_distribution<double> jit(-opt_.jitter, opt_.jitter);
    std::uniform_int_distribution<int> coin(0, 1);
    const int base = static_cast<int>(arrays_.vertex_count());
    for (int j = 0; j <= nv; ++j) {
      for (int i = 0; i <= nu; ++i) {
        double u = static_cast<double>(i) / nu, v = static_cast<double>(j) / nv;
        if (opt_.irregular && i > 0 && i < nu && j > 0 && j < nv) {
          u += jit(rng_) / nu;
          v += jit(rng_) / nv;
        }
        const Vec3 p = f(u, v);
        arrays_.positions.insert(arrays_.positions.end(), {p[0], p[1], p[2]});
      }
    }
    auto id = [&](int i, int j) { return base + j * (nu + 1) + i; };
    for (int j = 0; j < nv; ++j) {
      for (int i = 0; i < nu; ++i) {
        const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
        const bool other = opt_.irregular ? coin(rng_) == 1 : ((i + j) % 2 == 1);
        int t[2][3];
        if (other) {
          t[0][0] = a, t[0][1] = b, t[0][2] = d;
          t[1][0] = b, t[1][1] = c, t[1][2] = d;
        } else {
          t[0][0] = a, t[0][1] = b, t[0][2] = c;
          t[1][0] = a, t[1][1] = c, t[1][2] = d;
        }
        for (auto& tri : t) {
          if (flip) std::swap(tri[1], tri[2]);
          arrays_.triangles.insert(arrays_.triangles.end(), {tri[0], tri[1], tri[2]});
          patch_.push_back(patch);
        }
      }
    }
    patch_count_ = std::max(patch_count_, patch + 1);
  }

  Shape finish(double scale) {
    // Borders of neighbouring patches were sampled at the same parameters; weld them (and the seams of periodic
    // patches) at a tolerance far below the grid spacing.
    // weld_vertices drops only faces that collapse, which grids never produce, so patch ids stay aligned.
    weld_vertices(arrays_, 1e-9 * scale);
    if (opt_.rotate) {
      std::mt19937 r(opt_.seed * 2654435761u + 12345u);
      std::normal_distribution<double> g;
      Eigen::Quaterniond q(g(r), g(r), g(r), g(r));
      q.normalize();
      const Eigen::Matrix3d m = q.toRotationMatrix();
      for (size_t i = 0; i < arrays_.vertex_count(); ++i) {
        Eigen::Vector3d p(arrays_.positions[3 * i], arrays_.positions[3 * i + 1], arrays_.positions[3 * i + 2]);
        p = m * p;
        for (int k = 0; k < 3; ++k) arrays_.positions[3 * i + k] = p[k];
      }
    }
    Shape s;
    s.mesh = from_arrays(arrays_);
    s.face_patch = std::move(patch_);
    s.patch_count = patch_count_;
    return s;
  }

 private:
  ShapeOptions opt_;
  std::mt19937 rng_;
  MeshArrays arrays_;
  std::vector<int> patch_;
  int patch_count_ = 0;
};

void check(const ShapeOptions& o) {
  if (o.density < 1 || o.density > 4096) throw OptionError("shape density must be in 1..4096");
  if (!(o.jitter >= 0 && o.jitter <= 0.45)) throw OptionError("shape jitter must be in 0..0.45");
}

// Point on the perimeter of the square [-1,1]^2 at parameter t in [0,1], counter-clockwise from (1,-1).
// Each side takes a quarter of t, so grid samples at multiples of 1/(4n) hit the corners exactly.
void square_perimeter(double t, double& x, double& y) {
  t = t - std::floor(t);
  const double s = 4.0 * t;
  const int side = std::min(3, static_cast<int>(s));
  const double w = 2.0 * (s - side) - 1.0;  // -1..1 along the side
  switch (side) {
    case 0: x = 1, y = w; break;
    case 1: x = -w, y = 1; break;
    case 2: x = -1, y = -w; break;
    default: x = w, y = -1; break;
  }
}

// Maps the square [-1,1]^2 onto the unit disk (elliptical grid mapping): smooth inside, no singular centre.
void square_to_disk(double x, double y, double& dx, double& dy) {
  dx = x * std::sqrt(std::max(0.0, 1.0 - 0.5 * y * y));
  dy = y * std::sqrt(std::max(0.0, 1.0 - 0.5 * x * x));
}

}  // namespace

Shape make_cube(const ShapeOptions& o) {
  check(o);
  PatchBuilder b(o);
  const int n = o.density;
  int patch = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {+1, -1}) {
      const int a = axis, bb = (axis + 1) % 3, c = (axis + 2) % 3;
      b.add(n, n,
            [=](double u, double v) {
              Vec3 p(0, 0, 0);
              p[a] = sign;
              p[bb] = 2 * u - 1;
              p[c] = 2 * v - 1;
              return p;
            },
            sign < 0, patch++);
    }
  }
  return b.finish(2.0);
}

Shape make_sparse_cube() {
  ShapeOptions o;
  o.density = 1;
  return make_cube(o);
}

Shape make_sphere(const ShapeOptions& o) {
  check(o);
  PatchBuilder b(o);
  const int n = o.density;
  int patch = 0;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {+1, -1}) {
      const int a = axis, bb = (axis + 1) % 3, c = (axis + 2) % 3;
      b.add(n, n,
            [=](double u, double v) {
              // Equal-angle cube map: uniform angles along each side keep triangle sizes within ~1.4x.
              Vec3 p(0, 0, 0);
              p[a] = sign;
              p[bb] = std::tan(kPi / 4 * (2 * u - 1));
              p[c] = std::tan(kPi / 4 * (2 * v - 1));
              return p.normalized();
            },
            sign < 0, patch++);
    }
  }
  return b.finish(2.0);
}

Shape make_cylinder(const ShapeOptions& o) {
  check(o);
  PatchBuilder b(o);
  const int n = o.density;
  // Side: the cap's border is the image of the square's perimeter, so the side uses the same parameter.
  auto rim = [](double t, double& x, double& y) {
    double sx, sy;
    square_perimeter(t, sx, sy);
    square_to_disk(sx, sy, x, y);
  };
  // The caps are 2n x 2n grids, so their rims have 8n samples; the side matches them.
  const int rows = std::max(1, static_cast<int>(std::lround(8 * n * 2.0 / (2 * kPi))));
  b.add(8 * n, rows,
        [=](double u, double v) {
          double x, y;
          rim(u, x, y);
          return Vec3(x, y, -1 + 2 * v);
        },
        false, 0);
  for (int top : {1, 0}) {
    b.add(2 * n, 2 * n,
          [=](double u, double v) {
            double x, y;
            square_to_disk(2 * u - 1, 2 * v - 1, x, y);
            return Vec3(x, y, top ? 1.0 : -1.0);
          },
          !top, top ? 1 : 2);
  }
  return b.finish(2.0);
}

Shape make_torus(const ShapeOptions& o) {
  check(o);
  PatchBuilder b(o);
  const int n = o.density;
  const double R = 1.0, r = 0.4;
  // Two patches: v in [0, 1/2] is the upper half of the tube, [1/2, 1] the lower.
  for (int half = 0; half < 2; ++half) {
    // Rows along the tube sized so that cells are about square near the tube's top.
    const int rows = std::max(2, static_cast<int>(std::lround(2.0 * n * r / R)));
    b.add(4 * n, rows,
          [=](double u, double v) {
            const double phi = 2 * kPi * u, th = kPi * (half + v);
            return Vec3((R + r * std::cos(th)) * std::cos(phi), (R + r * std::cos(th)) * std::sin(phi),
                        r * std::sin(th));
          },
          false, half);
  }
  return b.finish(2.0 * (R + r));
}

Shape make_cad_part(const ShapeOptions& o) {
  check(o);
  PatchBuilder b(o);
  const int n = o.density;          // cells per side of the square outline
  const double H = 1.0, rh = 0.45, c = 0.2;
  const int around = 4 * n;
  const int rings = std::max(1, n / 2);
  const int wall_rows = std::max(1, static_cast<int>(std::lround(n * (H - c) / 2.0)));
  const int hole_rows = std::max(1, static_cast<int>(std::lround(n * H / 2.0 * 1.5)));
  const int chamfer_rows = std::max(1, static_cast<int>(std::lround(n * c / 2.0 * 1.5)));
  auto circle = [=](double t, double& x, double& y) {
    // t = 0 points at the square's (1,-1) corner, where square_perimeter starts, and both run counter-clockwise.
    const double a = 2 * kPi * t - kPi / 4;
    x = rh * std::cos(a);
    y = rh * std::sin(a);
  };
  auto square = [](double t, double half, double& x, double& y) {
    square_perimeter(t, x, y);
    x *= half;
    y *= half;
  };
  // Top annulus (z = H) from the hole's rim out to the chamfer's inner square.
  b.add(around, rings,
        [=](double u, double v) {
          double cx, cy, sx, sy;
          circle(u, cx, cy);
          square(u, 1 - c, sx, sy);
          return Vec3(cx + v * (sx - cx), cy + v * (sy - cy), H);
        },
        true, 0);
  // Chamfer band, from the inner square at z = H down to the outer square at z = H - c; four planar sides.
  for (int side = 0; side < 4; ++side) {
    b.add(n, chamfer_rows,
          [=](double u, double v) {
            const double t = (side + u) / 4.0;
            double ix, iy, ox, oy;
            square(t, 1 - c, ix, iy);
            square(t, 1, ox, oy);
            return Vec3(ix + v * (ox - ix), iy + v * (oy - iy), H - v * c);
          },
          true, 1 + side);
  }
  // Side walls, from z = H - c down to 0.
  for (int side = 0; side < 4; ++side) {
    b.add(n, wall_rows,
          [=](double u, double v) {
            double x, y;
            square((side + u) / 4.0, 1, x, y);
            return Vec3(x, y, (H - c) * (1 - v));
          },
          true, 5 + side);
  }
  // Bottom annulus (z = 0).
  b.add(around, rings,
        [=](double u, double v) {
          double cx, cy, sx, sy;
          circle(u, cx, cy);
          square(u, 1, sx, sy);
          return Vec3(cx + v * (sx - cx), cy + v * (sy - cy), 0.0);
        },
        false, 9);
  // Hole wall, facing the axis.
  b.add(around, hole_rows,
        [=](double u, double v) {
          double x, y;
          circle(u, x, y);
          return Vec3(x, y, H * v);
        },
        true, 10);
  return b.finish(3.0);
}

std::vector<std::string> shape_names() { return {"cube", "sparse-cube", "cylinder", "sphere", "torus", "cad-part"}; }

Shape make_shape(const std::string& name, const ShapeOptions& o) {
  if (name == "cube") return make_cube(o);
  if (name == "sparse-cube") return make_sparse_cube();
  if (name == "cylinder") return make_cylinder(o);
  if (name == "sphere") return make_sphere(o);
  if (name == "torus") return make_torus(o);
  if (name == "cad-part" || name == "cad") return make_cad_part(o);
  throw OptionError("unknown shape '" + name + "' (known: cube, sparse-cube, cylinder, sphere, torus, cad-part)");
}

}  // namespace basin
