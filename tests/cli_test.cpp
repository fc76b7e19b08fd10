// The basin CLI as a user meets it: exit codes, one-line errors naming the file, outputs, no overwrite.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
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

size_t lines(const std::string& s) {
  return static_cast<size_t>(std::count(s.begin(), s.end(), '\n'));
}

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
  for (const std::string& args : {std::string(""), std::string("frobnicate"), "segment " + in,
                                  "segment " + in + " " + d.file("o.ply") + " --bogus",
                                  "segment " + in + " " + d.file("o.ply") + " --threshold -1",
                                  "segment " + in + " " + d.file("o.ply") + " --height wobbly",
                                  "segment " + in + " " + d.file("o.ply") + " --graph tree",
                                  "segment " + in + " " + d.file("o.ply") + " --flat 3",
                                  "segment " + in + " " + d.file("o.ply") + " --regions -2",
                                  "segment " + in + " " + d.file("o.ply") + " --smooth -1",
                                  // A boolean flag's value that is no truth value (it aborted: CLI11's
                                  // conversion threw past its own handling).
                                  "decimate " + in + " " + d.file("o.ply") + " --keep-borders=maybe",
                                  "decimate " + in + " " + d.file("o.ply") + " --absolute=x --max-error 0.1"}) {
    const CliRun r = basin_cli(args, d);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1u) << args << "\n" << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.ply"))) << args;
  }
  // A misspelt command is named as such, with the commands there are (it was "A subcommand is required").
  const CliRun typo = basin_cli("decimat " + in + " " + d.file("o.ply"), d);
  EXPECT_EQ(typo.code, 2);
  EXPECT_NE(typo.err.find("'decimat' is not a command (segment, decimate,"), std::string::npos) << typo.err;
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
  // A coordinate the loader takes and the segmentation's arithmetic cannot (beyond 1e150): the library's
  // error named no file. (The decimation alone works at a scale where it can: DecimateCli,
  // TinyAndHugeMeshes...)
  test::write_text(d.file("huge.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1e300\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  for (const char* flags : {" --preserve-boundaries"}) {
    const CliRun r = basin_cli("decimate " + d.file("huge.obj") + " " + d.file("o.ply") + flags + " -q", d);
    EXPECT_EQ(r.code, 1) << flags << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("basin: " + d.file("huge.obj") + ": ", 0), 0u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("o.ply")));
  }
}

// `basin decimate in.obj out.xyz` read and decimated the input, then failed to write (exit 1): an output
// whose name says no format it writes is bad usage, refused before the input is even read (a missing input
// would be exit 1), in one line naming the output and the formats there are.
TEST(Cli, AnOutputOfNoWritableFormatIsRefusedBeforeAnyWork) {
  test::TempDir d;
  const std::string in = make_input(d);
  const std::string missing = d.file("missing.obj");
  const std::string formats = "(writable: obj, off, ply, stl, gltf, glb)";
  for (const std::string& source : {in, missing}) {
    for (const std::string& out : {d.file("out.xyz"), d.file("out"), d.file("out.obj.bak")}) {
      for (const std::string& args :
           {"decimate " + source + " " + out, "decimate " + source + " " + out + " --lods 0.5,0.2",
            "segment " + source + " " + out}) {
        const CliRun r = basin_cli(args, d);
        EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
        EXPECT_EQ(lines(r.err), 1u) << r.err;
        EXPECT_EQ(r.err.rfind("basin: " + out + ": unknown output format '", 0), 0u) << r.err;
        EXPECT_NE(r.err.find(formats), std::string::npos) << r.err;
        EXPECT_FALSE(std::filesystem::exists(out)) << args;
        EXPECT_FALSE(std::filesystem::exists(d.file("out_LOD1.xyz"))) << args;
      }
    }
  }
  for (const std::string& args :
       {"extract " + missing + " --out-dir " + d.file("regions") + " --format xyz",
        "extract " + missing + " --out-dir " + d.file("regions") + " --format ../x.ply",
        "batch " + d.file("no-manifest.txt") + " --out-dir " + d.file("regions") + " --format xyz"}) {
    const CliRun r = basin_cli(args, d);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("basin: --format: unknown output format '", 0), 0u) << r.err;
    EXPECT_NE(r.err.find(args.substr(args.rfind(' ') + 1) + "'"), std::string::npos)
        << "names the value given";
    EXPECT_NE(r.err.find(formats), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(d.file("regions"))) << args;
  }
  // An extension of another case is the format all the same.
  EXPECT_EQ(basin_cli("decimate " + in + " " + d.file("o.PLY") + " -q --ratio 0.5", d).code, 0);
  EXPECT_EQ(load_mesh(d.file("o.PLY")).report.format, "ply");
  EXPECT_EQ(basin_cli("extract " + in + " --out-dir " + d.file("r") + " --format .OBJ -q", d).code, 0);
  EXPECT_FALSE(std::filesystem::is_empty(d.file("r")));
}

// A GLB renamed .obj was refused with the OBJ reader's error: the CLI reads it as the GLB it is, says so in a
// warning naming the file, and writes the format the output's name says.
TEST(Cli, AMisnamedInputIsReadAsItsContentWithAWarning) {
  test::TempDir d;
  const std::string glb = make_input(d, "part.glb");
  const std::string misnamed = d.file("part.obj");
  std::filesystem::copy_file(glb, misnamed);
  const CliRun r = basin_cli("decimate " + misnamed + " " + d.file("low.off") + " --ratio 0.5", d);
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(
      r.err.find("basin: " + misnamed + ": warning: content is GLB, not OBJ as its name says: read as GLB\n"),
      std::string::npos)
      << r.err;
  const LoadedMesh out = load_mesh(d.file("low.off"));
  EXPECT_EQ(out.report.format, "off");
  EXPECT_EQ(out.report.named_format, "");
  const size_t target = (load_mesh(glb).mesh.n_faces() + 1) / 2;  // the input's faces, decimated to half
  EXPECT_LE(out.mesh.n_faces(), target);
  EXPECT_GE(out.mesh.n_faces() + 2, target);
}

TEST(Cli, NeverOverwritesTheInput) {
  test::TempDir d;
  const std::string in = make_input(d, "part.ply");
  const auto before = std::filesystem::file_size(in);
  for (const std::string& args : std::initializer_list<std::string>{
           "segment " + in + " " + in, "segment " + in + " " + d.file("o.ply") + " --face-labels " + in,
           "segment " + in + " " + d.path.string() + "/../" + d.path.filename().string() + "/part.ply"}) {
    const CliRun r = basin_cli(args, d);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find("overwrite"), std::string::npos) << r.err;
    EXPECT_EQ(std::filesystem::file_size(in), before);
  }
}

// A side output named as the mesh output, or as another side output, would replace it: `--write-labels
// o.off` beside OUT o.off left a label file where the mesh was, with exit 0. Refused before any work.
TEST(Cli, NoOutputReplacesAnother) {
  test::TempDir d;
  const std::string in = make_input(d);
  const std::string o = d.file("o.off");
  for (const std::string& args : std::initializer_list<std::string>{
           "decimate " + in + " " + o + " --write-labels " + o, "decimate " + in + " " + o + " --json " + o,
           "decimate " + in + " " + o + " --lods 0.5,0.2 --write-labels " + o,
           "decimate " + in + " " + o + " --write-labels " + d.file("l.txt") + " --json " + d.file("l.txt"),
           "segment " + in + " " + o + " --face-labels " + d.file("f.txt") + " --vertex-labels " + d.file("f.txt"),
           "segment " + in + " " + o + " --json " + o}) {
    const CliRun r = basin_cli(args, d);
    EXPECT_EQ(r.code, 2) << args;
    EXPECT_NE(r.err.find("named as both"), std::string::npos) << r.err;
    EXPECT_EQ(lines(r.err), 1u) << r.err;
    EXPECT_FALSE(std::filesystem::exists(o)) << args;
    EXPECT_FALSE(std::filesystem::exists(d.file("o_LOD1.off"))) << args;
  }
  EXPECT_EQ(basin_cli("decimate " + in + " " + o + " --write-labels " + d.file("l.txt") + " --json " +
                          d.file("j.json") + " -q", d).code, 0);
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
  EXPECT_EQ(j["region_count"].get<size_t>(),
            static_cast<size_t>(1 + *std::max_element(faces.begin(), faces.end())));
  EXPECT_EQ(j["options"]["height"], "auto");
  EXPECT_GE(j["creases"]["recall"].get<double>(), 0.0);
  EXPECT_LE(j["creases"]["boundary_precision"].get<double>(), 1.0);
  EXPECT_TRUE(j["timings_s"].contains("watershed"));
  // A requested region count is honoured.
  ASSERT_EQ(
      basin_cli("segment " + in + " " + d.file("n.ply") + " -q --regions 3 --face-labels " + d.file("n.txt"),
                d)
          .code,
      0);
  const auto three = read_labels(d.file("n.txt"));
  EXPECT_EQ(*std::max_element(three.begin(), three.end()), 2);
}

// A warning of the load (usemtl that no library defines) was printed but not in the segment JSON, which had
// no "warnings": it lists each warning printed, the same text.
TEST(Cli, SegmentJsonListsTheWarningsPrinted) {
  test::TempDir d;
  test::write_text(d.file("t.obj"),
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nusemtl red\nf 1 3 2\nf 1 2 4\nusemtl blue\nf 1 4 3\n"
                   "f 2 3 4\n");
  const CliRun r =
      basin_cli("segment " + d.file("t.obj") + " " + d.file("o.ply") + " --json " + d.file("r.json"), d);
  ASSERT_EQ(r.code, 0) << r.err;
  const std::vector<std::string> printed = test::warnings_printed(r.err);
  ASSERT_FALSE(printed.empty()) << r.err;
  std::ifstream js(d.file("r.json"));
  EXPECT_EQ(nlohmann::json::parse(js).at("warnings").get<std::vector<std::string>>(), printed);
  // A clean input: an empty list.
  const CliRun clean =
      basin_cli("segment " + make_input(d) + " " + d.file("p.ply") + " -q --json " + d.file("p.json"), d);
  ASSERT_EQ(clean.code, 0) << clean.err;
  std::ifstream pj(d.file("p.json"));
  EXPECT_EQ(nlohmann::json::parse(pj).at("warnings"), nlohmann::json::array());
}

/// `basin segment IN OUT -q FLAGS --json`: the JSON report (null when the run fails).
nlohmann::json segment_report(const std::string& in, const std::string& flags, const test::TempDir& d) {
  const CliRun r =
      basin_cli("segment " + in + " " + d.file("o.ply") + " -q --json " + d.file("r.json") + " " + flags, d);
  EXPECT_EQ(r.code, 0) << flags << "\n" << r.err;
  if (r.code != 0) return nullptr;
  std::ifstream js(d.file("r.json"));
  return nlohmann::json::parse(js);
}

double shallowest_depth(const nlohmann::json& report) {
  double lowest = 1e300;
  for (const auto& r : report["regions"]) {
    if (!r["depth"].is_null()) lowest = std::min(lowest, r["depth"].get<double>());
  }
  return lowest;
}

// A sphere's total curvature is constant but for estimator noise, whose basins are shallow: the default
// --min-depth (0.02) merges them into one region, 0 keeps dozens.
TEST(Cli, MinDepthMergesNoiseBasins) {
  test::TempDir d;
  save_mesh(make_sphere(test::irregular(16, 1)).mesh, d.file("sphere.ply"));
  const nlohmann::json floor = segment_report(d.file("sphere.ply"), "", d);
  const nlohmann::json none = segment_report(d.file("sphere.ply"), "--min-depth 0", d);
  EXPECT_EQ(floor["region_count"], 1u);
  EXPECT_EQ(none["options"]["min_depth"], 0.0);
  EXPECT_GT(none["region_count"].get<size_t>(), 10u);
}

// Volume saliency weighs a region's depth by its share of the area, so at the same threshold the part's
// small regions (chamfer strips, hole) merge that depth keeps.
TEST(Cli, VolumeSaliencyMergesSmallRegions) {
  test::TempDir d;
  const std::string in = make_input(d);
  const nlohmann::json depth = segment_report(in, "-T 0.03", d),
                       volume = segment_report(in, "-T 0.03 --saliency volume", d);
  EXPECT_EQ(depth["options"]["saliency"], "depth");
  EXPECT_EQ(volume["options"]["saliency"], "volume");
  EXPECT_GE(volume["region_count"].get<size_t>(), 1u);
  EXPECT_LT(volume["region_count"].get<size_t>(), depth["region_count"].get<size_t>());
}

// Smoothing stops at edges sharper than --feature-angle: at the default (40 degrees) the cube's creases keep
// their height and the sides are deep basins; at 180 the passes smooth across the creases, lowering the
// ridges between the sides.
TEST(Cli, FeatureAngleGuardsSmoothingAtCreases) {
  test::TempDir d;
  save_mesh(make_cube(test::irregular(12, 1)).mesh, d.file("cube.ply"));
  const nlohmann::json guarded = segment_report(d.file("cube.ply"), "", d);
  const nlohmann::json across = segment_report(d.file("cube.ply"), "--feature-angle 180", d);
  EXPECT_EQ(across["options"]["feature_angle"], 180.0);
  EXPECT_EQ(guarded["region_count"], 6u);
  EXPECT_GT(shallowest_depth(guarded), 0.7);
  EXPECT_LT(shallowest_depth(across), 0.6 * shallowest_depth(guarded));
}

// The 12-triangle cube with three vertices of its own per triangle (a triangle soup, as STL exporters write):
// read as it is, 36 vertices and 12 triangles that touch nothing; --weld joins them into the closed cube of
// 8 vertices, whose edge graph gives its six sides.
TEST(Cli, WeldJoinsDuplicateVertices) {
  test::TempDir d;
  const Mesh cube = make_sparse_cube().mesh;
  std::string obj;
  for (const auto& t : test::faces_of(cube)) {
    for (int v : t) {
      const Vec3 p = cube.point(Mesh::VertexHandle(v));
      obj += "v " + std::to_string(p[0]) + " " + std::to_string(p[1]) + " " + std::to_string(p[2]) + "\n";
    }
  }
  for (int f = 0; f < 12; ++f) {
    obj += "f " + std::to_string(3 * f + 1) + " " + std::to_string(3 * f + 2) + " " +
           std::to_string(3 * f + 3) + "\n";
  }
  test::write_text(d.file("soup.obj"), obj);
  const nlohmann::json soup = segment_report(d.file("soup.obj"), "", d);
  EXPECT_EQ(soup["vertices"], 36u);
  EXPECT_EQ(load_mesh(d.file("o.ply")).mesh.n_vertices(), 36u);
  const nlohmann::json welded = segment_report(d.file("soup.obj"), "--weld", d);
  EXPECT_EQ(welded["vertices"], 8u);
  EXPECT_EQ(welded["faces"], 12u);
  EXPECT_EQ(load_mesh(d.file("o.ply")).mesh.n_vertices(), 8u);
  EXPECT_EQ(welded["region_count"], 6u);
}

// A flag that would change nothing in the run (it needs another flag, or applies to another kind of input or
// work) was accepted and ignored: a user who gave it believed it did something. Each is refused before any
// work, exit 2, one line naming it and saying why, also at its default value (it was given); beside what it
// needs, it runs.
TEST(Cli, FlagsThatWouldHaveNoEffectAreRefused) {
  test::TempDir d;
  const std::string in = make_input(d);
  test::write_text(d.file("manifest.txt"), in + "\n");
  const std::string out = " " + d.file("o.ply");
  const std::string batch = "batch " + d.file("manifest.txt") + " --out-dir " + d.file("batch");
  const char* const kNoEffect = "has no effect";
  const std::vector<std::pair<std::string, std::string>> refused = {
      {batch + " --command segment --lods 0.5,0.2", "--lods applies to --command decimate only"},
      {batch + " --command segment --labels-from auto", "--labels-from applies to --command decimate only"},
      {"segment " + in + out + " --weld-tolerance 0", "--weld-tolerance needs --weld"},
      {"decimate " + in + out + " --weld=false --weld-tolerance 0.01", "--weld-tolerance needs --weld"},
      {batch + " --weld-tolerance 0.01", "--weld-tolerance needs --weld"},
      {"segment " + in + out + " --iso 0", "--iso applies to volume input"},
      {"decimate " + in + out + " --resolution 64", "--resolution applies to volume input"},
      {"segment " + in + out + " --inside above", "--inside applies to volume input"},
      {"segment " + in + out + " --volume-seed 1", "--volume-seed applies to volume input"},
      {"segment --volume " + d.file("v.nrrd") + out + " --resolution 64", "--resolution applies to --shape only"},
      {"segment --volume " + d.file("v.raw") + out + " --raw-type float", "--raw-type needs --raw-dims"},
      {"segment --shape sphere" + out + " --raw-endian big", "--raw-endian applies to a raw --volume file"},
      {"segment --shape sphere" + out + " --volume-seed 2", "--volume-seed needs a --volume-noise above 0"},
      {"segment --shape sphere" + out + " --weld", std::string("--weld ") + kNoEffect},
      {"decimate " + in + out + " --curvature-weight 4", "--curvature-weight needs --cost curvature"},
      {"decimate " + in + out + " --cost quadric --curvature-weight 2", "--curvature-weight needs --cost curvature"},
      {batch + " --curvature-weight 2", "--curvature-weight needs --cost curvature"},
      {"decimate " + in + out + " --preserve-boundaries lock --preserve-feature-angle 30",
       "--preserve-feature-angle applies to --preserve-boundaries preserve only"},
      {"decimate " + in + out + " --curve-vertex-share 1", "--curve-vertex-share applies to --preserve-boundaries"},
      {"decimate " + in + out + " --threshold 0.1", "--threshold has no effect: nothing is segmented"},
      {"decimate " + in + out + " --mode features --face-labels " + d.file("f.txt"), "--mode has no effect"},
      {"decimate " + in + out + " --crease-fraction 0.5", "--crease-fraction has no effect: nothing is segmented"},
      {batch + " --regions 3", "--regions has no effect: nothing is segmented without --preserve-boundaries"},
      {"decimate " + in + out + " --preserve-boundaries --mode parts --crease-fraction 0.5",
       "--crease-fraction applies to --mode features only"},
      {"decimate " + in + out + " --preserve-boundaries --keep-smooth-boundaries --crease-merge-angle 30",
       "--crease-merge-angle has no effect with --keep-smooth-boundaries"},
      {"decimate " + in + out + " --preserve-boundaries --labels-from materials --threshold 0.1",
       "--threshold has no effect: --labels-from materials"},
      {"extract " + in + " --out-dir " + d.file("parts") + " --face-labels " + d.file("f.txt") + " --regions 3",
       "--regions has no effect: the regions are given"},
      {"compare " + in + " --out-dir " + d.file("cmp") + " --density 8", "--density applies to a generated shape"},
      {"compare --out-dir " + d.file("cmp") + " --weld", std::string("--weld ") + kNoEffect},
      {"compare " + in + " --out-dir " + d.file("cmp") + " --face-labels " + d.file("f.txt") + " --height auto",
       "--height has no effect: the regions are given"},
      {"score " + d.file("f.txt") + " " + d.file("f.txt") + " --weld", "--weld has no effect: no mesh is read"},
      {"render " + in + " " + d.file("o.png") + " --face-labels " + d.file("f.txt") + " --untextured",
       "--untextured has no effect with --face-labels"},
  };
  ASSERT_EQ(basin_cli("segment " + in + " " + d.file("s.ply") + " -q --face-labels " + d.file("f.txt"), d).code, 0);
  for (const auto& [args, message] : refused) {
    const CliRun r = basin_cli(args, d);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("basin: " + message), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(lines(r.err), 1u) << args << "\n" << r.err;
    for (const char* written : {"o.ply", "o.png", "batch", "parts", "cmp"}) {
      EXPECT_FALSE(std::filesystem::exists(d.file(written))) << args << ": " << written;
    }
  }
  // Beside what they need, they run.
  for (const std::string& args : std::initializer_list<std::string>{
           "segment " + in + out + " --weld --weld-tolerance 0.001",
           "decimate " + in + out + " --cost curvature --curvature-weight 2",
           "decimate " + in + out + " --preserve-boundaries --preserve-feature-angle 30 --curve-vertex-share 1",
           "decimate " + in + out + " --write-labels " + d.file("w.txt") + " --threshold 0.1 --crease-fraction 0.5",
           "decimate " + in + out + " --preserve-boundaries --mode parts --regions 3",
           "segment --shape sphere --resolution 16 --volume-noise 0.01 --volume-seed 2" + out}) {
    const CliRun r = basin_cli(args + " -q", d);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
  }
}

// --binary: the coloured PLY is binary (and reads back with the same faces); without it, text.
TEST(Cli, SegmentBinaryWritesBinaryPly) {
  test::TempDir d;
  const std::string in = make_input(d);
  for (const char* flags : {"", "--binary"}) {
    ASSERT_EQ(basin_cli("segment " + in + " " + d.file("o.ply") + " -q " + flags, d).code, 0) << flags;
    std::ifstream f(d.file("o.ply"), std::ios::binary);
    std::string magic, format;
    std::getline(f, magic);
    std::getline(f, format);
    EXPECT_EQ(format, std::string(flags).empty() ? "format ascii 1.0" : "format binary_little_endian 1.0");
    EXPECT_EQ(load_mesh(d.file("o.ply")).mesh.n_faces(), load_mesh(in).mesh.n_faces()) << flags;
  }
}

TEST(Cli, WriteFailureLeavesNothingBehind) {
  test::TempDir d;
  const std::string in = make_input(d);
  // An output in a folder that does not exist is refused before the work (bad usage), naming it.
  const CliRun r = basin_cli("segment " + in + " " + d.file("nodir/seg.ply"), d);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find("nodir/seg.ply: its folder"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("nodir")));
  // So is a side output's, and the main output is not written either.
  const CliRun j = basin_cli("decimate " + in + " " + d.file("low.ply") + " --json " + d.file("nodir/r.json"), d);
  EXPECT_EQ(j.code, 2) << j.err;
  EXPECT_FALSE(std::filesystem::exists(d.file("low.ply")));
  EXPECT_FALSE(std::filesystem::exists(d.file("nodir")));
}

TEST(Cli, ExtractWritesOneMeshPerRegion) {
  test::TempDir d;
  const std::string in = make_input(d);
  ASSERT_EQ(
      basin_cli("segment " + in + " " + d.file("s.ply") + " -q --face-labels " + d.file("f.txt"), d).code, 0);
  const auto labels = read_labels(d.file("f.txt"));
  const int regions = 1 + *std::max_element(labels.begin(), labels.end());
  const CliRun r =
      basin_cli("extract " + in + " --face-labels " + d.file("f.txt") + " --out-dir " + d.file("parts"), d);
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
  const CliRun bad =
      basin_cli("extract " + in + " --face-labels " + d.file("short.txt") + " --out-dir " + d.file("p2"), d);
  EXPECT_EQ(bad.code, 1);
  EXPECT_NE(bad.err.find("short.txt"), std::string::npos);
}

// extract wrote each region from positions alone: a textured OBJ's regions lost their texture coordinates,
// normals and materials without a word, and its PLY and OFF regions had coordinates rounded to float. Each region
// now carries what its format holds of the input, exactly, and what the format cannot hold is said once.
TEST(Cli, ExtractCarriesAttributesMaterialsAndExactCoordinates) {
  test::TempDir d;
  test::write_text(d.file("skin.mtl"), "newmtl red\nKd 1 0 0\nnewmtl blue\nKd 0 0 1\n");
  // Two quads, one per material, sharing an edge; coordinates no float holds.
  test::write_text(d.file("two.obj"),
                   "mtllib skin.mtl\n"
                   "v 0.1 0.2 0.3\nv 1.0000000001 0.2 0.3\nv 1.0000000001 1.1 0.3\nv 0.1 1.1 0.3\n"
                   "v 2.3333333333 0.2 0.3\nv 2.3333333333 1.1 0.3\n"
                   "vt 0 0\nvt 0.5 0\nvt 0.5 1\nvt 0 1\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
                   "usemtl red\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n"
                   "usemtl blue\nf 2/2/1 5/5/1 6/6/1\nf 2/2/1 6/6/1 3/3/1\n");
  test::write_text(d.file("l.txt"), "0\n0\n1\n1\n");
  const LoadedMesh in = load_mesh(d.file("two.obj"));
  ASSERT_FALSE(in.attributes.empty());
  std::set<std::array<double, 3>> input_points;
  for (auto v : in.mesh.vertices()) input_points.insert({in.mesh.point(v)[0], in.mesh.point(v)[1], in.mesh.point(v)[2]});
  for (const char* format : {"obj", "ply", "off", "stl"}) {
    const std::string dir = d.file(std::string("parts-") + format);
    const CliRun r = basin_cli("extract " + d.file("two.obj") + " --face-labels " + d.file("l.txt") + " --out-dir " +
                                   dir + " --format " + format, d);
    ASSERT_EQ(r.code, 0) << format << "\n" << r.err;
    const std::string pattern = dir + "/two-region-*." + format;
    const bool holds_attributes = std::string(format) == "obj" || std::string(format) == "ply";
    EXPECT_EQ(r.err.find("basin: " + pattern + ": warning: attributes") == std::string::npos, holds_attributes)
        << format << "\n" << r.err;
    EXPECT_EQ(r.err.find("basin: " + pattern + ": warning: materials") == std::string::npos,
              std::string(format) == "obj") << format << "\n" << r.err;
    EXPECT_EQ(r.err.find("coordinates rounded to 32-bit floats") == std::string::npos, std::string(format) != "stl")
        << format << "\n" << r.err;
    for (int region = 0; region < 2; ++region) {
      const LoadedMesh part = load_mesh(dir + "/two-region-" + std::to_string(region) + "." + format);
      EXPECT_EQ(part.mesh.n_faces(), 2u) << format;
      if (std::string(format) == "stl") continue;
      for (auto v : part.mesh.vertices()) {
        const Vec3 p = part.mesh.point(v);
        EXPECT_EQ(input_points.count({p[0], p[1], p[2]}), 1u) << format << ": " << p << " is no input vertex";
      }
      if (!holds_attributes) continue;
      EXPECT_NE(part.attributes.channel("TEXCOORD_0"), nullptr) << format;
      EXPECT_NE(part.attributes.channel("NORMAL"), nullptr) << format;
      if (std::string(format) != "obj") continue;
      ASSERT_EQ(part.face_materials.size(), 2u);
      EXPECT_EQ(part.materials.at(static_cast<size_t>(part.face_materials[0])).name, region == 0 ? "red" : "blue");
    }
  }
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
