// `basin batch` end to end: one bad file fails alone, a killed run resumes without redoing finished files,
// changed options or inputs are redone, and the outputs do not depend on -j.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <filesystem>
#include <iostream>
#include <map>

#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "process_helpers.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

namespace fs = std::filesystem;
using test::read_bytes;
using test::run_cli;

/// One row of batch.csv, by column name.
using Row = std::map<std::string, std::string>;

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> fields{""};
  bool quoted = false;
  for (size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted && c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
      fields.back() += '"';
      ++i;
    } else if (c == '"') {
      quoted = !quoted;
    } else if (c == ',' && !quoted) {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::vector<Row> read_csv(const std::string& path) {
  std::istringstream in(read_bytes(path));
  std::string line;
  std::getline(in, line);
  const std::vector<std::string> header = split_csv_line(line);
  EXPECT_EQ(line, "input,output,faces_in,faces_out,error,time_s,status,message");
  std::vector<Row> rows;
  while (std::getline(in, line)) {
    const std::vector<std::string> f = split_csv_line(line);
    EXPECT_EQ(f.size(), header.size()) << line;
    Row r;
    for (size_t i = 0; i < header.size() && i < f.size(); ++i) r[header[i]] = f[i];
    rows.push_back(r);
  }
  return rows;
}

size_t count_status(const std::vector<Row>& rows, const std::string& status) {
  return static_cast<size_t>(
      std::count_if(rows.begin(), rows.end(), [&](const Row& r) { return r.at("status") == status; }));
}

/// Small generated meshes in several formats, and the manifest listing them (relative to its folder).
struct Inputs {
  test::TempDir dir;
  std::vector<std::string> names;  ///< file names in dir/in
  std::vector<size_t> faces;
  std::string manifest;

  explicit Inputs(int density = 8) {
    fs::create_directories(dir.path / "in");
    const char* shapes[] = {"cube", "sphere", "torus", "cylinder", "cad-part", "sphere"};
    const char* formats[] = {"ply", "obj", "off", "ply", "obj", "stl"};
    std::string text = "# generated shapes\n\n";
    for (int i = 0; i < 6; ++i) {
      ShapeOptions o = test::irregular(density + i, 10 + i);
      const Shape s = make_shape(shapes[i], o);
      const std::string name = std::string(shapes[i]) + std::to_string(i) + "." + formats[i];
      save_mesh(s.mesh, dir.file("in/" + name));
      names.push_back(name);
      faces.push_back(s.mesh.n_faces());
      text += "in/" + name + "\n";
    }
    manifest = dir.file("manifest.txt");
    test::write_text(manifest, text);
  }
  std::string out(const std::string& sub, const std::string& name) const {
    return dir.file(sub + "/" + name);
  }
  /// The output of input `name` in batch folder `sub`: the manifest's folder mirrored, so sub/in/name.
  std::string output(const std::string& sub, const std::string& name) const {
    return dir.file(sub + "/in/" + name);
  }
};

std::string batch(const Inputs& in, const std::string& out_dir, const std::string& flags) {
  return "batch " + in.manifest + " --out-dir " + in.dir.file(out_dir) + " " + flags;
}

// A manifest a Windows editor saved starts with a UTF-8 byte-order mark: its first entry is the file named,
// not one whose name begins with three invisible bytes ("no such file").
TEST(Batch, AManifestsByteOrderMarkIsNoPartOfTheFirstName) {
  Inputs in;
  test::write_text(in.manifest, "\xEF\xBB\xBFin/" + in.names[0] + "\nin/" + in.names[1] + "\n");
  EXPECT_EQ(run_cli(batch(in, "out", "--ratio 0.5 -q")), 0);
  const std::vector<Row> rows = read_csv(in.out("out", "batch.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "ok") << rows[0].at("message");
  EXPECT_EQ(rows[0].at("input"), in.dir.file("in/" + in.names[0]));
}

// A file listed twice is done once; the second listing fails, and its row names the file the first writes
// (it had none, and with --lods the bogus "_LOD2").
TEST(Batch, AFileListedTwiceIsDoneOnceAndItsSecondRowNamesTheOutput) {
  Inputs in;
  test::write_text(in.manifest, "in/" + in.names[0] + "\nin/" + in.names[1] + "\nin/" + in.names[0] + "\n");
  for (const std::string& flags : {std::string("--ratio 0.5"), std::string("--lods 0.5,0.2")}) {
    EXPECT_EQ(run_cli(batch(in, "out", flags + " -q --force")), 1) << flags;
    const std::vector<Row> rows = read_csv(in.out("out", "batch.csv"));
    ASSERT_EQ(rows.size(), 3u);
    EXPECT_EQ(rows[0].at("status"), "ok");
    EXPECT_EQ(rows[2].at("status"), "failed");
    EXPECT_NE(rows[2].at("message").find("listed twice in the manifest (first on line 1)"), std::string::npos);
    EXPECT_EQ(rows[2].at("output"), rows[0].at("output")) << flags;
  }
}

TEST(Batch, BadFilesFailAloneAndTheRestIsDone) {
  Inputs in;
  // A truncated binary PLY (half its bytes) and a file that does not exist, in the middle of the list.
  SaveOptions binary;
  binary.binary = true;
  save_mesh(make_cube().mesh, in.dir.file("in/whole.ply"), binary);
  const std::string whole = read_bytes(in.dir.file("in/whole.ply"));
  test::write_text(in.dir.file("in/truncated.ply"), whole.substr(0, whole.size() / 2));
  std::string text = read_bytes(in.manifest);
  const size_t third = text.find("in/", text.find("in/", text.find("in/") + 1) + 1);
  text.insert(third, "in/truncated.ply\n  in/missing.obj  \n");
  test::write_text(in.manifest, text);

  EXPECT_EQ(run_cli(batch(in, "out", "--ratio 0.25")), 1) << "a failed file makes the exit code 1";
  const std::vector<Row> rows = read_csv(in.out("out", "batch.csv"));
  ASSERT_EQ(rows.size(), in.names.size() + 2);
  EXPECT_EQ(rows[2].at("input"), in.dir.file("in/truncated.ply")) << "relative to the manifest's folder";
  EXPECT_EQ(rows[2].at("status"), "failed");
  EXPECT_NE(rows[2].at("message").find("truncated.ply"), std::string::npos) << rows[2].at("message");
  EXPECT_EQ(rows[3].at("status"), "failed");
  EXPECT_NE(rows[3].at("message").find("missing.obj: no such file"), std::string::npos)
      << rows[3].at("message");
  EXPECT_FALSE(fs::exists(in.output("out", "truncated.ply")));
  size_t k = 0;
  for (const Row& r : rows) {
    if (r.at("status") == "failed") continue;
    ASSERT_LT(k, in.names.size());
    EXPECT_EQ(r.at("status"), "ok") << r.at("input") << ": " << r.at("message");
    EXPECT_EQ(fs::path(r.at("input")).filename(), in.names[k]) << "rows in manifest order";
    EXPECT_EQ(std::stoul(r.at("faces_in")), in.faces[k]);
    const LoadedMesh out = load_mesh(r.at("output"));
    EXPECT_EQ(std::to_string(out.mesh.n_faces()), r.at("faces_out"));
    EXPECT_LE(out.mesh.n_faces(), in.faces[k] / 4 + 2);
    EXPECT_GE(std::stod(r.at("error")), 0.0);
    EXPECT_EQ(fs::path(r.at("output")).extension(), fs::path(in.names[k]).extension())
        << "keeps the input format";
    ++k;
  }
  EXPECT_EQ(k, in.names.size());
}

/// Output names (relative to the batch folder) of the finished files: those with a completion record.
std::vector<std::string> done_names(const std::string& out_dir) {
  std::vector<std::string> names;
  const fs::path state = out_dir + "/.basin-batch";
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(state, ec)) {
    const std::string f = e.path().filename().string();
    if (f.size() > 5 && f.compare(f.size() - 5, 5, ".done") == 0 && f[0] != '.') {
      const std::string name = e.path().lexically_relative(state).generic_string();
      names.push_back(name.substr(0, name.size() - 5));
    }
  }
  return names;
}

TEST(Batch, KilledRunResumesWithoutRedoingFinishedFiles) {
  Inputs in(14);
  ASSERT_EQ(run_cli(batch(in, "clean", "-q")), 0);
  const std::string out = in.dir.file("out");
  // Kill the batch (SIGKILL: no chance to clean up) once two files are finished.
  const pid_t pid = test::spawn_cli({"batch", in.manifest, "--out-dir", out, "-j", "1"});
  ASSERT_GT(pid, 0);
  int status = 0;
  bool finished = false;
  for (double t0 = test::now_s(); test::now_s() - t0 < 120;) {
    if (done_names(out).size() >= 2) break;
    if ((finished = test::exited(pid, &status))) break;
    test::sleep_ms(2);
  }
  if (!finished) {
    kill(pid, SIGKILL);
    status = test::wait_for(pid);
    EXPECT_TRUE(WIFSIGNALED(status));
  }
  test::sleep_ms(200);  // a worker dies with the batch; let it
  const std::vector<std::string> done = done_names(out);
  ASSERT_GE(done.size(), 2u);
  if (done.size() == in.names.size()) std::cerr << "the batch finished before the kill; resume is trivial\n";
  std::map<std::string, fs::file_time_type> mtimes;
  for (const std::string& n : done) mtimes[n] = fs::last_write_time(out + "/" + n);

  ASSERT_EQ(run_cli(batch(in, "out", "-j 2")), 0);
  const std::vector<Row> rows = read_csv(out + "/batch.csv");
  ASSERT_EQ(rows.size(), in.names.size());
  EXPECT_EQ(count_status(rows, "skipped"), done.size()) << "exactly the finished files are skipped";
  EXPECT_EQ(count_status(rows, "ok"), in.names.size() - done.size());
  for (const Row& r : rows) {
    if (r.at("status") == "skipped") {
      EXPECT_EQ(std::stoul(r.at("faces_in")), in.faces[&r - rows.data()])
          << "the summary comes from the record";
    }
  }
  for (const auto& [name, t] : mtimes)
    EXPECT_EQ(fs::last_write_time(out + "/" + name), t) << name << " was redone";
  for (const std::string& name : in.names) {
    EXPECT_EQ(read_bytes(in.output("out", name)), read_bytes(in.output("clean", name))) << name;
  }
  for (const std::string& folder : {out, out + "/in"}) {
    for (const std::string& f : test::list_dir(folder))
      EXPECT_EQ(f.find(".tmp"), std::string::npos) << folder << "/" << f << " left behind";
  }
}

TEST(Batch, ChangedOptionsOrInputsAreRedone) {
  Inputs in;
  const std::string out = in.dir.file("out");
  const std::string mirrored = out + "/in";  // the outputs: the manifest's folder in/ mirrored
  auto statuses = [&](const std::string& flags) {
    EXPECT_EQ(run_cli(batch(in, "out", flags)), 0) << flags;
    std::string s;
    for (const Row& r : read_csv(out + "/batch.csv")) s += r.at("status")[0];
    return s;
  };
  EXPECT_EQ(statuses("--ratio 0.3"), "oooooo");
  EXPECT_EQ(statuses("--ratio 0.3"), "ssssss");
  // A skipped row says what the run that made the output said: its stop and warnings.
  const std::string said = read_csv(out + "/batch.csv")[0].at("message");
  EXPECT_EQ(said.rfind("up to date; stop: target reached", 0), 0u) << said;
  EXPECT_EQ(statuses("-r 0.3"), "ssssss") << "the same options spelled otherwise";
  EXPECT_EQ(statuses("-r 0.30"), "ssssss") << "the same value written otherwise";
  EXPECT_EQ(statuses("--ratio 3e-1"), "ssssss");
  const std::string first = read_bytes(mirrored + "/" + in.names[0]);
  EXPECT_EQ(statuses("--ratio 0.2"), "oooooo") << "a changed option redoes every file";
  EXPECT_NE(read_bytes(mirrored + "/" + in.names[0]), first);
  EXPECT_EQ(statuses("--ratio 0.2 --placement endpoint"), "oooooo");
  EXPECT_EQ(statuses("--ratio 0.2"), "oooooo");
  // A changed input (new content, so new size and mtime), a deleted output and an output changed by hand.
  ShapeOptions o = test::irregular(5, 99);
  save_mesh(make_cube(o).mesh, in.dir.file("in/" + in.names[1]));
  fs::remove(mirrored + "/" + in.names[3]);
  test::write_text(mirrored + "/" + in.names[5], "solid x\nendsolid x\n");
  EXPECT_EQ(statuses("--ratio 0.2"), "sososo");
  EXPECT_EQ(statuses("--ratio 0.2 --force"), "oooooo");
  // An OBJ's material library and texture are what its output is made from too: changed, it is redone.
  const std::string obj = in.dir.file("in/" + in.names[1]);
  test::write_text(obj, "mtllib m.mtl\nusemtl skin\n" + read_bytes(obj));
  test::write_text(in.dir.file("in/m.mtl"), "newmtl skin\nKd 1 0 0\nmap_Kd skin.png\n");
  test::write_text(in.dir.file("in/skin.png"), "first");
  EXPECT_EQ(statuses("--ratio 0.2"), "sossss");
  EXPECT_EQ(statuses("--ratio 0.2"), "ssssss");
  test::write_text(in.dir.file("in/skin.png"), "second texture");
  EXPECT_EQ(statuses("--ratio 0.2"), "sossss") << "a changed texture";
  EXPECT_EQ(read_bytes(mirrored + "/skin.png"), "second texture");
  test::write_text(in.dir.file("in/m.mtl"), "newmtl skin\nKd 0 1 0\nmap_Kd skin.png\n");
  EXPECT_EQ(statuses("--ratio 0.2"), "sossss") << "a changed material library";
  // What a run wrote beside its output is part of it: the texture an OBJ output's library names, deleted
  // or changed, redoes the file (it was "up to date" with the asset broken).
  fs::remove(mirrored + "/skin.png");
  EXPECT_EQ(statuses("--ratio 0.2"), "sossss") << "the output's texture gone";
  EXPECT_EQ(read_bytes(mirrored + "/skin.png"), "second texture");
  test::write_text(mirrored + "/m.mtl", "junk\n");
  EXPECT_EQ(statuses("--ratio 0.2"), "sossss") << "the output's library changed";
  fs::remove(in.dir.file("in/skin.png"));
  EXPECT_EQ(statuses("--ratio 0.2"), "sossss") << "a texture gone";
  // And every LOD level, not the deepest alone.
  EXPECT_EQ(statuses("--lods 0.5,0.2"), "oooooo");
  const fs::path first_lod = fs::path(mirrored) / (fs::path(in.names[0]).stem().string() + "_LOD1" +
                                                   fs::path(in.names[0]).extension().string());
  ASSERT_TRUE(fs::exists(first_lod)) << first_lod;
  fs::remove(first_lod);
  EXPECT_EQ(statuses("--lods 0.5,0.2"), "osssss") << "a first LOD gone";
  EXPECT_TRUE(fs::exists(first_lod));
}

TEST(Batch, OutputsAreTheSameForAnyJobCountAndMatchDecimate) {
  Inputs in;
  // One mesh above the size where the library's passes run in parallel (20,000 elements), so -j 1 (two
  // OpenMP threads) and -j 2 (one per worker) take different paths through it.
  save_mesh(make_sphere(test::irregular(58, 3)).mesh, in.dir.file("in/large.ply"));
  test::write_text(in.manifest, read_bytes(in.manifest) + "in/large.ply\n");
  in.names.push_back("large.ply");
  const std::string flags = "--ratio 0.2 --preserve-boundaries -q";
  ASSERT_EQ(run_cli(batch(in, "j1", flags + " -j 1")), 0);
  ASSERT_EQ(run_cli(batch(in, "j2", flags + " -j 2")), 0);
  for (const std::string& name : in.names) {
    const std::string a = read_bytes(in.output("j1", name));
    EXPECT_FALSE(a.empty()) << name;
    EXPECT_EQ(a, read_bytes(in.output("j2", name))) << name << ": -j 1 and -j 2 (two runs) differ";
  }
  // The batch does what `basin decimate` does to each file.
  ASSERT_EQ(
      run_cli("decimate " + in.dir.file("in/" + in.names[0]) + " " + in.dir.file("single.ply") + " " + flags),
      0);
  EXPECT_EQ(read_bytes(in.dir.file("single.ply")), read_bytes(in.output("j1", in.names[0])));
}

TEST(Batch, SegmentsNamesCollisionsAndReadsStdin) {
  test::TempDir dir;
  for (const char* sub : {"a", "b", "c"}) fs::create_directories(dir.path / sub);
  save_mesh(make_cube(test::irregular(6, 1)).mesh, dir.file("a/part.obj"));
  save_mesh(make_sphere(test::irregular(6, 2)).mesh, dir.file("b/part.ply"));
  save_mesh(make_torus(test::irregular(6, 3)).mesh, dir.file("c/part.off"));
  save_mesh(make_cylinder(test::irregular(6, 4)).mesh, dir.file("c/part-2.stl"));
  // Read from stdin: relative to the working directory.
  test::write_text(dir.file("list.txt"), "a/part.obj\nb/part.ply\nc/part.off\nc/part-2.stl\n");
  const std::string cmd =
      "cd " + dir.path.string() + " && " + BASIN_CLI +
      " batch - --out-dir out --command segment --format ply -q < list.txt >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  const std::vector<Row> rows = read_csv(dir.file("out/batch.csv"));
  ASSERT_EQ(rows.size(), 4u);
  // Each output mirrors its input's folder (relative to the working directory, as the entries are).
  EXPECT_EQ(rows[0].at("output"), "out/a/part.ply");
  EXPECT_EQ(rows[1].at("output"), "out/b/part.ply");
  EXPECT_EQ(rows[2].at("output"), "out/c/part.ply");
  EXPECT_EQ(rows[3].at("output"), "out/c/part-2.ply");
  for (const Row& r : rows) {
    EXPECT_EQ(r.at("status"), "ok") << r.at("message");
    EXPECT_EQ(r.at("faces_in"), r.at("faces_out"));
    EXPECT_NE(r.at("message").find("regions"), std::string::npos) << r.at("message");
    EXPECT_EQ(load_mesh(dir.file(r.at("output"))).mesh.n_faces(), std::stoul(r.at("faces_in")));
  }
  EXPECT_EQ(rows[0].at("message"), "6 regions") << "the cube's six sides";
}

// Inputs of one file name in two folders (a/left.glb, b/left.glb) get the two folders under DIR, so which
// output is which is plain from the names, and an entry added to the manifest (first, another left.glb)
// renames none: the outputs already made are up to date under the names they had.
TEST(Batch, OutputsMirrorTheInputsFolders) {
  test::TempDir d;
  for (const char* sub : {"a", "b", "c", "lists"}) fs::create_directories(d.path / sub);
  save_mesh(make_cube(test::irregular(6, 1)).mesh, d.file("a/left.glb"));
  save_mesh(make_sphere(test::irregular(8, 2)).mesh, d.file("b/left.glb"));
  save_mesh(make_torus(test::irregular(8, 3)).mesh, d.file("c/left.glb"));
  test::write_text(d.file("m.txt"), "a/left.glb\nb/left.glb\n");
  const std::string out = d.file("out");
  const std::string flags = " -o " + out + " --ratio 0.5 -q";
  ASSERT_EQ(run_cli("batch " + d.file("m.txt") + flags), 0);
  std::vector<Row> rows = read_csv(out + "/batch.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("output"), out + "/a/left.glb");
  EXPECT_EQ(rows[1].at("output"), out + "/b/left.glb");
  for (const char* sub : {"a", "b"}) {
    const std::string single = d.file(std::string(sub) + "-single.glb");
    ASSERT_EQ(
        run_cli("decimate " + d.file(std::string(sub) + "/left.glb") + " " + single + " --ratio 0.5 -q"), 0);
    EXPECT_EQ(read_bytes(out + "/" + sub + "/left.glb"), read_bytes(single))
        << sub << ": the work of its input";
  }
  EXPECT_FALSE(fs::exists(out + "/left.glb"));
  EXPECT_FALSE(fs::exists(out + "/left-2.glb"));

  test::write_text(d.file("m.txt"), "c/left.glb\na/left.glb\nb/left.glb\n");
  ASSERT_EQ(run_cli("batch " + d.file("m.txt") + flags), 0);
  rows = read_csv(out + "/batch.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].at("output"), out + "/c/left.glb");
  EXPECT_EQ(rows[0].at("status"), "ok");
  EXPECT_EQ(rows[1].at("output"), out + "/a/left.glb");
  EXPECT_EQ(rows[1].at("status"), "skipped") << "an added entry renames no output";
  EXPECT_EQ(rows[2].at("status"), "skipped");

  // Relative to the manifest's folder; an input outside it keeps its whole absolute path under DIR.
  test::write_text(d.file("lists/m.txt"), "../a/left.glb\n" + d.file("b/left.glb") + "\n");
  const std::string elsewhere = d.file("out2");
  ASSERT_EQ(run_cli("batch " + d.file("lists/m.txt") + " -o " + elsewhere + " --ratio 0.5 -q"), 0);
  rows = read_csv(elsewhere + "/batch.csv");
  ASSERT_EQ(rows.size(), 2u);
  for (size_t i = 0; i < rows.size(); ++i) {
    const fs::path input = fs::absolute(d.file(i == 0 ? "a/left.glb" : "b/left.glb")).lexically_normal();
    EXPECT_EQ(rows[i].at("output"), (fs::path(elsewhere) / input.relative_path()).string());
    EXPECT_EQ(read_bytes(rows[i].at("output")), read_bytes(out + (i == 0 ? "/a/left.glb" : "/b/left.glb")));
  }

  // Two inputs that would write one file (--format glb turns a/left.obj into a/left.glb too): the first
  // listed writes it, the later fails and says why; neither takes another name.
  save_mesh(make_cube(test::irregular(5, 4)).mesh, d.file("a/left.obj"));
  test::write_text(d.file("m.txt"), "a/left.obj\na/left.glb\n");
  EXPECT_EQ(run_cli("batch " + d.file("m.txt") + " -o " + d.file("out3") + " --format glb --ratio 0.5 -q"),
            1);
  rows = read_csv(d.file("out3/batch.csv"));
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].at("status"), "ok");
  EXPECT_EQ(rows[1].at("status"), "failed");
  EXPECT_EQ(rows[1].at("output"), rows[0].at("output"));
  EXPECT_NE(rows[1].at("message").find("is that of manifest line 1"), std::string::npos)
      << rows[1].at("message");
  EXPECT_EQ(test::list_dir(d.file("out3/a")), std::vector<std::string>{"left.glb"});
}

TEST(Batch, TheSlurmExampleDoesTheSameWork) {
  Inputs in(5);
  ASSERT_EQ(run_cli(batch(in, "batch", "--ratio 0.3 -q")), 0);
  // Task 3 of the array: the third entry of the manifest (comments and blank lines do not count).
  const std::string cmd = "SLURM_ARRAY_TASK_ID=3 BASIN=" + std::string(BASIN_CLI) + " " + BASIN_SOURCE_DIR +
                          "/examples/slurm-batch.sh " + in.manifest + " " + in.dir.file("slurm") +
                          " --ratio 0.3 >/dev/null 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0);
  EXPECT_EQ(test::list_dir(in.dir.file("slurm/in")),
            (std::vector<std::string>{in.names[2], in.names[2] + ".json"}));
  EXPECT_EQ(read_bytes(in.output("slurm", in.names[2])), read_bytes(in.output("batch", in.names[2])));
}

// One batch per output folder: while another process holds DIR/.basin-batch/lock, a batch refuses (exit 1,
// saying why) before it writes anything; once the lock is free the same batch runs.
TEST(Batch, RefusesAFolderAnotherBatchHoldsTheLockOf) {
  Inputs in(4);
  const std::string out = in.dir.file("out");
  fs::create_directories(out + "/.basin-batch");
  const int fd = ::open((out + "/.basin-batch/lock").c_str(), O_RDWR | O_CREAT, 0644);
  ASSERT_GE(fd, 0);
  ASSERT_EQ(::flock(fd, LOCK_EX | LOCK_NB), 0);
  std::string err;
  EXPECT_EQ(run_cli(batch(in, "out", "-q"), &err), 1);
  EXPECT_NE(err.find("another basin batch is writing to this folder"), std::string::npos) << err;
  EXPECT_EQ(test::list_dir(out), std::vector<std::string>{".basin-batch"}) << "no output, no batch.csv";
  EXPECT_EQ(test::list_dir(out + "/.basin-batch"), std::vector<std::string>{"lock"});
  ::close(fd);
  ASSERT_EQ(run_cli(batch(in, "out", "-q")), 0);
  EXPECT_EQ(count_status(read_csv(out + "/batch.csv"), "ok"), in.names.size());
}

// A worker that dies (here SIGKILLed while it reads a large mesh) fails its file alone: batch.csv says how
// it died, the other files are done, and the exit code is 1. The next run redoes that file only.
TEST(Batch, AKilledWorkerFailsItsFileAndTheRestIsDone) {
  Inputs in;
  save_mesh(make_sphere(test::irregular(60, 3)).mesh, in.dir.file("in/large.ply"));
  test::write_text(in.manifest, "in/large.ply\n" + read_bytes(in.manifest));
  const std::string out = in.dir.file("out");
  const pid_t pid = test::spawn_cli({"batch", in.manifest, "--out-dir", out, "-j", "1", "-q"});
  ASSERT_GT(pid, 0);
  // With -j 1 the first worker is the large file's.
  pid_t worker = -1;
  int status = 0;
  bool finished = false;
  for (double t0 = test::now_s(); worker < 0 && !finished && test::now_s() - t0 < 60;) {
    const std::vector<pid_t> children = test::children_of(pid);
    if (!children.empty()) worker = children.front();
    finished = worker < 0 && test::exited(pid, &status);
    test::sleep_ms(0.2);
  }
  ASSERT_GT(worker, 0) << "no worker seen";
  ASSERT_EQ(kill(worker, SIGKILL), 0);
  status = test::wait_for(pid);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 1) << "a failed file makes the exit code 1";
  const std::vector<Row> rows = read_csv(out + "/batch.csv");
  ASSERT_EQ(rows.size(), in.names.size() + 1);
  EXPECT_EQ(rows[0].at("input"), in.dir.file("in/large.ply"));
  EXPECT_EQ(rows[0].at("status"), "failed");
  EXPECT_NE(rows[0].at("message").find("large.ply: worker killed by signal 9"), std::string::npos)
      << rows[0].at("message");
  EXPECT_EQ(count_status(rows, "ok"), in.names.size()) << "every other file is done";
  EXPECT_FALSE(fs::exists(out + "/.basin-batch/in/large.ply.done"));

  ASSERT_EQ(run_cli(batch(in, "out", "-q")), 0);
  const std::vector<Row> again = read_csv(out + "/batch.csv");
  ASSERT_EQ(again.size(), rows.size());
  EXPECT_EQ(again[0].at("status"), "ok");
  EXPECT_EQ(count_status(again, "skipped"), in.names.size());
}

TEST(Batch, RefusesBadUsageAndBadManifests) {
  Inputs in(4);
  EXPECT_EQ(run_cli(batch(in, "out", "--command simplify")), 2);
  EXPECT_EQ(run_cli(batch(in, "out", "--command segment --ratio 0.5")), 2) << "a decimate flag for segment";
  EXPECT_EQ(run_cli(batch(in, "out", "-j -1")), 2);
  EXPECT_EQ(run_cli(batch(in, "out", "--ratio 2")), 2);
  EXPECT_EQ(run_cli(batch(in, "out", "--format xyz")), 2);
  EXPECT_EQ(run_cli("batch " + in.dir.file("none.txt") + " --out-dir " + in.dir.file("out")), 1);
  EXPECT_EQ(run_cli("batch " + in.manifest), 2) << "--out-dir is required";
  test::write_text(in.dir.file("file"), "x");
  EXPECT_EQ(run_cli("batch " + in.manifest + " --out-dir " + in.dir.file("file")), 2);
  EXPECT_FALSE(fs::exists(in.dir.file("out"))) << "nothing written on bad usage";
  // The output folder is the manifest's: each output would overwrite its input, and fails alone.
  EXPECT_EQ(run_cli("batch " + in.manifest + " --out-dir " + in.dir.path.string() + " -q"), 1);
  for (const Row& r : read_csv(in.dir.file("batch.csv"))) {
    EXPECT_EQ(r.at("status"), "failed");
    EXPECT_NE(r.at("message").find("refusing to overwrite the input"), std::string::npos) << r.at("message");
  }
}

// An output that is another entry's input (x/part.obj mirrored to out/x/part.glb by --format, and that file
// listed too) is refused before any work, for every job count: the input is never overwritten, and the
// entry that reads it reads the file the user gave.
TEST(Batch, AnOutputThatIsAnotherEntrysInputIsRefused) {
  for (const char* jobs : {"-j 1", "-j 2"}) {
    test::TempDir d;
    fs::create_directories(d.path / "x");
    fs::create_directories(d.path / "out/x");
    save_mesh(make_cube(test::irregular(6, 3)).mesh, d.file("x/part.obj"));
    save_mesh(make_sphere(test::irregular(8, 4)).mesh, d.file("out/x/part.glb"));
    const std::string original = read_bytes(d.file("out/x/part.glb"));
    test::write_text(d.file("m.txt"), "x/part.obj\nout/x/part.glb\n");
    EXPECT_EQ(
        run_cli("batch " + d.file("m.txt") + " -o " + d.file("out") + " --format glb --ratio 0.5 " + jobs),
        1);
    EXPECT_EQ(read_bytes(d.file("out/x/part.glb")), original) << jobs;
    const std::vector<Row> rows = read_csv(d.file("out/batch.csv"));
    ASSERT_EQ(rows.size(), 2u);
    EXPECT_EQ(rows[0].at("status"), "failed");
    EXPECT_NE(rows[0].at("message").find("refusing to overwrite the input of manifest line 2"), std::string::npos)
        << rows[0].at("message");
    EXPECT_EQ(rows[1].at("status"), "ok");
    EXPECT_EQ(rows[1].at("output"), d.file("out/out/x/part.glb"));
    EXPECT_EQ(rows[1].at("faces_in"), std::to_string(load_mesh(d.file("out/x/part.glb")).mesh.n_faces()));
  }
}

// A row said a file stopped short or lost parts in words of its own, and nothing of texture seams given up
// or of borders pinning the mesh: it now carries each warning `basin decimate` prints for the file, the same
// text, and a skipped row repeats them.
TEST(Batch, ARowCarriesTheWarningsDecimatePrints) {
  test::TempDir dir;
  save_mesh(test::tiled_sheet(50), dir.file("tiles.ply"));
  save_mesh(make_shape("sphere", test::irregular(8, 3)).mesh, dir.file("sphere.ply"));
  test::write_text(dir.file("manifest.txt"), "tiles.ply\nsphere.ply\n");
  for (const std::string flags : {"--faces 50 --keep-borders=false --remove-parts=false", "--faces 50",
                                  "--lods 0.5,0.05 --keep-borders=false --remove-parts=false"}) {
    std::vector<std::string> rows_said;
    for (const char* pass : {"ok", "skipped"}) {
      ASSERT_EQ(run_cli("batch " + dir.file("manifest.txt") + " --out-dir " + dir.file("out") + " " + flags),
                0)
          << flags;
      const std::vector<Row> rows = read_csv(dir.file("out/batch.csv"));
      ASSERT_EQ(rows.size(), 2u);
      for (size_t i = 0; i < rows.size(); ++i) {
        EXPECT_EQ(rows[i].at("status"), pass) << flags << ": " << rows[i].at("message");
        std::string said = rows[i].at("message");
        if (std::string(pass) == "skipped") {
          ASSERT_EQ(said.rfind("up to date; ", 0), 0u) << said;
          said.erase(0, 12);
          EXPECT_EQ(said, rows_said[i]) << "a skipped row says what the run said";
        } else {
          rows_said.push_back(said);
        }
      }
    }
    for (size_t i = 0; i < 2; ++i) {
      const std::string name = i == 0 ? "tiles.ply" : "sphere.ply";
      std::string err;
      ASSERT_EQ(run_cli("decimate " + dir.file(name) + " " + dir.file("single.ply") + " " + flags, &err), 0);
      std::string expected;
      for (const std::string& w : test::warnings_printed(err)) expected += "; warning: " + w;
      const std::string& said = rows_said[i];
      const size_t first = said.find("; warning: ");
      EXPECT_EQ(first == std::string::npos ? "" : said.substr(first), expected) << flags << ": " << name;
      if (i == 0) {
        EXPECT_NE(expected, "") << flags << ": the tiles stop short";
      }
    }
  }
}

}  // namespace
}  // namespace basin
