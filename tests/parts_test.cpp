// Part segmentation (`parts` mode): concavity heights, their orientation, and the automatic region count, on
// generated shapes whose parts are known and on the shared real meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <filesystem>
#include <fstream>
#include <random>

#include "basin/curvature.hpp"
#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/parts.hpp"
#include "basin/score.hpp"
#include "basin/shapes.hpp"
#include "basin/volume.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using Sdf = std::function<double(const Vec3&)>;

double capsule(const Vec3& p, const Vec3& a, const Vec3& b, double radius) {
  const Vec3 ab = b - a;
  const double t = std::clamp(OpenMesh::dot(p - a, ab) / ab.sqrnorm(), 0.0, 1.0);
  return (p - (a + ab * t)).norm() - radius;
}

double sphere(const Vec3& p, const Vec3& c, double radius) { return (p - c).norm() - radius; }

// Polynomial smooth minimum: a fillet of width about k where two distance fields meet.
double smooth_min(double a, double b, double k) {
  const double h = std::clamp(0.5 + 0.5 * (b - a) / k, 0.0, 1.0);
  return b + (a - b) * h - k * h * (1 - h);
}

// Two unit spheres at x = +-2 joined by a bar of radius 0.4, with concave fillets where they meet (the bar
// leaves each sphere at |x| = 2 - sqrt(1 - 0.4^2) = 1.08).
double dumbbell(const Vec3& p) {
  const double bar = capsule(p, Vec3(-2, 0, 0), Vec3(2, 0, 0), 0.4);
  return smooth_min(std::min(sphere(p, Vec3(-2, 0, 0), 1), sphere(p, Vec3(2, 0, 0), 1)), bar, 0.3);
}

// A T: a post of radius 0.6 along z (top at z = 0) and an arm of radius 0.35 through its top along x, filleted.
// The arms leave the post at |x| = sqrt(0.6^2 - 0.35^2) = 0.49: parts left arm, right arm, post.
double tee(const Vec3& p) {
  const double post = capsule(p, Vec3(0, 0, -3), Vec3(0, 0, 0), 0.6);
  const double arm = capsule(p, Vec3(-2.4, 0, 0), Vec3(2.4, 0, 0), 0.35);
  return smooth_min(post, arm, 0.25);
}

struct Made {
  Mesh mesh;
  std::array<double, 9> rotation;  // row-major: mesh position = R * shape position
  Vec3 shape_position(const Vec3& q) const {  // R^T q
    return Vec3(rotation[0] * q[0] + rotation[3] * q[1] + rotation[6] * q[2],
                rotation[1] * q[0] + rotation[4] * q[1] + rotation[7] * q[2],
                rotation[2] * q[0] + rotation[5] * q[1] + rotation[8] * q[2]);
  }
};

std::array<double, 9> random_rotation(uint32_t seed) {
  if (seed == 0) return {1, 0, 0, 0, 1, 0, 0, 0, 1};
  std::mt19937 rng(seed);
  std::normal_distribution<double> g;
  double q[4], n = 0;
  for (double& x : q) x = g(rng), n += x * x;
  n = std::sqrt(n);
  for (double& x : q) x /= n;
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {1 - 2 * (y * y + z * z), 2 * (x * y - w * z),     2 * (x * z + w * y),
          2 * (x * y + w * z),     1 - 2 * (x * x + z * z), 2 * (y * z - w * x),
          2 * (x * z - w * y),     2 * (y * z + w * x),     1 - 2 * (x * x + y * y)};
}

// Samples the shape's negated distance (rotated by `seed`'s rotation, the grid shifted by a random fraction of
// a cell, so every seed gives another tessellation) and extracts the closed isosurface. `invert` reverses
// every face (normals pointing in).
Made make_implicit(const Sdf& sdf, double extent, double spacing, uint32_t seed, bool invert) {
  Made m;
  m.rotation = random_rotation(seed);
  std::mt19937 rng(seed + 100);
  std::uniform_real_distribution<double> shift(0, spacing);
  const int n = static_cast<int>(std::ceil(2 * extent / spacing)) + 3;
  const double o = -extent - spacing;
  Volume v = make_volume({n, n, n}, {spacing, spacing, spacing}, {o + shift(rng), o + shift(rng), o + shift(rng)});
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const Vec3 q(v.origin[0] + i * spacing, v.origin[1] + j * spacing, v.origin[2] + k * spacing);
        const double d = sdf(m.shape_position(q));
        v.values[v.index(i, j, k)] = static_cast<float>(-d);
      }
  MeshArrays a = extract_isosurface(v).arrays;
  if (invert) {
    for (size_t f = 0; f < a.triangles.size(); f += 3) std::swap(a.triangles[f + 1], a.triangles[f + 2]);
  }
  m.mesh = from_arrays(a);
  return m;
}

// Per face: the centroid in the shape's own frame.
std::vector<Vec3> shape_centroids(const Made& m) {
  std::vector<Vec3> c;
  for (auto f : m.mesh.faces()) {
    Vec3 s(0, 0, 0);
    for (auto v : m.mesh.fv_range(f)) s += m.mesh.point(v);
    c.push_back(m.shape_position(s / 3.0));
  }
  return c;
}

// The known part of a face from its centroid (-1: on a fillet, no claim), for the dumbbell and the T.
int dumbbell_part(const Vec3& c) {
  if (c[0] < -1.4) return 0;
  if (c[0] > 1.4) return 2;
  return std::abs(c[0]) < 0.7 ? 1 : -1;
}
int tee_part(const Vec3& c) {
  if (c[0] < -1.0 && c[2] > -0.6) return 0;
  if (c[0] > 1.0 && c[2] > -0.6) return 2;
  return c[2] < -0.9 ? 1 : -1;
}

struct PartStats {
  size_t regions = 0;
  double agreement = 1;     // fraction of claimed faces whose region is their part's majority region
  double boundary_out = 0;  // fraction of boundary edges whose midpoint lies outside the fillet band
};

// Segments in parts mode with the automatic count and compares with the known parts.
PartStats check_parts(const Made& m, const std::function<int(const Vec3&)>& part,
                      const std::function<bool(const Vec3&)>& on_fillet) {
  const Segmentation seg = segment_parts(m.mesh);
  PartStats st;
  st.regions = seg.region_count();
  const std::vector<Vec3> c = shape_centroids(m);
  std::vector<std::vector<int>> votes(3, std::vector<int>(seg.region_count(), 0));
  for (size_t f = 0; f < c.size(); ++f) {
    const int p = part(c[f]);
    if (p >= 0) ++votes[p][seg.face_labels[f]];
  }
  int agree = 0, claimed = 0;
  for (const auto& v : votes) {
    agree += *std::max_element(v.begin(), v.end());
    for (int x : v) claimed += x;
  }
  st.agreement = claimed ? double(agree) / claimed : 0;
  const Topology& t = *seg.topology;
  int boundary = 0, out = 0;
  for (int32_t e = 0; e < t.edge_count; ++e) {
    const int32_t f0 = t.edge_face[2 * e], f1 = t.edge_face[2 * e + 1];
    if (f0 < 0 || f1 < 0 || seg.face_labels[f0] == seg.face_labels[f1]) continue;
    ++boundary;
    const Vec3 mid = (t.position[t.edge_vertex[2 * e]] + t.position[t.edge_vertex[2 * e + 1]]) * 0.5;
    out += !on_fillet(m.shape_position(mid));
  }
  st.boundary_out = boundary ? double(out) / boundary : 1;
  return st;
}

bool dumbbell_fillet(const Vec3& p) { return std::abs(p[0]) > 0.7 && std::abs(p[0]) < 1.4; }
bool tee_fillet(const Vec3& p) { return std::abs(p[0]) > 0.25 && std::abs(p[0]) < 1.0 && p[2] > -0.9; }

TEST(Parts, ConcaveHeightIsZeroOnConvexAndPositiveInFolds) {
  const Shape s = make_sphere(ShapeOptions{});
  const Topology t = build_topology(s.mesh);
  const std::vector<double> h = raw_vertex_height(t, HeightKind::kConcave);
  EXPECT_EQ(*std::max_element(h.begin(), h.end()), 0.0) << "a sphere has no concave point";
  const std::vector<double> hd = raw_vertex_height(t, HeightKind::kConcaveDihedral);
  // The cube-sphere's quad diagonals make a few edges slightly concave (under 4 degrees), nothing more.
  EXPECT_LT(*std::max_element(hd.begin(), hd.end()), 0.07);
  // Torus (R 1, r 0.4): -k_min is 1/(R - r) = 1.67 on the inner equator, 0 on the outer half.
  const Shape tor = make_torus(ShapeOptions{});
  const Topology tt = build_topology(tor.mesh);
  const std::vector<double> ht = raw_vertex_height(tt, HeightKind::kConcave);
  double inner = 0, outer = 0;
  for (int32_t v = 0; v < tt.vertex_count; ++v) {
    const Vec3& p = tt.position[v];
    const double rho = std::hypot(p[0], p[1]);
    if (rho < 0.62 && std::abs(p[2]) < 0.05) inner = std::max(inner, ht[v]);
    if (rho > 1.1) outer = std::max(outer, ht[v]);
  }
  EXPECT_NEAR(inner, 1 / 0.6, 0.25);
  EXPECT_EQ(outer, 0.0);
}

TEST(Parts, OrientationIsCheckedPerClosedComponent) {
  Made m = make_implicit(dumbbell, 3.3, 0.1, 0, false);
  Made inv = make_implicit(dumbbell, 3.3, 0.1, 0, true);
  const Topology t = build_topology(m.mesh), ti = build_topology(inv.mesh);
  const auto s = outward_face_sign(t), si = outward_face_sign(ti);
  EXPECT_TRUE(std::all_of(s.begin(), s.end(), [](int8_t x) { return x == 1; }));
  EXPECT_TRUE(std::all_of(si.begin(), si.end(), [](int8_t x) { return x == -1; }));
  for (HeightKind k : {HeightKind::kConcave, HeightKind::kConcaveDihedral}) {
    const auto h = raw_vertex_height(t, k), hi = raw_vertex_height(ti, k);
    double diff = 0, top = 0;
    for (size_t v = 0; v < h.size(); ++v) diff = std::max(diff, std::abs(h[v] - hi[v])), top = std::max(top, h[v]);
    EXPECT_GT(top, 0.0) << to_string(k);
    EXPECT_LT(diff, 1e-9 * std::max(1.0, top)) << to_string(k) << ": inverting the faces changed the height";
  }
}

struct ShapeCase {
  const char* name;
  Sdf sdf;
  double extent;
  std::function<int(const Vec3&)> part;
  std::function<bool(const Vec3&)> fillet;
};

std::vector<ShapeCase> known_shapes() {
  return {{"dumbbell", dumbbell, 3.3, dumbbell_part, dumbbell_fillet}, {"tee", tee, 3.8, tee_part, tee_fillet}};
}

// 3 parts on both shapes, as tessellated, inverted, and irregular (rotated, the grid shifted) with a
// coarser or finer grid; the parts are the known ones and their boundaries lie on the fillets.
TEST(Parts, DumbbellAndTeeGiveThreePartsCutOnTheFillets) {
  for (const ShapeCase& sc : known_shapes()) {
    for (const auto& [seed, invert, spacing] :
         std::vector<std::tuple<uint32_t, bool, double>>{{0, false, 0.06}, {0, true, 0.06}, {3, false, 0.07},
                                                         {7, true, 0.05}}) {
      const Made m = make_implicit(sc.sdf, sc.extent, spacing, seed, invert);
      const PartStats st = check_parts(m, sc.part, sc.fillet);
      const std::string what = std::string(sc.name) + " seed " + std::to_string(seed) +
                               (invert ? " inverted" : "") + " spacing " + std::to_string(spacing) + " (" +
                               std::to_string(m.mesh.n_faces()) + " faces)";
      EXPECT_EQ(st.regions, 3u) << what;
      EXPECT_GT(st.agreement, 0.99) << what;
      EXPECT_LT(st.boundary_out, 0.02) << what;
      std::printf("[ parts    ] %s: %zu parts, agreement %.4f, boundary edges off the fillet %.4f\n",
                  what.c_str(), st.regions, st.agreement, st.boundary_out);
    }
  }
}

// Sphere and torus are one part; so are the convex cube and cylinder, whose concave heights are estimator
// noise that normalising would blow up to the full range (the concavity ratio gate).
TEST(Parts, AutomaticCountIsOneOnSphereAndTorus) {
  for (const char* name : {"sphere", "torus", "cube", "cylinder"}) {
    for (uint32_t seed = 1; seed <= 2; ++seed) {
      ShapeOptions o;
      o.density = 20;
      o.irregular = true;
      o.rotate = true;
      o.seed = seed;
      const Shape s = make_shape(name, o);
      const Segmentation seg = segment_parts(s.mesh);
      EXPECT_EQ(seg.region_count(), 1u) << name << " seed " << seed << ": " << seg.basins.count << " basins";
    }
  }
}

TEST(Parts, AutomaticCountRule) {
  MergeHierarchy h;
  h.basin_count = 5;
  h.basin_area = {0.3, 0.3, 0.3, 0.095, 0.005};
  // Saliencies 0.9, 0.8 (two parts stand out), 0.05 (noise), and a salient sliver of 0.5% of the area.
  h.events = {{1, 0, 0, 1, 0, 0.9}, {2, 0, 0, 2, 0, 0.8}, {3, 0, 0, 3, 0, 0.05}, {4, 0, 0, 4, 0, 0.95}};
  discount_small_parts(h, 0.01);
  EXPECT_DOUBLE_EQ(h.events[3].saliency, 0.95 * 0.5);
  EXPECT_DOUBLE_EQ(h.events[0].saliency, 0.9);
  // The deepest (0.9) reaches min_saliency; the bar is a fifth of the second-deepest (0.8 x 0.2 = 0.16): 0.9,
  // 0.8 and the discounted sliver (0.475) separate parts, the noise merge (0.05) does not: 4 parts.
  EXPECT_EQ(automatic_region_count(h), 4);
  PartCountOptions o;
  o.relative_saliency = 0.05;  // bar max(0.01, 0.04): the noise merge separates too, 5 parts
  EXPECT_EQ(automatic_region_count(h, o), 5);
  o.relative_saliency = 0;
  o.noise_saliency = 0.06;  // the absolute floor alone keeps the noise merge merged: 4 parts
  EXPECT_EQ(automatic_region_count(h, o), 4);
  o = PartCountOptions{};
  o.relative_saliency = 0.7;  // bar 0.56: only 0.9 and 0.8 separate parts, 3
  EXPECT_EQ(automatic_region_count(h, o), 3);
  o.max_parts = 2;
  EXPECT_EQ(automatic_region_count(h, o), 2);
  o = PartCountOptions{};
  o.min_saliency = 0.95;  // no merge reaches it: one part, whatever the relative bar says
  EXPECT_EQ(automatic_region_count(h, o), 1);
  o = PartCountOptions{};
  o.max_parts = 0;
  EXPECT_THROW(automatic_region_count(h, o), OptionError);
  o = PartCountOptions{};
  o.relative_saliency = -1;
  EXPECT_THROW(automatic_region_count(h, o), OptionError);
  o = PartCountOptions{};
  o.noise_saliency = -1;
  EXPECT_THROW(automatic_region_count(h, o), OptionError);
  EXPECT_EQ(automatic_region_count(MergeHierarchy{}), 1);
  // One merge: it is its own scale. The torus's deepest merge (0.014) is under min_saliency, a real fold not.
  MergeHierarchy one;
  one.basin_count = 2;
  one.events = {{1, 0, 0, 1, 0, 0.014}};
  EXPECT_EQ(automatic_region_count(one), 1);
  one.events[0].saliency = 0.03;
  EXPECT_EQ(automatic_region_count(one), 2);
  // A single deep fold and noise under noise_saliency (a mechanical part: 0.64, then 0.001): 2 parts, not one
  // per noise pocket as a bar of a fifth of the second-deepest (0.0002) alone would give.
  one.basin_count = 4;
  one.events = {{1, 0, 0, 1, 0, 0.64}, {2, 0, 0, 2, 0, 0.001}, {3, 0, 0, 3, 0, 0.0008}};
  EXPECT_EQ(automatic_region_count(one), 2);
}

TEST(Parts, ModePresets) {
  const SegmentOptions f = mode_options(SegmentMode::kFeatures), p = mode_options(SegmentMode::kParts);
  EXPECT_EQ(f.height, SegmentOptions{}.height);
  EXPECT_EQ(f.smooth, SegmentOptions{}.smooth);
  EXPECT_EQ(p.height, HeightKind::kConcave);
  EXPECT_EQ(p.smooth, 20);
  EXPECT_EQ(parse_segment_mode("parts"), SegmentMode::kParts);
  EXPECT_STREQ(to_string(SegmentMode::kFeatures), "features");
  EXPECT_THROW(parse_segment_mode("organs"), OptionError);
  EXPECT_EQ(parse_height_kind("concave-dihedral"), HeightKind::kConcaveDihedral);
  EXPECT_STREQ(to_string(HeightKind::kConcave), "concave");
}

// Every option of libseg still applies with the concave heights: the edge graph, the dihedral variant.
TEST(Parts, ConcaveHeightsOnEveryGraph) {
  const Made m = make_implicit(dumbbell, 3.3, 0.08, 0, true);
  for (HeightKind k : {HeightKind::kConcave, HeightKind::kConcaveDihedral}) {
    for (GraphKind g : {GraphKind::kVertex, GraphKind::kEdge}) {
      SegmentOptions o = mode_options(SegmentMode::kParts);
      o.height = k;
      o.graph = g;
      if (k == HeightKind::kConcaveDihedral) o.smooth = 8;
      const Segmentation seg = segment_parts(m.mesh, o);
      EXPECT_EQ(seg.region_count(), 3u) << to_string(k) << " on the " << to_string(g) << " graph";
      EXPECT_EQ(seg.face_labels.size(), m.mesh.n_faces());
    }
  }
}

TEST(PartsReal, ArmadilloAndFertilityGiveAFewParts) {
  for (const char* name : {"armadillo.obj", "fertility.off"}) {
    const std::string path = test::shared_mesh(name);
    if (path.empty()) GTEST_SKIP() << "shared mesh " << name << " not found under " << BASIN_SHARED_MESHES;
    const LoadedMesh in = load_mesh(path);
    const Segmentation seg = segment_parts(in.mesh);
    EXPECT_EQ(seg.face_labels.size(), in.mesh.n_faces());
    EXPECT_TRUE(std::all_of(seg.face_labels.begin(), seg.face_labels.end(),
                            [&](int32_t l) { return l >= 0 && l < static_cast<int32_t>(seg.region_count()); }));
    EXPECT_GE(seg.region_count(), 3u) << name;
    EXPECT_LE(seg.region_count(), 30u) << name;
    std::printf("[ parts    ] %s: %zu faces, %d basins, %zu parts\n", name, seg.face_labels.size(),
                seg.basins.count, seg.region_count());
  }
}

// The benchmark of human part segmentations (../shared/psb-train, issue 15): the first model of each class
// (ids 6, 26, ...), parts mode with the humans' rounded mean count and with the automatic count, scored as
// bench/psb scores them (area-weighted Rand index error, mean over each model's human segmentations, then
// over the models). Before the given count got the small-part discount and the automatic count its threshold
// rule, these 19 models gave 0.246 and 0.507; with a fixed bar of 0.02 instead of the relative one, automatic
// 0.215. The whole split's figures are in bench/README.md.
TEST(PartsReal, BenchmarkModelsGivenAndAutomaticCount) {
  const std::filesystem::path psb = std::filesystem::path(BASIN_SHARED_MESHES) / ".." / "psb-train";
  if (!std::filesystem::is_directory(psb / "off")) GTEST_SKIP() << psb << " not found (../shared is absent); skipped";
  double given = 0, automatic = 0;
  int models = 0;
  for (int id = 6; id <= 386; id += 20) {
    const std::filesystem::path off = psb / "off" / (std::to_string(id) + ".off");
    if (!std::filesystem::exists(off)) continue;  // the split has no model of that class
    const LoadedMesh in = load_mesh(off.string());
    std::vector<std::vector<int32_t>> refs;
    double mean_count = 0;
    for (const auto& e : std::filesystem::directory_iterator(psb / "seg" / std::to_string(id))) {
      std::ifstream f(e.path());
      std::vector<int32_t> labels;
      for (int32_t x; f >> x;) labels.push_back(x);
      mean_count += static_cast<double>(test::distinct(labels));
      refs.push_back(std::move(labels));
    }
    ASSERT_FALSE(refs.empty()) << id;
    mean_count /= static_cast<double>(refs.size());
    SegmentOptions o = mode_options(SegmentMode::kParts);
    const Segmentation automatic_seg = segment_parts(in.mesh, o);
    o.regions = static_cast<int>(std::lround(mean_count));
    const Segmentation given_seg = segment_parts(in.mesh, o);
    EXPECT_EQ(given_seg.region_count(), static_cast<size_t>(o.regions)) << id;
    const std::vector<double>& area = given_seg.topology->face_area;
    given += score_segmentation(given_seg.face_labels, refs, area).rand_index_error;
    automatic += score_segmentation(automatic_seg.face_labels, refs, area).rand_index_error;
    ++models;
  }
  ASSERT_EQ(models, 19);
  given /= models;
  automatic /= models;
  std::printf("[ parts    ] benchmark, first model of each class: given count %.3f, automatic %.3f\n", given,
              automatic);
  EXPECT_LE(given, 0.17);
  EXPECT_LE(automatic, 0.20);
}

}  // namespace
}  // namespace basin
