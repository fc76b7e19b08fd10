// `basin segment --mode parts`, `basin extract --mode parts` and `basin score` as a user meets them.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

// Runs the CLI with `args`; returns its exit code and fills `out` with stdout (stderr is dropped).
int run_cli(const std::string& args, std::string& out) {
  FILE* p = popen((std::string(BASIN_CLI) + " " + args + " 2>/dev/null").c_str(), "r");
  if (!p) return -1;
  out.clear();
  char buf[512];
  while (size_t n = std::fread(buf, 1, sizeof buf, p)) out.append(buf, n);
  const int status = pclose(p);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string read_all(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(PartsCli, SegmentInPartsModeWritesTheModeAndAnAutomaticCount) {
  test::TempDir d;
  const std::string in = d.file("torus.ply");
  save_mesh(make_torus(ShapeOptions{}).mesh, in);
  std::string out;
  ASSERT_EQ(run_cli("segment " + in + " " + d.file("o.ply") + " --mode parts --json " + d.file("r.json") +
                        " --face-labels " + d.file("l.txt"),
                    out),
            0);
  EXPECT_NE(out.find("mode parts"), std::string::npos) << out;
  const std::string j = read_all(d.file("r.json"));
  EXPECT_NE(j.find("\"mode\": \"parts\""), std::string::npos) << j;
  EXPECT_NE(j.find("\"automatic_regions\": true"), std::string::npos);
  EXPECT_NE(j.find("\"height\": \"concave\""), std::string::npos);
  EXPECT_NE(j.find("\"region_count\": 1"), std::string::npos) << "a torus is one part";
  // A flag given overrides the preset, and a count turns the automatic rule off.
  ASSERT_EQ(run_cli("segment " + in + " " + d.file("o2.ply") + " --mode parts -n 2 --smooth 5 -q --json " +
                        d.file("r2.json"),
                    out),
            0);
  const std::string j2 = read_all(d.file("r2.json"));
  EXPECT_NE(j2.find("\"automatic_regions\": false"), std::string::npos);
  EXPECT_NE(j2.find("\"smooth\": 5"), std::string::npos);
  EXPECT_EQ(run_cli("segment " + in + " " + d.file("o3.ply") + " --mode organs", out), 2);
  ASSERT_EQ(run_cli("extract " + in + " --mode parts -q --out-dir " + d.file("parts"), out), 0);
  EXPECT_TRUE(std::filesystem::exists(d.file("parts/torus-region-0.ply")));
}

TEST(PartsCli, ScoreTableAndJson) {
  test::TempDir d;
  test::write_text(d.file("p.txt"), "0\n0\n1\n1\n");
  test::write_text(d.file("r1.txt"), "5\n5\n7\n7\n");
  test::write_text(d.file("r2.txt"), "0\n0\n0\n1\n");
  std::string out;
  ASSERT_EQ(run_cli("score " + d.file("p.txt") + " " + d.file("r1.txt") + " " + d.file("r2.txt") + " --json " +
                        d.file("s.json"),
                    out),
            0);
  EXPECT_NE(out.find("rand-index-error     0.2500"), std::string::npos) << out;
  EXPECT_NE(out.find("lce                  0.0625"), std::string::npos) << out;
  const std::string j = read_all(d.file("s.json"));
  EXPECT_NE(j.find("\"per_reference\""), std::string::npos);
  EXPECT_NE(j.find("\"weights\": \"faces\""), std::string::npos);
  test::write_text(d.file("short.txt"), "0\n1\n");
  EXPECT_EQ(run_cli("score " + d.file("p.txt") + " " + d.file("short.txt"), out), 1) << "label counts differ";
  EXPECT_EQ(run_cli("score " + d.file("p.txt"), out), 2) << "no reference";
}

}  // namespace
}  // namespace basin
