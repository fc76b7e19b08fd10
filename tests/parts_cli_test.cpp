// `basin segment --mode parts`, `basin extract --mode parts` and `basin score` as a user meets them.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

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

/// Writes the prediction of score_test.cpp's four-face example ({0, 0 | 1, 1}, to p.txt) and `refs` (to
/// r1.txt, r2.txt, ...); returns `score` with those files as its arguments.
std::string score_example(const test::TempDir& d, const std::vector<std::string>& refs) {
  test::write_text(d.file("p.txt"), "0\n0\n1\n1\n");
  std::string args = "score " + d.file("p.txt");
  for (size_t i = 0; i < refs.size(); ++i) {
    const std::string path = d.file("r" + std::to_string(i + 1) + ".txt");
    test::write_text(path, refs[i]);
    args += " " + path;
  }
  return args;
}

TEST(PartsCli, ScoreTableAndJson) {
  test::TempDir d;
  std::string out;
  ASSERT_EQ(run_cli(score_example(d, {"5\n5\n7\n7\n", "0\n0\n0\n1\n"}) + " --json " + d.file("s.json"), out),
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

// --mesh weighs each face by its area: four separate triangles of areas 1, 1, 2 and 1 give the area-weighted
// scores worked out in score_test.cpp (Score.AreaWeighted), not the face-count ones above.
TEST(PartsCli, ScoreMeshWeighsFacesByArea) {
  test::TempDir d;
  std::string obj;
  for (int f = 0; f < 4; ++f) {
    const std::string z = " " + std::to_string(f) + "\n", h = f == 2 ? "2" : "1";
    obj += "v 0 0" + z + "v 2 0" + z + "v 0 " + h + z;
    obj += "f " + std::to_string(3 * f + 1) + " " + std::to_string(3 * f + 2) + " " +
           std::to_string(3 * f + 3) + "\n";
  }
  test::write_text(d.file("four.obj"), obj);
  const std::string score = score_example(d, {"0\n0\n0\n1\n"});
  std::string out;
  ASSERT_EQ(run_cli(score + " --mesh " + d.file("four.obj") + " --json " + d.file("s.json"), out), 0);
  EXPECT_NE(out.find("weighted by face area"), std::string::npos) << out;
  EXPECT_NE(out.find("rand-index-error     0.6667"), std::string::npos) << out;
  EXPECT_NE(out.find("gce                  0.2667"), std::string::npos) << out;
  const nlohmann::json j = nlohmann::json::parse(read_all(d.file("s.json")));
  EXPECT_EQ(j["weights"], "area");
  EXPECT_EQ(j["mesh"], d.file("four.obj"));
  EXPECT_NEAR(j["mean"]["rand_index_error"].get<double>(), 2.0 / 3, 1e-12);
  EXPECT_NEAR(j["mean"]["hamming_rm"].get<double>(), 0.4, 1e-12);
  EXPECT_NEAR(j["mean"]["hamming_rf"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(j["mean"]["gce"].get<double>(), 4.0 / 15, 1e-12);
  EXPECT_NEAR(j["mean"]["lce"].get<double>(), 2.0 / 15, 1e-12);
  // Without --mesh the same labels count faces alike (Score.FourFaceExample).
  ASSERT_EQ(run_cli(score, out), 0);
  EXPECT_NE(out.find("rand-index-error     0.5000"), std::string::npos) << out;
  // A mesh whose face count is not the labels'.
  test::write_text(d.file("one.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(run_cli(score + " --mesh " + d.file("one.obj"), out), 1);
}

}  // namespace
}  // namespace basin
