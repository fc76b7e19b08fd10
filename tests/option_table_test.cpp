// The option tables (segment_options.hpp, decimate_options.hpp): each row is sound, the libraries refuse what
// it refuses, the CLI registers every row with its default and range (an out-of-range value exits 2 naming
// the flag), and basin.h has a field for every row documented with the row's default. The Python module's
// side is in tests/python/test_basin.py, the C library's values in tests/c_api_test.c.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>

#include "basin/decimate_options.hpp"
#include "basin/error.hpp"
#include "basin/segment_options.hpp"
#include "basin/shapes.hpp"

namespace basin {
namespace {

/// A value just outside the row's range (NaN when both ends are infinite), as a double.
template <class Options>
double outside(const OptionField<Options>& row) {
  if (row.type == OptionType::kChoice) return static_cast<double>(row.choices.size());
  if (row.type == OptionType::kBool) return 2;
  if (std::isfinite(row.range.min)) return row.range.min_open ? row.range.min : row.range.min - 1;
  if (std::isfinite(row.range.max)) return row.range.max_open ? row.range.max : row.range.max + 1;
  return std::nan("");
}

template <class Options>
void expect_sound(const std::vector<OptionField<Options>>& table) {
  std::set<std::string> names;
  for (const auto& row : table) {
    SCOPED_TRACE(row.name);
    EXPECT_TRUE(std::regex_match(row.name, std::regex("[a-z][a-z0-9_]*"))) << "names are snake_case";
    EXPECT_TRUE(names.insert(row.name).second) << "names are unique";
    EXPECT_TRUE(std::regex_match(row.flag, std::regex("--[a-z][a-z0-9-]*"))) << row.flag;
    EXPECT_NE(std::string(row.doc), "");
    EXPECT_TRUE(option_admits(row, row.default_value())) << "the default is in range";
    if (row.type == OptionType::kChoice) {
      EXPECT_GE(row.choices.size(), 2u);
    }
    Options o;
    row.set(o, row.default_value());
    EXPECT_EQ(row.get(o), row.default_value()) << "get and set are one field";
  }
}

TEST(OptionTable, RowsAreSound) {
  expect_sound(segment_option_table());
  expect_sound(crease_merge_option_table());
  expect_sound(decimate_option_table());
  // `basin decimate` registers all three tables on one command: no flag may appear twice.
  std::set<std::string> flags;
  for (const auto& r : segment_option_table()) EXPECT_TRUE(flags.insert(r.flag).second) << r.flag;
  for (const auto& r : crease_merge_option_table()) EXPECT_TRUE(flags.insert(r.flag).second) << r.flag;
  for (const auto& r : decimate_option_table()) EXPECT_TRUE(flags.insert(r.flag).second) << r.flag;
}

TEST(OptionTable, EverySegmentAndDecimateFieldHasARow) {
  // Fields front ends set, by the struct's member names: a new field needs a row (or a reason here).
  std::set<std::string> seg, dec;
  for (const auto& r : segment_option_table()) seg.insert(r.name);
  for (const auto& r : decimate_option_table()) dec.insert(r.name);
  EXPECT_EQ(seg, (std::set<std::string>{"height", "graph", "threshold", "min_depth", "regions", "flat",
                                        "smooth", "feature_angle_deg", "saliency", "noise", "noise_seed"}));
  EXPECT_EQ(
      dec, (std::set<std::string>{"ratio", "target_faces", "max_error", "max_error_absolute", "policy",
                                  "placement", "cost", "curvature_weight", "keep_borders", "curve_weight",
                                  "crease_weight", "seam_weight", "uv_weight", "normal_weight", "color_weight",
                                  "curve_tolerance", "curve_vertex_share", "corner_angle_deg", "seam_corner_angle_deg",
                                  "feature_angle_deg", "crease_angle_deg", "crease_plane_weight",
                                  "max_normal_angle_deg", "max_drift_angle_deg", "max_surface_distance",
                                  "remove_parts", "min_quality", "threads"}));
}

template <class Options>
void expect_validate_refuses_each(const std::vector<OptionField<Options>>& table) {
  EXPECT_NO_THROW(validate(Options{}));
  for (const auto& row : table) {
    // An unsigned field holds no value below its range (target_faces: take the one above; noise_seed's range
    // is all of uint32).
    const std::string name = row.name;
    if (name == "noise_seed" || row.type == OptionType::kBool)
      continue;  // a bool holds no value out of range
    const double value = name == "target_faces" ? row.range.max + 1 : outside(row);
    Options o;
    row.set(o, value);
    try {
      validate(o);
      ADD_FAILURE() << row.name << " = " << value << " was accepted";
    } catch (const OptionError& e) {
      EXPECT_EQ(std::string(e.what()).rfind(std::string(row.name) + " must be ", 0), 0u) << e.what();
    }
  }
}

TEST(OptionTable, ValidateRefusesEachRowOutOfRange) {
  expect_validate_refuses_each(segment_option_table());
  expect_validate_refuses_each(crease_merge_option_table());
  expect_validate_refuses_each(decimate_option_table());
}

TEST(OptionTable, LibrariesCheckOnEntry) {
  ShapeOptions so;
  so.density = 4;
  Mesh mesh = make_shape("cube", so).mesh;
  DecimateOptions d;
  d.curve_tolerance = 2;  // twice the diagonal: before the table only >= 0 was checked
  EXPECT_THROW(decimate(mesh, d), OptionError);
  d = DecimateOptions{};
  d.placement = static_cast<Placement>(5);
  EXPECT_THROW(decimate(mesh, d), OptionError);
  SegmentOptions s;
  s.noise_seed = 7;
  s.graph = static_cast<GraphKind>(9);
  EXPECT_THROW(segment(mesh, s), OptionError);
  CreaseMergeOptions c;
  c.crease_angle_deg = 180;
  EXPECT_THROW(merge_smooth_boundaries(mesh, std::vector<int32_t>(mesh.n_faces(), 0), c), OptionError);
}

// ---- The CLI ----

struct CliRun {
  int code = -1;
  std::string out;  ///< stdout and stderr together
};

CliRun run_basin(const std::string& args) {
  CliRun r;
  std::FILE* p = popen((std::string(BASIN_CLI) + " " + args + " 2>&1 </dev/null").c_str(), "r");
  if (p == nullptr) return r;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) r.out.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

/// The default --help shows for `flag` ("" when it shows none), or "<missing>" when the flag is not listed.
std::string shown_default(const std::string& help, const std::string& flag) {
  const std::regex line("(^|[ ,])" + flag + " [A-Z]+(=(\\S+))?");
  std::smatch m;
  if (std::regex_search(help, m, line)) return m[3].str();
  const std::regex bare("(^|[ ,])" + flag + "( |\n)");
  return std::regex_search(help, bare) ? "" : "<missing>";
}

template <class Options>
std::string cli_default(const OptionField<Options>& row, const Options& preset) {
  const double v = row.get(preset);
  if (row.type == OptionType::kBool || row.min_is_unset) return "";
  if (row.type == OptionType::kChoice) return row.choices.at(static_cast<size_t>(v));
  return format_option_value(v);
}

template <class Options>
void expect_help_lists(const std::string& help, const std::vector<OptionField<Options>>& table,
                       const Options& preset) {
  for (const auto& row : table) {
    if (std::string(row.name) == "policy") {
      EXPECT_NE(shown_default(help, row.flag), "<missing>");
      continue;  // a bare --preserve-boundaries means preserve; its absence means none
    }
    EXPECT_EQ(shown_default(help, row.flag), cli_default(row, preset)) << row.flag;
  }
}

TEST(OptionTableCli, EveryRowIsAFlagWithItsDefault) {
  const CliRun seg = run_basin("segment --help"), dec = run_basin("decimate --help");
  ASSERT_EQ(seg.code, 0) << seg.out;
  ASSERT_EQ(dec.code, 0) << dec.out;
  expect_help_lists(seg.out, segment_option_table(), SegmentOptions{});
  expect_help_lists(dec.out, segment_option_table(), SegmentOptions{});
  expect_help_lists(dec.out, crease_merge_option_table(), CreaseMergeOptions{});
  // The CLI's one preset over DecimateOptions{}: --ratio 0.1 (a command line wants far fewer faces).
  DecimateOptions cli;
  cli.ratio = 0.1;
  expect_help_lists(dec.out, decimate_option_table(), cli);
}

template <class Options>
void expect_cli_refuses_each(const std::string& command, const std::vector<OptionField<Options>>& table) {
  for (const auto& row : table) {
    if (row.type == OptionType::kBool) continue;
    std::vector<std::string> bad;
    if (row.type == OptionType::kChoice) {
      bad = {"no-such-name"};
    } else {
      bad = {format_option_value(outside(row))};
      if (row.min_is_unset) bad.push_back(format_option_value(row.range.min));
      if (row.type == OptionType::kInteger) bad.push_back("2.5");
    }
    for (const std::string& value : bad) {
      const CliRun r = run_basin(command + " in.obj out.ply " + row.flag + " " + value);
      EXPECT_EQ(r.code, 2) << row.flag << " " << value << ": " << r.out;
      EXPECT_NE(r.out.find(row.flag), std::string::npos) << r.out;
      EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 1) << "one line: " << r.out;
    }
  }
}

TEST(OptionTableCli, OutOfRangeIsAUsageErrorNamingTheFlag) {
  for (const char* faces : {"0", "-3", "1e12", "x"}) {
    const CliRun r = run_basin(std::string("decimate in.obj out.ply --faces ") + faces);
    EXPECT_EQ(r.code, 2) << faces << ": " << r.out;
    EXPECT_NE(r.out.find("--faces"), std::string::npos) << r.out;
  }
  expect_cli_refuses_each("decimate", decimate_option_table());
  expect_cli_refuses_each("decimate", crease_merge_option_table());
  expect_cli_refuses_each("segment", segment_option_table());
}

TEST(OptionTableCli, BatchSegmentRefusesEveryDecimateRow) {
  for (const auto& row : decimate_option_table()) {
    const std::string value = row.type == OptionType::kChoice    ? row.choices.back()
                              : row.type == OptionType::kBool    ? ""
                              : row.type == OptionType::kInteger ? "1"
                                                                 : format_option_value(row.default_value());
    const CliRun r = run_basin("batch - --out-dir /nonexistent/x --command segment " + std::string(row.flag) +
                               " " + value);
    EXPECT_EQ(r.code, 2) << row.flag << ": " << r.out;
    EXPECT_NE(r.out.find(std::string(row.flag) + " applies to --command decimate only"), std::string::npos)
        << r.out;
  }
}

TEST(OptionTableCli, NumericFlagsOfOtherCommandsHaveRanges) {
  const char* const cases[][2] = {
      {"demo --out-dir /nonexistent/x --density 0", "--density"},
      {"demo --out-dir /nonexistent/x --density 100000", "--density"},
      {"demo --out-dir /nonexistent/x --seed -1", "--seed"},
      {"compare --out-dir /nonexistent/x --density -2", "--density"},
      {"compare --out-dir /nonexistent/x --samples 0", "--samples"},
      {"compare --out-dir /nonexistent/x --ratio 0", "--ratio"},
      {"compare --out-dir /nonexistent/x --tolerance 2", "--tolerance"},
      {"compare --out-dir /nonexistent/x --crease-angle 400", "--crease-angle"},
      {"batch - --out-dir /nonexistent/x --jobs -1", "--jobs"},
      {"segment in.obj out.ply --weld-tolerance 5", "--weld-tolerance"},
      {"segment out.ply --shape sphere --resolution 1", "--resolution"},
      {"segment out.ply --shape sphere --volume-noise -1", "--volume-noise"},
      {"segment out.ply --shape sphere --iso nan", "--iso"},
      {"segment out.ply --volume v.raw --raw-dims 0 4 4", "--raw-dims"},
      {"segment out.ply --volume v.raw --raw-dims 4 4 4 --raw-spacing 1 0 1", "--raw-spacing"},
      {"render in.obj out.png --size 0x10", "--size"},
  };
  for (const auto& c : cases) {
    const CliRun r = run_basin(c[0]);
    EXPECT_EQ(r.code, 2) << c[0] << ": " << r.out;
    EXPECT_NE(r.out.find(c[1]), std::string::npos) << c[0] << ": " << r.out;
  }
}

// ---- basin.h ----

/// Field name -> the default its comment documents (the comment's first word), for the C struct `name`.
std::map<std::string, std::string> documented_defaults(const std::string& header, const std::string& name) {
  const size_t begin = header.find("typedef struct " + name + " {");
  const size_t end = header.find("} " + name + ";", begin);
  EXPECT_NE(begin, std::string::npos) << name;
  std::map<std::string, std::string> fields;
  std::istringstream body(header.substr(begin, end - begin));
  const std::regex field(R"(^\s+[a-z_0-9]+\*? ([a-z_0-9]+);\s*/\* ([^:;( ]+))");
  std::smatch m;
  for (std::string line; std::getline(body, line);) {
    if (std::regex_search(line, m, field)) fields[m[1]] = m[2];
  }
  return fields;
}

/// A row's default as basin.h writes it: the number, INFINITY, or the enum constant (BASIN_POLICY_NONE).
template <class Options>
std::string c_spelling(const OptionField<Options>& row) {
  const double v = row.default_value();
  if (row.type == OptionType::kChoice) {
    std::string s = std::string("BASIN_") + row.name + "_" + row.choices.at(static_cast<size_t>(v));
    for (char& ch : s) ch = ch == '-' ? '_' : static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    return s;
  }
  if (std::isinf(v)) return "INFINITY";
  return format_option_value(v);
}

template <class Options>
void expect_documented(const std::string& header, const std::string& c_struct,
                       const std::vector<OptionField<Options>>& table) {
  const auto fields = documented_defaults(header, c_struct);
  for (const auto& row : table) {
    const auto it = fields.find(row.name);
    ASSERT_NE(it, fields.end()) << c_struct << " has no field " << row.name;
    EXPECT_EQ(it->second, c_spelling(row)) << c_struct << "." << row.name;
  }
}

TEST(OptionTableC, HeaderHasEveryRowWithItsDefault) {
  std::ifstream in(std::string(BASIN_SOURCE_DIR) + "/capi/include/basin.h");
  ASSERT_TRUE(in);
  std::stringstream text;
  text << in.rdbuf();
  expect_documented(text.str(), "basin_segment_options", segment_option_table());
  expect_documented(text.str(), "basin_decimate_options", decimate_option_table());
}

}  // namespace
}  // namespace basin
