// SIGKILL during a large write leaves either the old output or the complete new one, never a partial file:
// outputs are written to a temporary beside the target and renamed over it. A temporary a kill leaves behind
// is named ".<stem>.tmp<8 hex digits><ext>", never the output's name, and `basin batch` removes those of its
// outputs when it next runs.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <functional>
#include <regex>

#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "process_helpers.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

namespace fs = std::filesystem;
using test::read_bytes;

/// About 200,000 faces: an ASCII PLY of it takes a good fraction of a second to write. Built once.
const Mesh& large_mesh() {
  static const Mesh mesh = make_sphere(test::irregular(130, 5)).mesh;
  return mesh;
}

/// The temporaries save_mesh leaves for `out_name` (".stem.tmpXXXXXXXX.ext") in `dir`; fails on any other
/// entry than these and `out_name`.
std::vector<std::string> temporaries(const std::string& dir, const std::string& out_name) {
  const fs::path p(out_name);
  const std::regex temp("\\." + p.stem().string() + "\\.tmp[0-9a-f]{8}\\" + p.extension().string());
  std::vector<std::string> found;
  for (const std::string& f : test::list_dir(dir)) {
    if (f == out_name) continue;
    EXPECT_TRUE(std::regex_match(f, temp)) << f << ": an unexpected file beside the output";
    found.push_back(f);
  }
  return found;
}

struct KillOutcome {
  bool old_file = false, new_file = false, temp_left = false;
};

/// Writes `old_bytes` to DIR/out, starts `start()` (a process writing DIR/out), waits until its temporary
/// appears, lets it run `delay_s` longer, SIGKILLs it, and checks that DIR/out is the old or the new file.
KillOutcome kill_during_write(const std::string& dir, const std::string& out_name, const std::string& old_bytes,
                              const std::string& new_bytes, const std::function<pid_t()>& start, double delay_s) {
  const std::string out = dir + "/" + out_name;
  test::write_text(out, old_bytes);
  const pid_t pid = start();
  EXPECT_GT(pid, 0);
  int status = 0;
  bool exited = false;
  // Poll for the temporary (or the end of the process, if it wrote faster than the poll).
  for (double t0 = test::now_s(); test::now_s() - t0 < 300;) {
    if (!temporaries(dir, out_name).empty()) break;
    if ((exited = test::exited(pid, &status))) break;
    test::sleep_ms(0.5);
  }
  if (!exited) {
    test::sleep_ms(delay_s * 1000);
    kill(pid, SIGKILL);
    test::wait_for(pid);
  }
  KillOutcome k;
  const std::string now = read_bytes(out);
  k.old_file = now == old_bytes;
  k.new_file = now == new_bytes;
  EXPECT_TRUE(k.old_file || k.new_file) << out << ": " << now.size() << " bytes, neither the old file ("
                                        << old_bytes.size() << ") nor the new one (" << new_bytes.size() << ")";
  if (k.new_file) {
    EXPECT_GT(load_mesh(out).mesh.n_faces(), 100000u);
  }
  for (const std::string& t : temporaries(dir, out_name)) {
    k.temp_left = true;
    fs::remove(dir + "/" + t);
  }
  return k;
}

/// Kills the writer at fractions of the write's duration (measured by one complete run, which also gives the
/// new file), retried a few rounds until at least one kill landed inside the write.
void check_kills(const std::string& dir, const std::string& out_name, const std::function<pid_t()>& start,
                 const std::vector<double>& fractions) {
  const std::string out = dir + "/" + out_name;
  const std::string old_bytes = "# the previous output\n";
  test::write_text(out, old_bytes);
  // The complete run: when the temporary appears and when it is renamed into place.
  const pid_t pid = start();
  ASSERT_GT(pid, 0);
  double appeared = 0, renamed = 0;
  int status = 0;
  while (!test::exited(pid, &status)) {
    const bool temp = !temporaries(dir, out_name).empty();
    if (temp && appeared == 0) appeared = test::now_s();
    if (!temp && appeared > 0 && renamed == 0) renamed = test::now_s();
    test::sleep_ms(0.5);
  }
  ASSERT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
  const std::string new_bytes = read_bytes(out);
  ASSERT_NE(new_bytes, old_bytes);
  const double write_s = appeared > 0 && renamed > appeared ? renamed - appeared : 0.2;
  ASSERT_GT(load_mesh(out).mesh.n_faces(), 100000u);

  int mid_write = 0, olds = 0;
  for (int round = 0; round < 3 && mid_write == 0; ++round) {
    for (double f : fractions) {
      const KillOutcome k = kill_during_write(dir, out_name, old_bytes, new_bytes, start, f * write_s);
      mid_write += k.old_file && k.temp_left;
      olds += k.old_file;
    }
  }
  EXPECT_GT(mid_write, 0) << "no kill landed inside the write (" << write_s << " s)";
  std::cerr << out_name << ": write " << write_s << " s; " << mid_write << " kills inside the write, "
                    << olds << " left the old file\n";
}

TEST(Kill, SaveMeshKilledAnywhereLeavesTheOldOrTheNewFile) {
  test::TempDir dir;
  const Mesh& mesh = large_mesh();
  // A forked copy of this process does nothing but the write, so the kills spread over the write itself.
  auto start = [&] {
    const pid_t pid = fork();
    if (pid == 0) {
      try {
        save_mesh(mesh, dir.file("out.ply"));
      } catch (...) {
        _exit(1);
      }
      _exit(0);
    }
    return pid;
  };
  check_kills(dir.path.string(), "out.ply", start, {0.0, 0.3, 0.6, 0.9});
}

TEST(Kill, DecimateKilledAnywhereLeavesTheOldOrTheNewFile) {
  test::TempDir dir;
  fs::create_directories(dir.path / "out");
  SaveOptions binary;
  binary.binary = true;
  save_mesh(large_mesh(), dir.file("large.ply"), binary);
  auto start = [&] {
    return test::spawn_cli({"decimate", dir.file("large.ply"), dir.file("out/out.ply"), "--ratio", "1", "-q"});
  };
  check_kills(dir.file("out"), "out.ply", start, {0.0, 0.5});
  // Killed before it writes anything: the old file.
  const std::string old_bytes = "# old\n";
  test::write_text(dir.file("out/out.ply"), old_bytes);
  const pid_t pid = start();
  test::sleep_ms(20);
  kill(pid, SIGKILL);
  test::wait_for(pid);
  EXPECT_EQ(read_bytes(dir.file("out/out.ply")), old_bytes);
}

TEST(Kill, BatchRemovesTheTemporariesOfItsOutputs) {
  test::TempDir dir;
  fs::create_directories(dir.path / "in");
  fs::create_directories(dir.path / "out/in");
  fs::create_directories(dir.path / "out/.basin-batch/in");
  save_mesh(make_cube().mesh, dir.file("in/part.ply"));
  test::write_text(dir.file("list.txt"), "in/part.ply\n");
  // What a killed writer leaves beside the output (the input's folder mirrored) and beside its record (and a
  // temporary of a file the batch does not write, which stays).
  test::write_text(dir.file("out/in/.part.tmp0badf00d.ply"), "ply\nformat ascii 1.0\n");
  test::write_text(dir.file("out/in/.other.tmp0badf00d.ply"), "ply\n");
  test::write_text(dir.file("out/.basin-batch/in/.part.ply.tmp0badf00d.done"), "basin");
  ASSERT_EQ(test::run_cli("batch " + dir.file("list.txt") + " --out-dir " + dir.file("out") + " -q"), 0);
  EXPECT_EQ(test::list_dir(dir.file("out")), (std::vector<std::string>{".basin-batch", "batch.csv", "in"}));
  EXPECT_EQ(test::list_dir(dir.file("out/in")),
            (std::vector<std::string>{".other.tmp0badf00d.ply", "part.ply"}));
  EXPECT_EQ(test::list_dir(dir.file("out/.basin-batch/in")), std::vector<std::string>{"part.ply.done"});
}

}  // namespace
}  // namespace basin
