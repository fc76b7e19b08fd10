// `basin decimate` end to end: exit codes, refusals and outputs.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

std::string bytes_of(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), {});
}

int run(const std::string& args) {
  const int status = std::system((std::string(BASIN_CLI) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(DecimateCli, ReducesKeepsBoundariesAndRefusesBadInput) {
  test::TempDir dir;
  ShapeOptions so;
  so.density = 12;
  so.irregular = true;
  const std::string in = dir.file("part.ply");
  save_mesh(make_cad_part(so).mesh, in);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("a.ply") + " --preserve-boundaries --ratio 0.2 --write-labels " +
                dir.file("l.txt") + " --json " + dir.file("r.json")),
            0);
  const LoadedMesh out = load_mesh(dir.file("a.ply"));
  EXPECT_EQ(read_labels(dir.file("l.txt")).size(), out.mesh.n_faces());
  EXPECT_EQ(run("decimate " + in + " " + dir.file("b.ply") + " --preserve-boundaries=lock --faces 100 -q"), 0);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --ratio 0"), 2);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --ratio 1.5"), 2);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --max-error -1"), 2);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --preserve-boundaries=keep"), 2);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --preserve-boundaries --curve-tolerance -0.1"), 2);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --preserve-boundaries --curve-tolerance nan"), 2);
  EXPECT_FALSE(std::filesystem::exists(dir.file("c.ply")));
  // Every boundary collapse held back (0) is a different, valid run.
  EXPECT_EQ(run("decimate " + in + " " + dir.file("t0.ply") + " --preserve-boundaries --ratio 0.2 -q --curve-tolerance 0"), 0);
  EXPECT_EQ(load_mesh(dir.file("t0.ply")).mesh.n_faces(), out.mesh.n_faces());
  EXPECT_EQ(run("decimate " + in + " " + in), 2) << "never overwrite the input";
  test::write_text(dir.file("short.txt"), "1\n2\n");
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --face-labels " + dir.file("short.txt")), 1);
  EXPECT_EQ(run("decimate " + dir.file("missing.ply") + " " + dir.file("c.ply")), 1);
}

// Segmenting for decimation crease-merges the regions by default: a torus's two smooth-bordered regions become
// one (so nothing is kept as a boundary); --keep-smooth-boundaries decimates with the segmentation as it is.
// The output is the same for any --threads.
TEST(DecimateCli, CreaseMergeAndThreads) {
  test::TempDir dir;
  ShapeOptions so;
  so.density = 24;
  so.irregular = true;
  const std::string in = dir.file("torus.ply");
  save_mesh(make_torus(so).mesh, in);
  const std::string common = " --preserve-boundaries --ratio 0.1 -q --write-labels ";
  ASSERT_EQ(run("decimate " + in + " " + dir.file("m.ply") + common + dir.file("m.txt")), 0);
  ASSERT_EQ(run("decimate " + in + " " + dir.file("k.ply") + common + dir.file("k.txt") + " --keep-smooth-boundaries"),
            0);
  const std::vector<int> merged = read_labels(dir.file("m.txt")), kept = read_labels(dir.file("k.txt"));
  EXPECT_EQ(test::distinct(std::vector<int32_t>(merged.begin(), merged.end())), 1u);
  EXPECT_EQ(test::distinct(std::vector<int32_t>(kept.begin(), kept.end())), 2u);
  ASSERT_EQ(run("decimate " + in + " " + dir.file("t1.ply") + " --threads 1 -q"), 0);
  ASSERT_EQ(run("decimate " + in + " " + dir.file("t3.ply") + " --threads 3 -q"), 0);
  EXPECT_EQ(bytes_of(dir.file("t1.ply")), bytes_of(dir.file("t3.ply")));
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --threads -1"), 2);
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --crease-fraction 2 --preserve-boundaries"), 2);
}

}  // namespace
}  // namespace basin
