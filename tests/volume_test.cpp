// Volumes (paper 4.1): NRRD and raw input, implicit shapes, marching cubes, curvature from the volume, and
// the paper's Figs. 11-12 segmented from volumes.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <random>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "basin/volume.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

// ---- helpers
// -------------------------------------------------------------------------------------------------

// Closed, edge-manifold and consistently oriented: every directed edge occurs once and so does its reverse.
// Vertex-manifold: the triangles around each vertex form one fan (their opposite edges one cycle).
// Returns "" or the first problem found.
std::string topology_problem(const MeshArrays& m) {
  const size_t nv = m.vertex_count(), nf = m.face_count();
  std::map<std::pair<int32_t, int32_t>, int> directed;
  std::vector<std::vector<std::pair<int32_t, int32_t>>> link(nv);
  for (size_t f = 0; f < nf; ++f) {
    const int32_t* t = &m.triangles[3 * f];
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return "degenerate face " + std::to_string(f);
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t[k], b = t[(k + 1) % 3], c = t[(k + 2) % 3];
      if (++directed[{a, b}] > 1)
        return "directed edge used twice (inconsistent orientation or non-manifold)";
      link[a].push_back({b, c});
    }
  }
  for (const auto& [e, n] : directed) {
    if (!directed.count({e.second, e.first})) return "border edge: the mesh is not closed";
  }
  for (size_t v = 0; v < nv; ++v) {
    if (link[v].empty()) return "vertex " + std::to_string(v) + " is used by no face";
    std::map<int32_t, int32_t> next;
    for (auto [b, c] : link[v]) next[b] = c;
    size_t steps = 0;
    int32_t x = link[v][0].first;
    do {
      x = next.at(x);
      ++steps;
    } while (x != link[v][0].first && steps <= link[v].size());
    if (steps != link[v].size()) return "vertex " + std::to_string(v) + " is not manifold (several fans)";
  }
  return "";
}

// Volume enclosed by a closed mesh (> 0 when its normals point outwards).
double signed_volume(const MeshArrays& m) {
  double vol = 0;
  for (size_t f = 0; f < m.face_count(); ++f) {
    const double* a = &m.positions[3 * m.triangles[3 * f]];
    const double* b = &m.positions[3 * m.triangles[3 * f + 1]];
    const double* c = &m.positions[3 * m.triangles[3 * f + 2]];
    vol += a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
           a[2] * (b[0] * c[1] - b[1] * c[0]);
  }
  return vol / 6;
}

Volume shape_volume(const std::string& name, int resolution, double noise = 0, uint32_t seed = 1) {
  ShapeVolumeOptions o;
  o.resolution = resolution;
  o.noise = noise;
  o.seed = seed;
  return make_shape_volume(name, o);
}

// A random smooth field: a sum of Gaussian bumps of both signs on a small grid (many components, handles and
// ambiguous faces at iso 0).
Volume random_smooth_field(int n, uint32_t seed) {
  Volume v = make_volume({n, n + 3, n - 2}, {1.0, 0.8, 1.3}, {-2, 1, 0.5});
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  for (int b = 0; b < 40; ++b) {
    const double cx = u(rng) * n, cy = u(rng) * (n + 3), cz = u(rng) * (n - 2);
    const double s = 1.5 + 3 * u(rng), w = u(rng) < 0.5 ? -1 : 1;
    for (int k = 0; k < v.dims[2]; ++k)
      for (int j = 0; j < v.dims[1]; ++j)
        for (int i = 0; i < v.dims[0]; ++i) {
          const double d2 = (i - cx) * (i - cx) + (j - cy) * (j - cy) + (k - cz) * (k - cz);
          v.values[v.index(i, j, k)] += static_cast<float>(w * std::exp(-d2 / (2 * s * s)));
        }
  }
  return v;
}

Segmentation segment_volume(const Volume& v, const SegmentOptions& o = {}) {
  const VolumeSurface s = volume_surface(v, IsosurfaceOptions{});
  return segment_with_heights(s.mesh, s.curvature.total, o);
}

// segment_with_heights shares segment()'s path: given segment()'s own raw heights it must give the same
// result.
TEST(SegmentWithHeights, SameAsSegmentForTheMeshOwnHeights) {
  ShapeOptions so;
  so.density = 10;
  const Shape s = make_torus(so);
  const Segmentation a = segment(s.mesh);
  const Topology t = build_topology(s.mesh);
  const Segmentation b = segment_with_heights(s.mesh, raw_vertex_height(t, HeightKind::kTotal));
  EXPECT_EQ(a.vertex_height, b.vertex_height);
  EXPECT_EQ(a.face_labels, b.face_labels);
  EXPECT_EQ(a.region_count(), b.region_count());
}

TEST(SegmentWithHeights, EdgeGraphTakesTheMeanOfItsVertices) {
  const Shape s = make_sparse_cube();
  SegmentOptions o;
  o.graph = GraphKind::kEdge;
  o.smooth = 0;
  std::vector<double> h(s.mesh.n_vertices(), 1.0);
  const Segmentation seg = segment_with_heights(s.mesh, h, o);
  ASSERT_EQ(seg.graph_kind, GraphKind::kEdge);
  for (double x : seg.node_height) EXPECT_EQ(x, 1.0);  // constant in, constant (normalised to 1) out
  EXPECT_EQ(seg.region_count(), 1u);
}

TEST(SegmentWithHeights, RejectsWrongCountOrBadValues) {
  const Shape s = make_sparse_cube();
  EXPECT_THROW(segment_with_heights(s.mesh, std::vector<double>(3, 1.0)), MeshError);
  std::vector<double> h(s.mesh.n_vertices(), 1.0);
  h[2] = std::nan("");
  EXPECT_THROW(segment_with_heights(s.mesh, h), MeshError);
  h[2] = -1;
  EXPECT_THROW(segment_with_heights(s.mesh, h), MeshError);
}

// ---- marching cubes
// ----------------------------------------------------------------------------------------

TEST(MarchingCubes, CaseTableGivesClosedOrientedCubesForEverySignPattern) {
  // Each of the 256 corner patterns (and, through the decider, both resolutions of its ambiguous faces),
  // alone in a 2x2x2 grid: capped at the border, every pattern is a closed, oriented surface around its
  // solid.
  for (int pattern = 1; pattern < 256; ++pattern) {
    for (double saddle : {0.2, 3.0}) {  // small/large inside values flip the decider on ambiguous faces
      Volume v = make_volume({2, 2, 2});
      for (int c = 0; c < 8; ++c) {
        v.values[v.index(c & 1, (c >> 1) & 1, (c >> 2) & 1)] =
            static_cast<float>(((pattern >> c) & 1) ? saddle : -1.0);
      }
      const Isosurface s = extract_isosurface(v);
      ASSERT_EQ(topology_problem(s.arrays), "") << "pattern " << pattern << " saddle " << saddle;
      EXPECT_GT(signed_volume(s.arrays), 0) << "pattern " << pattern;
    }
  }
}

TEST(MarchingCubes, EveryBuiltInShapeIsClosedManifoldAndOriented) {
  for (const std::string& name : shape_volume_names()) {
    for (double noise : {0.0, 0.02}) {  // noise 0.02 is about half a voxel at this resolution
      const Volume v = shape_volume(name, 40, noise, 3);
      const Isosurface s = extract_isosurface(v);
      ASSERT_GT(s.arrays.face_count(), 100u) << name;
      EXPECT_EQ(topology_problem(s.arrays), "") << name << " noise " << noise;
      EXPECT_EQ(s.border_vertices, 0u) << name;
      BuildReport report;
      const Mesh mesh = from_arrays(s.arrays, &report);
      EXPECT_EQ(report.faces_added, s.arrays.face_count()) << name << ": OpenMesh refused faces";
      EXPECT_GT(signed_volume(s.arrays), 0) << name << ": normals must point out of the solid";
    }
  }
}

TEST(MarchingCubes, EnclosedVolumesMatchTheShapes) {
  const double pi = 3.14159265358979323846;
  const std::map<std::string, double> exact = {
      {"sphere", 4 * pi / 3}, {"cube", 8.0}, {"cylinder", 2 * pi}, {"torus", 2 * pi * pi * 1.0 * 0.4 * 0.4}};
  for (const auto& [name, vol] : exact) {
    const double got = signed_volume(extract_isosurface(shape_volume(name, 64)).arrays);
    EXPECT_NEAR(got / vol, 1.0, 0.01) << name;
    std::printf("[mc] %s at resolution 64: enclosed volume %.5f, exact %.5f\n", name.c_str(), got, vol);
  }
}

TEST(MarchingCubes, RandomSmoothFieldsAreClosedManifoldAndOriented) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const Volume v = random_smooth_field(20, seed);
    for (double iso : {0.0, 0.05, -0.1}) {
      const Isosurface s = extract_isosurface(v, {iso, Inside::kAbove});
      EXPECT_EQ(topology_problem(s.arrays), "") << "seed " << seed << " iso " << iso;
      if (s.arrays.face_count() > 0) {
        EXPECT_GT(signed_volume(s.arrays), 0) << "seed " << seed;
      }
      const Isosurface below = extract_isosurface(v, {iso, Inside::kBelow});
      EXPECT_EQ(topology_problem(below.arrays), "") << "seed " << seed << " iso " << iso << " (inside below)";
    }
  }
}

TEST(MarchingCubes, WhiteNoiseAndIntegerDataStayManifold) {
  // The worst case for ambiguity: independent random samples, half of them exactly at the iso-value.
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> u(-2, 2);
  Volume v = make_volume({14, 15, 16});
  for (float& x : v.values) x = static_cast<float>(u(rng));
  for (double iso : {0.0, 0.5, 1.0}) {
    const Isosurface s = extract_isosurface(v, {iso, Inside::kAbove});
    EXPECT_EQ(topology_problem(s.arrays), "") << "iso " << iso;
    EXPECT_GT(signed_volume(s.arrays), 0);
    BuildReport report;
    from_arrays(s.arrays, &report);
    EXPECT_EQ(report.faces_added, s.arrays.face_count());
  }
}

TEST(MarchingCubes, SolidReachingTheBorderIsCapped) {
  Volume v = make_volume({5, 6, 7}, {0.5, 0.5, 0.5});
  std::fill(v.values.begin(), v.values.end(), 1.0f);  // all inside
  const Isosurface s = extract_isosurface(v);
  EXPECT_EQ(topology_problem(s.arrays), "");
  EXPECT_EQ(s.border_vertices, s.arrays.vertex_count());
  // The cap lies half a spacing (0.25) outside the grid: a 2.5 x 3 x 3.5 box whose 12 edges (36 long in all)
  // are chamfered with legs of 0.25, the 8 corners giving back 2/3 of a 0.25 cube each.
  const double q = 0.25;
  EXPECT_NEAR(signed_volume(s.arrays), 2.5 * 3.0 * 3.5 - 36 * q * q / 2 + 8 * (2.0 / 3.0) * q * q * q, 1e-9);
}

TEST(MarchingCubes, RejectsBadInput) {
  Volume v = make_volume({4, 4, 4});
  EXPECT_THROW(extract_isosurface(v, {std::nan(""), Inside::kAbove}), OptionError);
  v.values.pop_back();
  EXPECT_THROW(extract_isosurface(v), OptionError);
  EXPECT_THROW(make_volume({1, 4, 4}), OptionError);
  EXPECT_THROW(make_volume({4, 4, 4}, {1, 0, 1}), OptionError);
  EXPECT_THROW(volume_surface(make_volume({4, 4, 4}), {}), MeshError);  // nothing crosses iso 0
}

// ---- curvature from the volume (eqs. 1-3) -----------------------------------------------------------------

struct CurvatureError {
  double mean = 0, gaussian = 0, total = 0;  // largest relative errors
};

TEST(VolumeCurvature, SphereMatchesAnalyticValuesAtResolution128) {
  // Radius 1: H = 1, K = 1, D = sqrt(2). Both inside conventions give the same signs.
  for (Inside inside : {Inside::kAbove, Inside::kBelow}) {
    Volume v = shape_volume("sphere", 128);
    if (inside == Inside::kBelow) {
      for (float& x : v.values) x = -x;
    }
    const Isosurface s = extract_isosurface(v, {0.0, inside});
    const VolumeCurvature c = volume_curvature(v, s.arrays.positions, {inside, 0.0});
    CurvatureError e;
    for (size_t p = 0; p < c.mean.size(); ++p) {
      e.mean = std::max(e.mean, std::abs(c.mean[p] - 1.0));
      e.gaussian = std::max(e.gaussian, std::abs(c.gaussian[p] - 1.0));
      e.total = std::max(e.total, std::abs(c.total[p] / std::sqrt(2.0) - 1.0));
    }
    EXPECT_EQ(c.degenerate, 0u);
    EXPECT_LT(e.mean, 0.02);
    EXPECT_LT(e.gaussian, 0.02);
    EXPECT_LT(e.total, 0.02);
    std::printf(
        "[curvature] sphere r=1 res 128 inside %s, %zu vertices: max rel. error H %.5f K %.5f D %.5f\n",
        to_string(inside), c.mean.size(), e.mean, e.gaussian, e.total);
  }
}

TEST(VolumeCurvature, SpacingAndOriginAreHandled) {
  // A sphere of radius 0.5 off the origin on an anisotropic grid: H = 2, K = 4.
  const double r = 0.5, cx = 3.0, cy = -1.0, cz = 0.25;
  const std::array<double, 3> h{0.008, 0.012, 0.006};
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) dims[a] = static_cast<int>(std::ceil(1.4 / h[a])) + 1;
  Volume v = make_volume(dims, h, {cx - 0.7, cy - 0.7, cz - 0.7});
  for (int k = 0; k < dims[2]; ++k)
    for (int j = 0; j < dims[1]; ++j)
      for (int i = 0; i < dims[0]; ++i) {
        const double x = v.origin[0] + i * h[0] - cx, y = v.origin[1] + j * h[1] - cy,
                     z = v.origin[2] + k * h[2] - cz;
        v.values[v.index(i, j, k)] = static_cast<float>(r - std::sqrt(x * x + y * y + z * z));
      }
  const Isosurface s = extract_isosurface(v);
  const VolumeCurvature c = volume_curvature(v, s.arrays.positions);
  double eh = 0, ek = 0;
  for (size_t p = 0; p < c.mean.size(); ++p) {
    eh = std::max(eh, std::abs(c.mean[p] / 2.0 - 1.0));
    ek = std::max(ek, std::abs(c.gaussian[p] / 4.0 - 1.0));
  }
  EXPECT_LT(eh, 0.02);
  EXPECT_LT(ek, 0.02);
  std::printf("[curvature] sphere r=0.5 anisotropic spacing %.3f/%.3f/%.3f: max rel. error H %.5f K %.5f\n",
              h[0], h[1], h[2], eh, ek);
}

TEST(VolumeCurvature, TorusMatchesAnalyticValuesAtResolution128) {
  // Tube radius r = 0.4 around a circle of radius R = 1. With theta the angle around the tube from the outer
  // equator, k1 = 1/r and k2 = cos(theta) / (R + r cos(theta)) (negative on the inner, hyperbolic hull).
  const double big_r = 1.0, r = 0.4;
  const Volume v = shape_volume("torus", 128);
  const Isosurface s = extract_isosurface(v);
  const VolumeCurvature c = volume_curvature(v, s.arrays.positions);
  double eh = 0, ed = 0, ek = 0, ek_rel = 0, kmin = 1e9, kmax = -1e9;
  for (size_t p = 0; p < c.mean.size(); ++p) {
    const double* x = &s.arrays.positions[3 * p];
    const double rho = std::sqrt(x[0] * x[0] + x[1] * x[1]);
    const double cos_t = (rho - big_r) / std::hypot(rho - big_r, x[2]);
    const double k1 = 1 / r, k2 = cos_t / (big_r + r * cos_t);
    const double hh = 0.5 * (k1 + k2), kk = k1 * k2, dd = std::sqrt(k1 * k1 + k2 * k2);
    eh = std::max(eh, std::abs(c.mean[p] / hh - 1));
    ed = std::max(ed, std::abs(c.total[p] / dd - 1));
    // K passes through 0 on the top and bottom circles: measure it against its largest magnitude, k1/(R - r),
    // and relatively where |cos(theta)| > 0.5.
    ek = std::max(ek, std::abs(c.gaussian[p] - kk) / (k1 / (big_r - r)));
    if (std::abs(cos_t) > 0.5) ek_rel = std::max(ek_rel, std::abs(c.gaussian[p] / kk - 1));
    kmin = std::min(kmin, c.gaussian[p]);
    kmax = std::max(kmax, c.gaussian[p]);
  }
  EXPECT_LT(eh, 0.02);
  EXPECT_LT(ed, 0.02);
  EXPECT_LT(ek, 0.02);
  EXPECT_LT(ek_rel, 0.02);
  std::printf(
      "[curvature] torus R=1 r=0.4 res 128, %zu vertices: max rel. error H %.5f D %.5f, K %.5f of max|K| "
      "(%.5f relative where |cos| > 0.5); K from %.3f to %.3f (exact %.3f to %.3f)\n",
      c.mean.size(), eh, ed, ek, ek_rel, kmin, kmax, -1 / (r * (big_r - r)), 1 / (r * (big_r + r)));
}

TEST(VolumeCurvature, FlatThresholdAndPlanes) {
  // Fig. 8: totals below the threshold become exactly 0. The cube's faces are planes: D = 0 there already.
  const Volume v = shape_volume("sphere", 32);
  const Isosurface s = extract_isosurface(v);
  const VolumeCurvature c = volume_curvature(v, s.arrays.positions, {Inside::kAbove, 1.5});  // D ~ 1.414
  for (double d : c.total) EXPECT_EQ(d, 0.0);
  const Volume cube = shape_volume("cube", 32);
  const Isosurface cs = extract_isosurface(cube);
  const VolumeCurvature cc = volume_curvature(cube, cs.arrays.positions);
  size_t flat = 0;
  for (double d : cc.total) flat += d == 0.0;
  EXPECT_GT(flat, cc.total.size() / 2) << "the cube's face interiors must have zero curvature";
  EXPECT_THROW(volume_curvature(v, s.arrays.positions, {Inside::kAbove, -1}), OptionError);
}

// ---- the paper's figures from volumes
// -----------------------------------------------------------------------

// Fig. 11 from volumes (the paper's own setting): cube 6 regions, cylinder 3, sphere 1, torus 2.
TEST(VolumeSegment, Fig11) {
  const std::vector<std::pair<std::string, size_t>> cases = {
      {"cube", 6}, {"cylinder", 3}, {"sphere", 1}, {"torus", 2}};
  for (const auto& [name, regions] : cases) {
    for (int res : {48, 80}) {
      const Segmentation seg = segment_volume(shape_volume(name, res));
      EXPECT_EQ(seg.region_count(), regions)
          << name << " resolution " << res << ": " << seg.basins.count << " basins";
    }
  }
}

// Fig. 12 from volumes: uniform noise of 2.5% and 5% of the curvature range added to the heights leaves the
// torus at 2 regions and the cube at 6; the 10% figures are printed.
TEST(VolumeSegment, Fig12Noise) {
  for (const auto& [name, regions] : std::vector<std::pair<std::string, size_t>>{{"torus", 2}, {"cube", 6}}) {
    const VolumeSurface s = volume_surface(shape_volume(name, 64), {});
    for (double noise : {0.025, 0.05}) {
      for (uint32_t seed = 1; seed <= 10; ++seed) {
        SegmentOptions o;
        o.noise = noise;
        o.noise_seed = seed;
        EXPECT_EQ(segment_with_heights(s.mesh, s.curvature.total, o).region_count(), regions)
            << name << " noise " << noise << " seed " << seed;
      }
    }
    std::vector<size_t> counts;
    for (uint32_t seed = 1; seed <= 10; ++seed) {
      SegmentOptions o;
      o.noise = 0.10;
      o.noise_seed = seed;
      counts.push_back(segment_with_heights(s.mesh, s.curvature.total, o).region_count());
    }
    std::sort(counts.begin(), counts.end());
    std::printf("[fig12-volume] %s at 10%% noise over 10 seeds: regions min %zu, median %zu, max %zu\n",
                name.c_str(), counts.front(), counts[counts.size() / 2], counts.back());
  }
}

TEST(VolumeSegment, UnionOfShapesSegments) {
  const Segmentation seg = segment_volume(shape_volume("union", 64));
  EXPECT_GE(seg.region_count(), 6u);  // the cube's 5 free faces and the dome at least
  std::printf("[union] cube + sphere at resolution 64: %zu regions\n", seg.region_count());
}

// ---- files
// --------------------------------------------------------------------------------------------------

Volume integer_test_volume() {
  Volume v = make_volume({5, 4, 3}, {0.5, 1.25, 2.0}, {-1.5, 0.25, 10.0});
  for (size_t n = 0; n < v.values.size(); ++n) v.values[n] = static_cast<float>(n % 97);
  return v;
}

void expect_same(const Volume& a, const Volume& b, const std::string& what) {
  EXPECT_EQ(a.dims, b.dims) << what;
  EXPECT_EQ(a.spacing, b.spacing) << what;
  EXPECT_EQ(a.origin, b.origin) << what;
  EXPECT_EQ(a.values, b.values) << what;
}

TEST(Nrrd, RoundTripEveryTypeEndianAndLayout) {
  test::TempDir dir;
  const Volume v = integer_test_volume();
  for (ScalarType t : {ScalarType::kUInt8, ScalarType::kInt8, ScalarType::kInt16, ScalarType::kUInt16,
                       ScalarType::kInt32, ScalarType::kUInt32, ScalarType::kFloat, ScalarType::kDouble}) {
    for (Endian e : {Endian::kLittle, Endian::kBig}) {
      for (const char* ext : {".nrrd", ".nhdr"}) {
        const std::string path =
            dir.file(std::string("v_") + to_string(t) + (e == Endian::kBig ? "_be" : "_le") + ext);
        write_nrrd(v, path, {t, e, false});
        expect_same(v, read_nrrd(path), path);
        expect_same(v, load_volume(path), path);
      }
    }
  }
  // Fractional values survive as float.
  Volume f = shape_volume("torus", 16);
  write_nrrd(f, dir.file("torus.nrrd"));
  expect_same(f, read_nrrd(dir.file("torus.nrrd")), "float torus");
}

TEST(Nrrd, ReadsHandWrittenHeaders) {
  test::TempDir dir;
  // Attached ascii data, "spacings" instead of space directions, comments and key/value lines.
  test::write_text(
      dir.file("a.nrrd"),
      "NRRD0001\n# a comment\ntype: unsigned short\ndimension: 3\nsizes: 2 2 2\nspacings: 0.5 1 2\n"
      "encoding: ascii\nnote:=ignored\n\n0 1 2 3\n4 5 6 7\n");
  const Volume a = read_nrrd(dir.file("a.nrrd"));
  EXPECT_EQ(a.dims, (std::array<int, 3>{2, 2, 2}));
  EXPECT_EQ(a.spacing, (std::array<double, 3>{0.5, 1, 2}));
  EXPECT_EQ(a.values[7], 7.0f);
  // Detached big-endian shorts behind a 3-byte preamble ("byte skip"), and "byte skip: -1".
  std::string raw = "abc";
  for (int n = 0; n < 8; ++n) raw += std::string{0, static_cast<char>(n * 10)};
  test::write_text(dir.file("d.raw"), raw);
  test::write_text(dir.file("d.nhdr"),
                   "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
                   "encoding: raw\nbyte skip: 3\ndata file: d.raw\n");
  EXPECT_EQ(read_nrrd(dir.file("d.nhdr")).values[5], 50.0f);
  test::write_text(dir.file("e.nhdr"),
                   "NRRD0004\ntype: short\ndimension: 3\nsizes: 2 2 2\nendian: big\n"
                   "encoding: raw\nbyte skip: -1\ndatafile: d.raw\n");
  EXPECT_EQ(read_nrrd(dir.file("e.nhdr")).values[7], 70.0f);
}

// Every bad file gives an IoError naming the file and saying what is wrong.
TEST(Nrrd, TruncatedOrInconsistentFilesGiveClearErrors) {
  test::TempDir dir;
  const Volume v = integer_test_volume();
  write_nrrd(v, dir.file("ok.nrrd"), {ScalarType::kInt16, Endian::kLittle, false});
  std::string bytes;
  {
    std::ifstream in(dir.file("ok.nrrd"), std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  auto expect_error = [&](const std::string& name, const std::string& text, const std::string& says) {
    test::write_text(dir.file(name), text);
    try {
      read_nrrd(dir.file(name));
      ADD_FAILURE() << name << ": no error";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << name << ": " << e.what();
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << name << ": " << e.what();
    }
  };
  expect_error("truncated.nrrd", bytes.substr(0, bytes.size() - 7), "truncated");
  const std::string head = "NRRD0004\ntype: short\ndimension: 3\n";
  expect_error("sizes.nrrd", head + "sizes: 4 4\nendian: little\nencoding: raw\n\n", "'sizes' has 2 values");
  expect_error("dim.nrrd", "NRRD0004\ntype: short\ndimension: 2\nsizes: 4 4\nencoding: raw\n\n", "dimension");
  expect_error("endian.nrrd", head + "sizes: 2 2 2\nencoding: raw\n\n" + std::string(16, '\0'), "endian");
  expect_error("gzip.nrrd", head + "sizes: 2 2 2\nendian: little\nencoding: gzip\n\n", "not supported");
  expect_error("type.nrrd", "NRRD0004\ntype: quaternion\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n",
               "unsupported sample type");
  expect_error("magic.nrrd", "PNRD0004\n", "not a NRRD file");
  expect_error("notype.nrrd", "NRRD0004\ndimension: 3\nsizes: 2 2 2\nencoding: raw\n\n", "no 'type'");
  expect_error("twice.nrrd", head + "sizes: 2 2 2\nsizes: 2 2 2\nencoding: raw\n\n", "given twice");
  expect_error("line.nrrd", head + "sizes 2 2 2\n\n", "not 'field: value'");
  expect_error("ascii.nrrd", head + "sizes: 2 2 2\nencoding: ascii\n\n1 2 3\n", "ascii data ends after 3");
  expect_error("both.nrrd",
               head +
                   "sizes: 2 2 2\nspacings: 1 1 1\nspace directions: (1,0,0) (0,1,0) (0,0,1)\n"
                   "endian: little\nencoding: raw\n\n",
               "both");
  // A detached header whose data file is missing names the data file.
  test::write_text(dir.file("lost.nhdr"),
                   head + "sizes: 2 2 2\nendian: little\nencoding: raw\ndata file: gone.raw\n");
  try {
    read_nrrd(dir.file("lost.nhdr"));
    ADD_FAILURE() << "no error for a missing data file";
  } catch (const IoError& e) {
    EXPECT_EQ(e.kind(), IoError::Kind::kNotFound);
    EXPECT_NE(e.path().find("gone.raw"), std::string::npos) << e.what();
  }
  EXPECT_THROW(read_nrrd(dir.file("absent.nrrd")), IoError);
  EXPECT_THROW(load_volume(dir.file("x.vtk")), IoError);
}

TEST(RawVolume, ReadsTheGivenLayoutAndRejectsAWrongSize) {
  test::TempDir dir;
  std::string bytes = "HDR!";
  for (int n = 0; n < 24; ++n)
    bytes += std::string{static_cast<char>(0), static_cast<char>(n)};  // big endian
  test::write_text(dir.file("v.raw"), bytes);
  RawLayout layout;
  layout.dims = {2, 3, 4};
  layout.spacing = {1, 2, 3};
  layout.type = ScalarType::kUInt16;
  layout.endian = Endian::kBig;
  layout.header_bytes = 4;
  const Volume v = read_raw(dir.file("v.raw"), layout);
  EXPECT_EQ(v.at(1, 2, 3), 23.0f);
  EXPECT_EQ(v.spacing[2], 3.0);
  layout.dims = {2, 3, 5};
  try {
    read_raw(dir.file("v.raw"), layout);
    ADD_FAILURE() << "no error for a wrong size";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("52 bytes"), std::string::npos) << e.what();
  }
}

TEST(ShapeVolume, OptionsAndNames) {
  EXPECT_THROW(make_shape_volume("teapot"), OptionError);
  ShapeVolumeOptions o;
  o.resolution = 4;
  EXPECT_THROW(make_shape_volume("sphere", o), OptionError);
  o.resolution = 50;
  const Volume v = make_shape_volume("sphere", o);
  EXPECT_EQ(*std::max_element(v.dims.begin(), v.dims.end()), 50);
  EXPECT_NEAR(v.values[v.index(v.dims[0] / 2, v.dims[1] / 2, v.dims[2] / 2)], 1.0, 0.05);  // depth at centre
  o.noise = 0.1;
  const Volume n1 = make_shape_volume("sphere", o), n2 = make_shape_volume("sphere", o);
  EXPECT_EQ(n1.values, n2.values);  // deterministic from the seed
  EXPECT_NE(n1.values, v.values);
  EXPECT_EQ(parse_inside("below"), Inside::kBelow);
  EXPECT_THROW(parse_inside("left"), OptionError);
}

// ---- the CLI
// ------------------------------------------------------------------------------------------------

int basin_cli(const std::string& args) {
  const int status =
      std::system((std::string(BASIN_CLI) + " " + args + " >/dev/null 2>&1 </dev/null").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

size_t label_count(const std::string& path) {
  std::vector<int32_t> labels;
  for (int x : read_labels(path)) labels.push_back(x);
  return test::distinct(labels);
}

TEST(VolumeCli, SegmentsShapesNrrdAndRawVolumes) {
  test::TempDir d;
  EXPECT_EQ(basin_cli("segment --shape cube --resolution 40 " + d.file("cube.ply") + " --face-labels " +
                      d.file("cube.txt")),
            0);
  EXPECT_EQ(label_count(d.file("cube.txt")), 6u);

  const Volume torus = shape_volume("torus", 48);
  write_nrrd(torus, d.file("torus.nhdr"), {ScalarType::kFloat, Endian::kBig, false});
  EXPECT_EQ(basin_cli("segment --volume " + d.file("torus.nhdr") + " --iso 0 " + d.file("t.ply") +
                      " --face-labels " + d.file("t.txt")),
            0);
  EXPECT_EQ(label_count(d.file("t.txt")), 2u);

  // The same samples as a raw dump (the .nhdr's data file), with the layout on the command line; negated, so
  // the solid is below the iso-value.
  Volume negated = torus;
  for (float& x : negated.values) x = -x;
  write_nrrd(negated, d.file("neg.nhdr"), {ScalarType::kFloat, Endian::kLittle, true});
  char layout[200];
  std::snprintf(layout, sizeof layout,
                " --raw-dims %d %d %d --raw-type float --raw-spacing %.17g %.17g %.17g", torus.dims[0],
                torus.dims[1], torus.dims[2], torus.spacing[0], torus.spacing[1], torus.spacing[2]);
  EXPECT_EQ(basin_cli("segment --volume " + d.file("neg.raw") + layout + " --inside below " +
                      d.file("r.ply") + " --face-labels " + d.file("r.txt")),
            0);
  EXPECT_EQ(label_count(d.file("r.txt")), 2u);

  EXPECT_EQ(basin_cli("segment --shape torus " + d.file("a.ply") + " " + d.file("b.ply")),
            2);  // IN and a volume
  EXPECT_EQ(basin_cli("segment --shape teapot " + d.file("a.ply")), 2);
  EXPECT_EQ(basin_cli("segment --volume " + d.file("missing.nrrd") + " " + d.file("a.ply")), 1);
  EXPECT_EQ(basin_cli("segment --volume " + d.file("neg.raw") + " --raw-dims 3 3 3 " + d.file("a.ply")), 1);
  EXPECT_EQ(basin_cli("segment --volume " + d.file("torus.nhdr") + " " + d.file("torus.nhdr")),
            2);  // overwrite
}

TEST(VolumeCli, DecimatesAVolumeKeepingItsRegions) {
  test::TempDir d;
  EXPECT_EQ(basin_cli("decimate --shape cube --resolution 40 " + d.file("cube.ply") +
                      " --ratio 0.1 --preserve-boundaries --write-labels " + d.file("cube.txt")),
            0);
  EXPECT_EQ(label_count(d.file("cube.txt")), 6u);
  EXPECT_EQ(basin_cli("decimate --shape cube " + d.file("a.ply") + " " + d.file("b.ply")), 2);
}

}  // namespace
}  // namespace basin
