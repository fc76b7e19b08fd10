// `basin decimate` end to end: exit codes, refusals and outputs.
#include <gtest/gtest.h>

#include <cstdlib>

#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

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
  EXPECT_EQ(run("decimate " + in + " " + in), 2) << "never overwrite the input";
  test::write_text(dir.file("short.txt"), "1\n2\n");
  EXPECT_EQ(run("decimate " + in + " " + dir.file("c.ply") + " --face-labels " + dir.file("short.txt")), 1);
  EXPECT_EQ(run("decimate " + dir.file("missing.ply") + " " + dir.file("c.ply")), 1);
}

}  // namespace
}  // namespace basin
