// The basin CLI as a user meets it: exit codes, one-line errors naming the file, outputs, no overwrite.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

struct CliRun {
  int code;
  std::string out, err;
};

CliRun basin_cli(const std::string& args, const test::TempDir& d) {
  const std::string out = d.file(".stdout"), err = d.file(".stderr");
  const std::string cmd = std::string(BASIN_CLI) + " " + args + " >" + out + " 2>" + err + " </dev/null";
  const int status = std::system(cmd.c_str());
  auto slurp = [](const std::string& p) {
    std::ifstream in(p);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  };
  CliRun r{WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return r;
}

size_t lines(const std::string& s) { return static_cast<size_t>(std::count(s.begin(), s.end(), '\n')); }

std::string make_input(const test::TempDir& d, const char* name = "part.obj") {
  ShapeOptions o;
  o.density = 8;
  o.irregular = true;
  save_mesh(make_cad_part(o).mesh, d.file(name));
  return d.file(name);
}

TEST(Cli, VersionAndHelp) {
  test::TempDir d;
  const CliRun v = basin_cli("--version", d);
  EXPECT_EQ(v.code, 0);
  EXPECT_NE(v.out.find("basin "), std::string::npos);
  for (const char* cmd : {"--help", "segment --help", "extract --help", "demo --help"}) {
    EXPECT_EQ(basin_cli(cmd, d).code, 0) << cmd;
  }
}

TEST(Cli, BadUsageExitsTwoWithOneLine) {
  test::TempDir d;
  const std::string in = make_input(d);
  for (const std::string& args :
       {std::string(""), std::string("frobnicate"), "segment " + in, "segment " + in + " " + d.file("o.ply") + " --bogus",
        "segment " + in + " " + d.file("o.ply") + " --threshold -1",
        "segment " + in + " " + d.file("o.ply") + " --height wobbly",
        "segment " + in + " " + d.file("o.ply") + " --graph tree",
        "segment " + in + " " + d.file("o.ply") + " --flat 3",
        "segment " + in + " " + d.file("o.ply") + " --regions -2",
        "segment " + in + " " + d.file("o.ply") + " --smooth -1"}) {
    const CliRun r = basin_cli(args, d);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1u) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.ply"))) << args;
  }
}

TEST(Cli, BadInputExitsOneNamingTheFile) {
  test::TempDir d;
  test::write_text(d.file("nan.obj"), "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  test::write_text(d.file("empty.off"), "");
  test::write_text(d.file("cut.off"), "OFF\n8 12 0\n0 0 0\n1 0 0\n");
  test::write_text(d.file("mesh.xyz"), "1 2 3\n");
  for (const char* name : {"missing.obj", "nan.obj", "empty.off", "cut.off", "mesh.xyz"}) {
    const CliRun r = basin_cli("segment " + d.file(name) + " " + d.file("o.ply"), d);
    EXPECT_EQ(r.code, 1) << name << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_NE(r.err.find(d.file(name)), std::string::npos) << "message names the file: " << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.ply")));
  }
}

TEST(Cli, NeverOverwritesTheInput) {
  test::TempDir d;
  const std::string in = make_input(d, "part.ply");
  const auto before = std::filesystem::file_size(in);
  for (const std::string& args : std::initializer_list<std::string>{"segment " + in + " " + in, "segment " + in + " " + d.file("o.ply") + " --face-labels " + in,
                                 "segment " + in + " " + d.path.string() + "/../" + d.path.filename().string() + "/part.ply"}) {
    const CliRun r = basin_cli(args, d);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find("overwrite"), std::string::npos) << r.err;
    EXPECT_EQ(std::filesystem::file_size(in), before);
  }
}

TEST(Cli, SegmentWritesEverythingAsked) {
  test::TempDir d;
  const std::string in = make_input(d);
  const CliRun r = basin_cli("segment " + in + " " + d.file("seg.ply") + " --face-labels " + d.file("f.txt") +
                              " --vertex-labels " + d.file("v.txt") + " --json " + d.file("r.json"),
                          d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("regions"), std::string::npos);
  const LoadedMesh original = load_mesh(in);
  const LoadedMesh coloured = load_mesh(d.file("seg.ply"));
  EXPECT_EQ(coloured.mesh.n_faces(), original.mesh.n_faces());
  const auto faces = read_labels(d.file("f.txt"));
  const auto verts = read_labels(d.file("v.txt"));
  EXPECT_EQ(faces.size(), original.mesh.n_faces());
  EXPECT_EQ(verts.size(), original.mesh.n_vertices());
  std::ifstream js(d.file("r.json"));
  const nlohmann::json j = nlohmann::json::parse(js);
  EXPECT_EQ(j["region_count"].get<size_t>(), j["regions"].size());
  EXPECT_EQ(j["region_count"].get<size_t>(), static_cast<size_t>(1 + *std::max_element(faces.begin(), faces.end())));
  EXPECT_EQ(j["options"]["height"], "total");
  EXPECT_TRUE(j["timings_s"].contains("watershed"));
  // A requested region count is honoured.
  ASSERT_EQ(basin_cli("segment " + in + " " + d.file("n.ply") + " -q --regions 3 --face-labels " + d.file("n.txt"), d).code, 0);
  const auto three = read_labels(d.file("n.txt"));
  EXPECT_EQ(*std::max_element(three.begin(), three.end()), 2);
}

TEST(Cli, WriteFailureLeavesNothingBehind) {
  test::TempDir d;
  const std::string in = make_input(d);
  const CliRun r = basin_cli("segment " + in + " " + d.file("nodir/seg.ply"), d);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_NE(r.err.find("nodir/seg.ply"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("nodir")));
}

TEST(Cli, ExtractWritesOneMeshPerRegion) {
  test::TempDir d;
  const std::string in = make_input(d);
  ASSERT_EQ(basin_cli("segment " + in + " " + d.file("s.ply") + " -q --face-labels " + d.file("f.txt"), d).code, 0);
  const auto labels = read_labels(d.file("f.txt"));
  const int regions = 1 + *std::max_element(labels.begin(), labels.end());
  const CliRun r = basin_cli("extract " + in + " --face-labels " + d.file("f.txt") + " --out-dir " + d.file("parts"), d);
  ASSERT_EQ(r.code, 0) << r.err;
  size_t faces = 0;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d.file("parts"))) {
    faces += load_mesh(e.path().string()).mesh.n_faces();
    ++files;
  }
  EXPECT_EQ(files, regions);
  EXPECT_EQ(faces, labels.size());
  // A label file of the wrong length is refused.
  test::write_text(d.file("short.txt"), "0\n1\n");
  const CliRun bad = basin_cli("extract " + in + " --face-labels " + d.file("short.txt") + " --out-dir " + d.file("p2"), d);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("short.txt"), std::string::npos);
}

TEST(Cli, DemoRunsWithoutInput) {
  test::TempDir d;
  const CliRun r = basin_cli("demo --out-dir " + d.file("demo") + " --density 10", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(d.file("demo/cad-part-segmented.ply")));
  EXPECT_NE(r.out.find("regions"), std::string::npos);
}

}  // namespace
}  // namespace basin
