// `basin decimate` end to end: exit codes, refusals and outputs, the JSON report, and the flags that change
// the result (--max-error, --absolute, --curve-tolerance, --binary, --threads).
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <string>

#include "basin/decimate.hpp"
#include "basin/io.hpp"
#include "basin/metrics.hpp"
#include "basin/shapes.hpp"
#include "process_helpers.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::read_bytes;
using test::run_cli;

nlohmann::json read_json(const std::string& path) {
  return nlohmann::json::parse(read_bytes(path));
}

TEST(DecimateCli, ReducesKeepsBoundariesAndRefusesBadInput) {
  test::TempDir dir;
  ShapeOptions so;
  so.density = 12;
  so.irregular = true;
  const Mesh part = make_cad_part(so).mesh;
  const std::string in = dir.file("part.ply");
  save_mesh(part, in);
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("a.ply") +
                    " --preserve-boundaries --ratio 0.2 --write-labels " + dir.file("l.txt") + " --json " +
                    dir.file("r.json")),
            0);
  const LoadedMesh out = load_mesh(dir.file("a.ply"));
  EXPECT_EQ(read_labels(dir.file("l.txt")).size(), out.mesh.n_faces());
  // The report says what was done to this input: the counts of the files, the options asked, and a closed
  // mesh's two faces per collapse.
  const nlohmann::json j = read_json(dir.file("r.json"));
  EXPECT_EQ(j["input"], in);
  EXPECT_EQ(j["options"]["policy"], "preserve");
  EXPECT_EQ(j["options"]["ratio"], 0.2);
  EXPECT_TRUE(j["options"]["max_error"].is_null());
  const size_t target = static_cast<size_t>(std::ceil(0.2 * static_cast<double>(part.n_faces())));
  EXPECT_EQ(j["options"]["target_faces"], target);
  EXPECT_EQ(j["faces"]["before"], part.n_faces());
  EXPECT_EQ(j["faces"]["after"], out.mesh.n_faces());
  EXPECT_EQ(j["vertices"]["before"], part.n_vertices());
  EXPECT_EQ(j["vertices"]["after"], out.mesh.n_vertices());
  EXPECT_EQ(j["stop"], "target reached");
  EXPECT_EQ(out.mesh.n_faces(), target);
  EXPECT_EQ(2 * j["collapses"].get<size_t>(), part.n_faces() - out.mesh.n_faces());
  EXPECT_GT(j["max_error"].get<double>(), 0);
  EXPECT_NEAR(j["max_error_relative"].get<double>(), j["max_error"].get<double>() / bbox_diagonal(part),
              1e-12);
  size_t kinds = 0;
  for (const auto& [kind, count] : j["vertex_kinds"].items()) kinds += count.get<size_t>();
  EXPECT_EQ(kinds, part.n_vertices()) << "every input vertex has a kind";
  EXPECT_GT(j["vertex_kinds"]["boundary"].get<size_t>(), 0u) << "preserve found region boundaries";
  EXPECT_GT(j["timings_s"]["segment"].get<double>(), 0) << "no label file: the input was segmented";
  // Reached at 20% with every constraint held: nothing given up.
  EXPECT_EQ(j["given_up"]["relaxation"], "none");
  EXPECT_EQ(j["given_up"]["regions_merged"], 0u);
  EXPECT_EQ(j["given_up"]["corners_removed"], 0u);
  EXPECT_GT(j["given_up"]["boundary_vertices_removed"].get<size_t>(), 0u);
  EXPECT_TRUE(j["given_up"]["regions_beyond_tolerance"].is_array());

  EXPECT_EQ(
      run_cli("decimate " + in + " " + dir.file("b.ply") + " --preserve-boundaries=lock --faces 100 -q"), 0);
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("c.ply") + " --ratio 0"), 2);
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("c.ply") + " --ratio 1.5"), 2);
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("c.ply") + " --max-error -1"), 2);
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("c.ply") + " --preserve-boundaries=keep"), 2);
  EXPECT_EQ(
      run_cli("decimate " + in + " " + dir.file("c.ply") + " --preserve-boundaries --curve-tolerance -0.1"),
      2);
  EXPECT_EQ(
      run_cli("decimate " + in + " " + dir.file("c.ply") + " --preserve-boundaries --curve-tolerance nan"),
      2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.ply")));
  EXPECT_EQ(run_cli("decimate " + in + " " + in), 2) << "never overwrite the input";
  test::write_text(dir.file("short.txt"), "1\n2\n");
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("c.ply") + " --face-labels " + dir.file("short.txt")),
            1);
  EXPECT_EQ(run_cli("decimate " + dir.file("missing.ply") + " " + dir.file("c.ply")), 1);
}

/// An irregular sphere of `density` in `dir` as sphere.ply, its six patches as labels in patches.txt.
Shape sphere_with_patches(const test::TempDir& dir, int density) {
  Shape sphere = make_sphere(test::irregular(density, 1));
  save_mesh(sphere.mesh, dir.file("sphere.ply"));
  write_labels(dir.file("patches.txt"), sphere.face_patch);
  return sphere;
}

// Issue 14: the JSON's given_up says which regions' boundaries preserve simplified beyond the curve
// tolerance, as the library's report does: far down, each great-circle arc of the sphere's six patches is a
// few chords.
// A sphere of radius 1e-200 (or 1e200; OBJ keeps such doubles) decimates as the sphere of radius 1 does and
// is written as it is: to PLY, text OFF and OBJ in full, never as zeros (or infinities); an STL or glTF
// output, which holds only 32-bit floats, is refused in one line naming it, and nothing is written.
TEST(DecimateCli, TinyAndHugeMeshesAreWrittenFaithfullyOrRefused) {
  test::TempDir dir;
  const Mesh unit = make_sphere(test::irregular(8, 3)).mesh;
  for (double by : {1e-200, 1e200}) {
    SCOPED_TRACE(by);
    Mesh m = unit;
    for (auto v : m.vertices()) m.set_point(v, m.point(v) * by);
    const std::string in = dir.file("in.obj");
    save_mesh(m, in);
    for (const char* ext : {"ply", "off", "obj"}) {
      const std::string out = dir.file(std::string("out.") + ext);
      ASSERT_EQ(run_cli("decimate " + in + " " + out + " --ratio 0.5 -q"), 0) << ext;
      const Mesh back = load_mesh(out).mesh;
      EXPECT_LE(back.n_faces(), unit.n_faces() / 2 + 1) << ext;
      double largest = 0;
      for (auto v : back.vertices()) largest = std::max(largest, (back.point(v) / by).norm());
      EXPECT_GT(largest, 0.9) << ext << ": the sphere's size, not a point at 0";
      EXPECT_LT(largest, 1.1) << ext;
    }
    for (const char* ext : {"stl", "glb"}) {
      const std::string out = dir.file(std::string("out.") + ext);
      std::string err;
      EXPECT_EQ(run_cli("decimate " + in + " " + out + " --ratio 0.5 -q", &err), 1) << ext;
      EXPECT_NE(err.find(out), std::string::npos) << "names the output: " << err;
      EXPECT_NE(err.find(by < 1 ? "below the range of the 32-bit floats" : "beyond the 32-bit floats"),
                std::string::npos)
          << err;
      EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << "one line: " << err;
      EXPECT_FALSE(std::filesystem::exists(out)) << ext;
    }
  }
}

TEST(DecimateCli, JsonSaysWhichBoundariesWentBeyondTheTolerance) {
  test::TempDir dir;
  const Shape sphere = sphere_with_patches(dir, 20);
  const std::string in = dir.file("sphere.ply");
  ASSERT_EQ(
      run_cli("decimate " + in + " " + dir.file("out.ply") + " --face-labels " + dir.file("patches.txt") +
              " --preserve-boundaries --ratio 0.005 -q --json " + dir.file("r.json")),
      0);
  const nlohmann::json g = read_json(dir.file("r.json"))["given_up"];
  DecimateOptions o;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels.assign(sphere.face_patch.begin(), sphere.face_patch.end());
  o.ratio = 0.005;
  Mesh m = load_mesh(in).mesh;
  const DecimateReport r = decimate(m, o);
  EXPECT_EQ(g["boundary_vertices_removed"], r.boundary_vertices_removed);
  EXPECT_GT(r.boundary_vertices_removed, 0u);
  EXPECT_DOUBLE_EQ(g["boundary_deviation"].get<double>(), r.boundary_deviation);
  EXPECT_GT(r.boundary_deviation, o.curve_tolerance);
  EXPECT_EQ(g["regions_beyond_tolerance"], nlohmann::json(std::vector<int>{0, 1, 2, 3, 4, 5}));
}

// The sphere's six patches as labels: their boundaries are great circles on smooth surface, where
// --curve-tolerance applies. At 20% the default simplifies them along themselves (each stays within 0.1% of
// the diagonal of its course); 0 weighs every boundary collapse, and all 288 boundary edges stay.
TEST(DecimateCli, CurveToleranceZeroHoldsSmoothBoundariesBack) {
  test::TempDir dir;
  const Shape sphere = sphere_with_patches(dir, 24);
  const std::string in = dir.file("sphere.ply");
  const size_t input_edges = label_boundary_segments(sphere.mesh, sphere.face_patch).size();
  auto boundary_edges = [&](const std::string& flags) {
    const std::string out = dir.file("out.ply"), labels = dir.file("out.txt");
    EXPECT_EQ(run_cli("decimate " + in + " " + out + " --face-labels " + dir.file("patches.txt") +
                      " --preserve-boundaries --ratio 0.2 -q --write-labels " + labels + " " + flags),
              0)
        << flags;
    return label_boundary_segments(load_mesh(out).mesh, read_labels(labels)).size();
  };
  const size_t by_default = boundary_edges(""), held = boundary_edges("--curve-tolerance 0");
  EXPECT_LT(by_default, 0.75 * static_cast<double>(input_edges))
      << "the default simplifies smooth boundaries";
  EXPECT_GT(held, 1.5 * static_cast<double>(by_default)) << "--curve-tolerance 0 keeps far more of them";
  EXPECT_LE(held, input_edges);
}

// A sphere of radius 10 (diagonal 34.6). With a tight face target, --max-error stops the run earlier at an
// error within the bound, as a fraction of the diagonal; with --absolute the same number is in mesh units,
// a far tighter bound here.
TEST(DecimateCli, MaxErrorStopsEarlierInTheUnitsAsked) {
  test::TempDir dir;
  Mesh sphere = make_sphere(test::irregular(16, 2)).mesh;
  for (auto v : sphere.vertices()) sphere.set_point(v, sphere.point(v) * 10);
  const std::string in = dir.file("sphere.ply");
  save_mesh(sphere, in);
  auto report = [&](const std::string& flags) {
    EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("out.ply") + " --ratio 0.05 -q --json " +
                      dir.file("r.json") + " " + flags),
              0)
        << flags;
    return read_json(dir.file("r.json"));
  };
  const nlohmann::json unbounded = report(""), relative = report("--max-error 0.005"),
                       absolute = report("--max-error 0.05 --absolute");
  EXPECT_EQ(unbounded["stop"], "target reached");
  EXPECT_GT(unbounded["max_error_relative"].get<double>(), 0.005);

  EXPECT_EQ(relative["stop"], "error bound reached");
  EXPECT_EQ(relative["options"]["max_error"], 0.005);
  EXPECT_EQ(relative["options"]["max_error_absolute"], false);
  EXPECT_LE(relative["max_error_relative"].get<double>(), 0.005);
  EXPECT_GT(relative["faces"]["after"].get<size_t>(), unbounded["faces"]["after"].get<size_t>());

  EXPECT_EQ(absolute["stop"], "error bound reached");
  EXPECT_EQ(absolute["options"]["max_error_absolute"], true);
  EXPECT_LE(absolute["max_error"].get<double>(), 0.05) << "mesh units";
  EXPECT_GT(absolute["max_error"].get<double>(), 0);
  EXPECT_GT(absolute["faces"]["after"].get<size_t>(), relative["faces"]["after"].get<size_t>())
      << "0.05 units is 0.0014 of the diagonal: a tighter bound than 0.005 of it";
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("c.ply") + " --absolute"), 2)
      << "--absolute needs --max-error";
}

// Under preserve a mesh's borders move along themselves, as its region boundaries do (held still beside them
// they starved the surface of open multi-part assets: bench/README.md, "Borders under preserve"); plain runs
// hold them, and --keep-borders holds them under preserve too.
TEST(DecimateCli, PreserveMovesMeshBordersAlongThemselvesUnlessKeepBordersIsGiven) {
  test::TempDir dir;
  // An open sheet folded at a right angle along y = 0: two flat regions, a crease between them, and a border
  // all round.
  Mesh sheet;
  const int n = 16;
  std::vector<Mesh::VertexHandle> v;
  for (int i = 0; i <= 2 * n; ++i) {
    for (int j = 0; j <= n; ++j) {
      const double t = static_cast<double>(i - n) / n, x = static_cast<double>(j) / n;
      v.push_back(sheet.add_vertex(t < 0 ? Vec3(x, t, 0) : Vec3(x, 0, t)));
    }
  }
  auto at = [&](int i, int j) { return v[static_cast<size_t>(i * (n + 1) + j)]; };
  for (int i = 0; i < 2 * n; ++i) {
    for (int j = 0; j < n; ++j) {
      sheet.add_face(at(i, j), at(i, j + 1), at(i + 1, j + 1));
      sheet.add_face(at(i, j), at(i + 1, j + 1), at(i + 1, j));
    }
  }
  const std::string in = dir.file("sheet.ply");
  save_mesh(sheet, in);
  auto kinds = [&](const std::string& flags) {
    EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("out.ply") + " --ratio 0.1 --json " + dir.file("r.json") +
                      " " + flags),
              0)
        << flags;
    return read_json(dir.file("r.json"))["vertex_kinds"];
  };
  const nlohmann::json preserve = kinds("--preserve-boundaries");
  EXPECT_GT(preserve["boundary"].get<size_t>(), 0u) << "the fold is a region boundary";
  EXPECT_EQ(preserve["locked"], 0u);
  // The border's 6n vertices, but for the sheet's four corners and the fold's two ends (corners: never move).
  EXPECT_EQ(preserve["border"].get<size_t>(), 6u * n - 6) << "every other border vertex moves along the border";
  const nlohmann::json kept = kinds("--preserve-boundaries --keep-borders");
  EXPECT_EQ(kept["border"], 0u);
  EXPECT_GT(kept["locked"].get<size_t>(), 0u);
  const nlohmann::json plain = kinds("");
  EXPECT_EQ(plain["border"], 0u);
  EXPECT_GT(plain["locked"].get<size_t>(), 0u);
}

// Separate parts go when nothing else can collapse: the JSON counts them and a warning says so;
// --remove-parts=false stops short instead.
TEST(DecimateCli, RemovesSeparatePartsOnlyWhereNothingElseCollapses) {
  test::TempDir dir;
  const std::string in = dir.file("tiles.ply");
  save_mesh(test::tiled_sheet(50), in);
  auto run = [&](const std::string& flags, std::string* err) {
    EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("out.ply") + " --faces 50 --keep-borders=false --json " +
                          dir.file("r.json") + " " + flags,
                      err),
              0)
        << flags;
    return read_json(dir.file("r.json"));
  };
  std::string err;
  const nlohmann::json on = run("", &err);
  EXPECT_EQ(on["stop"], "target reached");
  EXPECT_LE(on["faces"]["after"].get<size_t>(), 50u);
  EXPECT_GT(on["parts_removed"]["parts"].get<size_t>(), 0u);
  EXPECT_EQ(on["parts_removed"]["faces"].get<size_t>(), 2 * on["parts_removed"]["parts"].get<size_t>());
  EXPECT_NE(err.find("separate parts"), std::string::npos) << err;
  const nlohmann::json off = run("--remove-parts=false", &err);
  EXPECT_EQ(off["stop"], "no legal collapse left");
  EXPECT_EQ(off["parts_removed"]["parts"], 0);
  EXPECT_EQ(off["faces"]["after"], 104);
}

// --binary writes binary PLY (the header says so) and binary STL (80-byte header, a count, 50 bytes per
// face); without it both are text.
TEST(DecimateCli, BinaryWritesBinaryPlyAndStl) {
  test::TempDir dir;
  const std::string in = dir.file("cube.ply");
  save_mesh(make_cube(test::irregular(6, 1)).mesh, in);
  for (const char* flags : {"", "--binary"}) {
    const bool binary = std::string(flags) == "--binary";
    ASSERT_EQ(run_cli("decimate " + in + " " + dir.file("o.ply") + " -q --ratio 0.5 " + flags), 0) << flags;
    ASSERT_EQ(run_cli("decimate " + in + " " + dir.file("o.stl") + " -q --ratio 0.5 " + flags), 0) << flags;
    const size_t faces = load_mesh(dir.file("o.ply")).mesh.n_faces();
    const std::string ply = read_bytes(dir.file("o.ply")), stl = read_bytes(dir.file("o.stl"));
    EXPECT_EQ(ply.find("format binary_little_endian 1.0\n") != std::string::npos, binary) << flags;
    EXPECT_EQ(ply.find("format ascii 1.0\n") != std::string::npos, !binary) << flags;
    EXPECT_EQ(stl.compare(0, 6, "solid ") != 0, binary) << flags;
    if (binary) {
      ASSERT_EQ(stl.size(), 84 + 50 * faces);
      uint32_t count = 0;
      std::memcpy(&count, stl.data() + 80, 4);
      EXPECT_EQ(count, faces);
    }
    EXPECT_EQ(load_mesh(dir.file("o.stl")).mesh.n_faces(), faces) << flags;
  }
}

// Segmenting for decimation crease-merges the regions by default: a torus's two smooth-bordered regions
// become one (so nothing is kept as a boundary); --keep-smooth-boundaries decimates with the segmentation as
// it is. The output is the same for any --threads.
TEST(DecimateCli, CreaseMergeAndThreads) {
  test::TempDir dir;
  ShapeOptions so;
  so.density = 24;
  so.irregular = true;
  const std::string in = dir.file("torus.ply");
  save_mesh(make_torus(so).mesh, in);
  const std::string common = " --preserve-boundaries --ratio 0.1 -q --write-labels ";
  ASSERT_EQ(run_cli("decimate " + in + " " + dir.file("m.ply") + common + dir.file("m.txt")), 0);
  ASSERT_EQ(run_cli("decimate " + in + " " + dir.file("k.ply") + common + dir.file("k.txt") +
                    " --keep-smooth-boundaries"),
            0);
  const std::vector<int> merged = read_labels(dir.file("m.txt")), kept = read_labels(dir.file("k.txt"));
  EXPECT_EQ(test::distinct(std::vector<int32_t>(merged.begin(), merged.end())), 1u);
  EXPECT_EQ(test::distinct(std::vector<int32_t>(kept.begin(), kept.end())), 2u);
  ASSERT_EQ(run_cli("decimate " + in + " " + dir.file("t1.ply") + " --threads 1 -q"), 0);
  ASSERT_EQ(run_cli("decimate " + in + " " + dir.file("t3.ply") + " --threads 3 -q"), 0);
  EXPECT_EQ(read_bytes(dir.file("t1.ply")), read_bytes(dir.file("t3.ply")));
  EXPECT_EQ(run_cli("decimate " + in + " " + dir.file("c.ply") + " --threads -1"), 2);
  EXPECT_EQ(
      run_cli("decimate " + in + " " + dir.file("c.ply") + " --crease-fraction 2 --preserve-boundaries"), 2);
}

// --threads N runs the costing passes on N threads: the process has exactly N threads at its busiest (OpenMP
// keeps its team until exit), on a mesh above the size where the passes go parallel.
TEST(DecimateCli, ThreadsSetsTheThreadCount) {
  if (test::thread_count(getpid()) == 0) GTEST_SKIP() << "no /proc/PID/status to count threads";
  test::TempDir dir;
  const std::string in = dir.file("sphere.ply");
  save_mesh(make_sphere(test::irregular(30, 4)).mesh, in);
  for (int threads : {1, 3}) {
    const pid_t pid =
        test::spawn_cli({"decimate", in, dir.file("out.ply"), "-q", "--threads", std::to_string(threads)});
    ASSERT_GT(pid, 0);
    int status = 0;
    EXPECT_EQ(test::peak_threads(pid, &status), threads) << "--threads " << threads;
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  }
}

// An n x n grid over the unit square in z = 0 as OBJ text, its faces left of x = 1/2 under `usemtl left`
// and the rest under `usemtl right` (both `left` when `one_material`), with `header` first (an mtllib line).
std::string two_material_grid(int n, const std::string& header, bool one_material = false,
                              const std::string& keyword = "usemtl") {
  std::string s = header;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) s += "v " + std::to_string(double(i) / n) + " " + std::to_string(double(j) / n) + " 0\n";
  }
  std::string current;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const std::string m = one_material || 2 * i < n ? "left" : "right";
      if (m != current) s += keyword + " " + m + "\n", current = m;
      const int a = j * (n + 1) + i + 1, b = a + 1, c = a + n + 2, d = a + n + 1;
      s += "f " + std::to_string(a) + " " + std::to_string(b) + " " + std::to_string(c) + "\n";
      s += "f " + std::to_string(a) + " " + std::to_string(c) + " " + std::to_string(d) + "\n";
    }
  }
  return s;
}

// --vertex-labels on a 2-material input left the materials out of the labels: the run merged across the
// material boundary, and with no library the output's faces had no material at all (MaterialLabels mapped
// labels it never made). Every kind of labels now keeps the materials apart, with or without a library.
TEST(DecimateCli, MaterialsStayApartWithEveryKindOfLabels) {
  test::TempDir dir;
  const int n = 16;
  test::write_text(dir.file("two.mtl"), "newmtl left\nKd 1 0 0\nnewmtl right\nKd 0 0 1\n");
  test::write_text(dir.file("lib.obj"), two_material_grid(n, "mtllib two.mtl\n"));
  test::write_text(dir.file("nolib.obj"), two_material_grid(n, ""));
  // Labels that part elsewhere than the materials do: by vertex at x = 0.3, all one region by face.
  std::string vertex_labels, face_labels;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) vertex_labels += 10 * i < 3 * n ? "0\n" : "1\n";
  }
  for (int f = 0; f < 2 * n * n; ++f) face_labels += "0\n";
  test::write_text(dir.file("v.txt"), vertex_labels);
  test::write_text(dir.file("f.txt"), face_labels);
  const std::string label_flags[] = {"", " --face-labels " + dir.file("f.txt"), " --vertex-labels " + dir.file("v.txt")};
  for (const char* input : {"lib", "nolib"}) {
    for (const std::string& labels : label_flags) {
      for (const std::string policy : {"", " --preserve-boundaries", " --preserve-boundaries=lock"}) {
        const std::string what = std::string(input) + labels + policy;
        const std::string out = dir.file("out.obj");
        ASSERT_EQ(run_cli("decimate " + dir.file(std::string(input) + ".obj") + " " + out + " -q --ratio 0.1" +
                          labels + policy),
                  0)
            << what;
        const LoadedMesh m = load_mesh(out);
        ASSERT_EQ(m.face_materials.size(), m.mesh.n_faces()) << what << ": the output's faces have no material";
        size_t per[2] = {0, 0}, across = 0;
        for (auto f : m.mesh.faces()) {
          const int32_t k = m.face_materials[f.idx()];
          ASSERT_GE(k, 0) << what << ": face " << f.idx() << " has no material";
          const bool left = m.materials.at(static_cast<size_t>(k)).name == "left";
          ++per[left ? 0 : 1];
          for (auto v : m.mesh.fv_range(f)) across += left ? m.mesh.point(v)[0] > 0.5 + 1e-9 : m.mesh.point(v)[0] < 0.5 - 1e-9;
        }
        EXPECT_GT(per[0], 0u) << what;
        EXPECT_GT(per[1], 0u) << what;
        // A policy keeps the material boundary where it was; without one the labels constrain nothing.
        if (!policy.empty()) {
          EXPECT_EQ(across, 0u) << what << ": a face reaches across its material's boundary";
        }
      }
    }
  }
}

// An OBJ whose usemtl names no library defines (no mtllib) lost its one material through decimate, while two
// such materials came out under a library of the output's own that made them white. Both now keep their names
// as usemtl lines and nothing more, and the load says that no library defines them.
TEST(DecimateCli, UsemtlWithoutALibraryKeepsItsNames) {
  test::TempDir dir;
  for (const bool one : {true, false}) {
    const std::string in = dir.file(one ? "one.obj" : "two.obj"), out = dir.file(one ? "one-out.obj" : "two-out.obj");
    test::write_text(in, two_material_grid(8, "", one));
    ASSERT_EQ(run_cli("decimate " + in + " " + out + " -q --ratio 0.2 --json " + dir.file("r.json")), 0) << in;
    const LoadedMesh m = load_mesh(out);
    ASSERT_EQ(m.face_materials.size(), m.mesh.n_faces()) << out << ": the faces lost their usemtl";
    std::set<std::string> names;
    for (int32_t k : m.face_materials) {
      ASSERT_GE(k, 0) << out;
      names.insert(m.materials.at(static_cast<size_t>(k)).name);
    }
    EXPECT_EQ(names, (one ? std::set<std::string>{"left"} : std::set<std::string>{"left", "right"})) << out;
    EXPECT_EQ(test::read_text(out).find("mtllib"), std::string::npos) << out << ": a library the input never had";
    EXPECT_TRUE(m.material_libraries.empty()) << out;
    const nlohmann::json j = read_json(dir.file("r.json"));
    size_t undefined = 0;
    for (const auto& w : j["warnings"]) undefined += w.get<std::string>().find("no material library") != std::string::npos;
    EXPECT_EQ(undefined, one ? 1u : 2u) << j["warnings"].dump();
  }
}

// Part names (OBJ o, glTF nodes) go with their faces through the decimation, into either format; they do not
// constrain it (an output face is an input face, and keeps its names).
TEST(DecimateCli, PartNamesGoWithTheirFaces) {
  test::TempDir dir;
  const std::string in = dir.file("parts.obj");
  test::write_text(in, two_material_grid(8, "", false, "o"));
  for (const std::string& out : {dir.file("low.glb"), dir.file("low.obj")}) {
    ASSERT_EQ(run_cli("decimate " + in + " " + out + " -q --ratio 0.2"), 0) << out;
    const LoadedMesh m = load_mesh(out);
    ASSERT_EQ(m.face_names.size(), m.mesh.n_faces()) << out << ": the faces lost their names";
    std::map<std::string, size_t> faces_of;
    for (int32_t k : m.face_names) {
      ASSERT_GE(k, 0) << out;
      ++faces_of[m.names.at(static_cast<size_t>(k)).object];
    }
    EXPECT_EQ(faces_of.size(), 2u) << out;
    EXPECT_GT(faces_of["left"], 0u) << out;
    EXPECT_GT(faces_of["right"], 0u) << out;
  }
}

// The summary said "2 materials kept apart" without a boundary policy, under which labels constrain nothing
// and faces merge across the material boundary; it now says so only where a policy keeps them.
TEST(DecimateCli, SummarySaysMaterialsAreKeptApartOnlyUnderAPolicy) {
  test::TempDir dir;
  test::write_text(dir.file("two.obj"), two_material_grid(8, ""));
  for (const std::string policy : {"", " --preserve-boundaries", " --preserve-boundaries=lock"}) {
    const std::string summary = dir.file("summary.txt");
    const int status = std::system((std::string(BASIN_CLI) + " decimate " + dir.file("two.obj") + " " +
                                    dir.file("out.obj") + policy + " >" + summary + " 2>/dev/null").c_str());
    ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << policy;
    const std::string out = read_bytes(summary);
    EXPECT_EQ(out.find("2 materials kept apart") != std::string::npos, !policy.empty()) << policy << ": " << out;
  }
}

// The JSON listed the load's warnings and the format's losses but not the run's own (parts removed, stopped
// short of the target, per LOD level): every warning on stderr is now in its "warnings", the same text, in
// the same order.
TEST(DecimateCli, EveryWarningPrintedIsInTheJson) {
  test::TempDir dir;
  const std::string tiles = dir.file("tiles.ply");
  save_mesh(test::tiled_sheet(50), tiles);
  test::write_text(dir.file("grid.obj"), two_material_grid(8, ""));
  struct Case {
    std::string input, output, flags;
    std::vector<std::string> expected;  ///< a piece of each warning expected, in order
  };
  const std::vector<Case> cases = {
      {tiles, "a.ply", "--faces 50 --keep-borders=false", {"separate parts ("}},
      {tiles,
       "b.ply",
       "--faces 50 --keep-borders=false --remove-parts=false",
       {"stopped at 104 faces for a target of 50 (no legal collapse left)"}},
      {tiles,
       "c.ply",
       "--lods 0.5,0.05 --keep-borders=false --remove-parts=false",
       {"LOD2 stopped at 104 faces"}},
      // The load's (usemtl with no library), the STL's losses, then the run's: borders pin the grid.
      {dir.file("grid.obj"),
       "d.stl",
       "--faces 2",
       {"no material library", "not written: STL output", "stopped at", "vertices are on mesh borders"}},
  };
  for (const Case& c : cases) {
    std::string err;
    ASSERT_EQ(run_cli("decimate " + c.input + " " + dir.file(c.output) + " " + c.flags + " --json " +
                          dir.file("r.json"),
                      &err),
              0)
        << c.flags << ": " << err;
    const std::vector<std::string> printed = test::warnings_printed(err);
    EXPECT_EQ(read_json(dir.file("r.json"))["warnings"].get<std::vector<std::string>>(), printed) << c.flags;
    size_t at = 0;
    std::string all;
    for (const std::string& w : printed) all += w + "\n";
    for (const std::string& piece : c.expected) {
      const size_t found = all.find(piece, at);
      EXPECT_NE(found, std::string::npos) << c.flags << ": no '" << piece << "' (in order) in\n" << all;
      if (found != std::string::npos) at = found;
    }
    // --quiet prints none of them, and the JSON still lists them all.
    ASSERT_EQ(run_cli("decimate " + c.input + " " + dir.file(c.output) + " " + c.flags + " -q --json " +
                          dir.file("q.json"),
                      &err),
              0);
    EXPECT_EQ(err, "") << c.flags;
    EXPECT_EQ(read_json(dir.file("q.json"))["warnings"].get<std::vector<std::string>>(), printed) << c.flags;
  }
}

}  // namespace
}  // namespace basin
