#include "cli.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <iostream>

#include "basin/error.hpp"
#include "basin/render.hpp"
#include "basin/score.hpp"

namespace basin::cli {

namespace fs = std::filesystem;

std::vector<std::pair<int, CommandFactory>>& command_registry() {
  static std::vector<std::pair<int, CommandFactory>> registry;
  return registry;
}

CommandRegistrar::CommandRegistrar(int order, CommandFactory factory) {
  command_registry().emplace_back(order, factory);
}

void refuse_overwrite(const std::string& input, const std::string& output) {
  std::error_code ec;
  if (fs::exists(output, ec) && fs::equivalent(input, output, ec)) {
    throw UsageError(output + ": refusing to overwrite the input file");
  }
  if (fs::weakly_canonical(input, ec) == fs::weakly_canonical(output, ec)) {
    throw UsageError(output + ": refusing to overwrite the input file");
  }
}

void refuse_output(const std::string& input, const std::string& output) {
  refuse_overwrite(input, output);
  std::error_code ec;
  if (fs::is_directory(output, ec)) throw UsageError(output + ": is a folder; name the file to write");
  const fs::path dir = fs::path(output).parent_path();
  if (!dir.empty() && !fs::is_directory(dir, ec)) {
    throw UsageError(output + ": its folder " + dir.string() + " does not exist");
  }
}

void refuse_unwritable_format(const std::string& output) {
  if (const std::string why = unwritable_format(output); !why.empty()) throw UsageError(output + ": " + why);
}

void refuse_mesh_output(const std::string& input, const std::string& output) {
  refuse_unwritable_format(output);
  refuse_output(input, output);
}

void refuse_unwritable_format_name(const std::string& flag, const std::string& format) {
  // Outputs are named "<stem>.FORMAT": a name with a folder in it ("../x.ply") would put them elsewhere.
  const bool name = format.find_first_of("/\\") == std::string::npos;
  const std::string why = unwritable_format("out." + (name ? format : std::string()));
  if (why.empty()) return;
  throw UsageError(flag + ": " +
                   (name ? why : "unknown output format '" + format + "'" + why.substr(why.find(" ("))));
}

void refuse_same_outputs(const std::vector<std::pair<std::string, std::string>>& outputs) {
  std::vector<std::pair<std::string, std::string>> seen;  // (canonical path, what)
  for (const auto& [what, path] : outputs) {
    if (path.empty()) continue;
    std::error_code ec;
    const std::string canonical = fs::weakly_canonical(path, ec).string();
    const std::string key = ec ? path : canonical;
    for (const auto& [other, other_what] : seen) {
      if (other == key) {
        throw UsageError(path + ": named as both " + other_what + " and " + what +
                         " (one would replace the other); give each its own file");
      }
    }
    seen.emplace_back(key, what);
  }
}

void refuse_given(const CLI::App& app, const std::vector<std::string>& flags, const std::string& why) {
  for (const std::string& flag : flags) {
    if (app.count(flag) > 0) throw UsageError(flag + " " + why);
  }
}

void ensure_dir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw UsageError(dir + ": exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec) throw IoError(IoError::Kind::kWrite, dir, "cannot create directory (" + ec.message() + ")");
}

void add_shape_flags(CLI::App& sub, int& density, uint32_t& seed, const std::string& when) {
  const std::string lower = when.empty() ? "G" : "g";
  sub.add_option("--density", density, when + lower + "rid cells per unit side")
      ->capture_default_str()
      ->check(in_range(OptionType::kInteger, kShapeDensity));
  sub.add_option("--seed", seed,
                 when + (when.empty() ? "S" : "s") + "eed of the irregular triangulation and rotation")
      ->capture_default_str()
      ->check(in_range(OptionType::kInteger, kSeeds));
}

CLI::Validator in_range(OptionType type, const OptionRange& range) {
  return CLI::Validator(
      [type, range](std::string& text) {
        double v = 0;
        if (!CLI::detail::lexical_cast(text, v) || !range_admits(type, range, v)) {
          return "must be " + describe_range(type, range) + ", not " + text;
        }
        return std::string();
      },
      "");
}

CLI::Validator choice_check(std::vector<const char*> choices) {
  return CLI::Validator(
      [choices](std::string& name) {
        std::string names;
        for (const char* c : choices) {
          if (name == c) return std::string();
          names += (names.empty() ? "" : ", ") + std::string(c);
        }
        return "must be one of " + names + ", not '" + name + "'";
      },
      "");
}

CLI::Validator image_size_check() {
  return CLI::Validator(
      [](std::string& text) {
        try {
          parse_image_size(text);
          return std::string();
        } catch (const OptionError& e) {
          return std::string(e.what());
        }
      },
      "");
}

CLI::Validator truth_value_check() {
  return CLI::Validator(
      [](std::string& text) {
        std::string t = text;
        std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return std::tolower(c); });
        static const char* const kAccepted[] = {"true", "false", "yes", "no", "on", "off", "1", "0"};
        for (const char* a : kAccepted) {
          if (t == a) return std::string();
        }
        // A flag given n times arrives as its count.
        const bool count = !t.empty() && t.size() < 10 &&
                           std::all_of(t.begin(), t.end(), [](unsigned char c) { return std::isdigit(c) != 0; });
        if (count) return std::string();
        return "'" + text + "' is not true or false (true/false, yes/no, on/off, 1/0)";
      },
      "");
}

void SegmentFlags::add_to(CLI::App& app) {
  app_ = &app;
  const SegmentOptions parts = mode_options(SegmentMode::kParts);
  app.add_option(
         "--mode", mode,
         "Preset: features (every crease a boundary, for decimation: the defaults shown here) or parts "
         "(concave folds only, the minima rule: height " +
             std::string(to_string(parts.height)) + ", smooth " + std::to_string(parts.smooth) +
             ", and the part count chosen automatically unless --regions or --threshold is given). "
             "Flags given override the preset")
      ->capture_default_str();
  for (const auto& row : segment_option_table()) add_table_option(app, row, values);
}

SegmentOptions SegmentFlags::to_options() const {
  SegmentOptions o = mode_options(segment_mode());
  // In features mode every flag applies (its defaults are the preset); in parts mode only those given.
  const bool features = segment_mode() == SegmentMode::kFeatures;
  for (const auto& row : segment_option_table()) {
    if (features || given(row.flag)) row.set(o, row.get(values));
  }
  validate(o);
  return o;
}

bool SegmentFlags::automatic_count() const {
  return segment_mode() == SegmentMode::kParts && !given("--regions") && !given("--threshold");
}

void SegmentFlags::refuse_unused(const std::string& why) const {
  if (app_ == nullptr) return;
  std::vector<std::string> flags = {"--mode"};
  for (const auto& row : segment_option_table()) flags.push_back(row.flag);
  refuse_given(*app_, flags, "has no effect: " + why);
}

Segmentation SegmentFlags::run(const Mesh& mesh, std::vector<double> volume_height) const {
  const SegmentOptions o = to_options();
  if (automatic_count()) return segment_parts(mesh, o);
  // A given part count gets the small-part discount of the automatic one (segment_parts).
  if (segment_mode() == SegmentMode::kParts && o.regions > 0 && volume_height.empty()) return segment_parts(mesh, o);
  if (volume_height.empty()) return segment(mesh, o);
  return segment_with_heights(mesh, std::move(volume_height), o);
}

void CreaseMergeFlags::add_to(CLI::App& app) {
  app_ = &app;
  app.add_flag("--keep-smooth-boundaries", off,
               "Decimate with the segmentation's regions as they are (default: boundaries are snapped onto "
               "creases and regions whose shared boundary is mostly smooth are merged first)");
  for (const auto& row : crease_merge_option_table()) add_table_option(app, row, values);
}

CreaseMergeOptions CreaseMergeFlags::to_options() const {
  validate(values);
  return values;
}

std::vector<std::string> CreaseMergeFlags::flags() const {
  std::vector<std::string> out = {"--keep-smooth-boundaries"};
  for (const auto& row : crease_merge_option_table()) out.push_back(row.flag);
  return out;
}

void CreaseMergeFlags::refuse_unused(SegmentMode mode) const {
  if (app_ == nullptr) return;
  if (mode != SegmentMode::kFeatures) {
    refuse_given(*app_, flags(), "applies to --mode features only (parts mode merges no smooth boundaries)");
  }
  if (off) {
    std::vector<std::string> rows = flags();
    rows.erase(rows.begin());
    refuse_given(*app_, rows, "has no effect with --keep-smooth-boundaries (no boundaries are merged)");
  }
}

void CreaseMergeFlags::refuse_unused(const std::string& why) const {
  if (app_ != nullptr) refuse_given(*app_, flags(), "has no effect: " + why);
}

void LoadFlags::add_to(CLI::App& app) {
  app_ = &app;
  app.add_flag("--weld", weld, "Merge duplicate vertices and drop unused ones on load");
  app.add_option("--weld-tolerance", weld_tolerance,
                 "With --weld: merge vertices closer than this fraction of the bounding-box diagonal")
      ->capture_default_str()
      ->check(in_range(OptionType::kReal, OptionRange::below(0, 1)));
}

LoadOptions LoadFlags::to_options() const {
  if (!(weld_tolerance >= 0 && weld_tolerance < 1)) throw OptionError("--weld-tolerance must be in [0, 1)");
  if (!weld && app_ != nullptr && app_->count("--weld-tolerance") > 0) {
    throw UsageError("--weld-tolerance needs --weld (without it nothing is welded)");
  }
  LoadOptions o;
  o.weld = weld;
  o.weld_tolerance = weld_tolerance;
  return o;
}

void LoadFlags::refuse_unused(const std::string& why) const {
  if (app_ != nullptr) refuse_given(*app_, {"--weld", "--weld-tolerance"}, "has no effect: " + why);
}

Rgb region_colour(int region) {
  // HSV with the hue stepped by the golden ratio: neighbouring ids get far-apart hues.
  const double h = std::fmod(0.13 + region * 0.6180339887498949, 1.0) * 6.0;
  const double s = region % 2 ? 0.55 : 0.8, v = (region / 2) % 2 ? 0.8 : 0.95;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  // Which of (v, t, p, q) are red, green and blue in each sixth of the hue circle.
  static constexpr int kPick[6][3] = {{0, 1, 2}, {3, 0, 2}, {2, 0, 1}, {2, 3, 0}, {1, 2, 0}, {0, 2, 3}};
  const double c[4] = {v, t, p, q};
  const int* k = kPick[i % 6];
  const double r = c[k[0]], g = c[k[1]], b = c[k[2]];
  return {static_cast<uint8_t>(std::lround(r * 255)), static_cast<uint8_t>(std::lround(g * 255)),
          static_cast<uint8_t>(std::lround(b * 255))};
}

LoadedMesh load_input(const std::string& path, const LoadFlags& flags, bool quiet) {
  LoadedMesh m = load_mesh(path, flags.to_options());
  if (!quiet) {
    for (const auto& w : m.report.warnings()) std::cerr << "basin: " << path << ": warning: " << w << "\n";
  }
  return m;
}

std::string segmentation_json(const Segmentation& seg, const SegmentOptions& o, const std::string& input,
                              SegmentMode mode, bool automatic_regions,
                              const std::vector<std::string>& warnings) {
  using nlohmann::json;
  auto num = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  json j;
  j["input"] = input;
  j["warnings"] = warnings;
  j["faces"] = seg.face_labels.size();
  j["vertices"] = seg.vertex_labels.size();
  j["mode"] = to_string(mode);
  j["automatic_regions"] = automatic_regions;
  j["options"] = {{"height", to_string(o.height)},
                  {"graph", to_string(o.graph)},
                  {"graph_used", to_string(seg.graph_kind)},
                  {"threshold", o.threshold},
                  {"min_depth", o.min_depth},
                  {"effective_threshold", seg.effective_threshold},
                  {"height_range", seg.height_range},
                  {"regions", o.regions},
                  {"flat", o.flat},
                  {"smooth", o.smooth},
                  {"feature_angle", o.feature_angle_deg},
                  {"saliency", to_string(o.saliency)}};
  j["basins_before_merge"] = seg.basins.count;
  j["region_count"] = seg.regions.size();
  json regions = json::array();
  for (const Region& r : seg.regions) {
    regions.push_back({{"id", r.id},
                       {"faces", r.faces.size()},
                       {"area", r.area},
                       {"min_height", num(r.min_height)},
                       {"depth", num(r.depth)},
                       {"neighbours", r.neighbours}});
  }
  j["regions"] = regions;
  if (seg.topology) {
    const CreaseAgreement c = crease_agreement(*seg.topology, seg.face_labels);
    j["creases"] = {{"recall", c.crease_recall},
                    {"boundary_precision", c.boundary_precision},
                    {"sharp_length", c.sharp_length},
                    {"boundary_length", c.boundary_length},
                    {"sharp_angle_deg", c.sharp_deg},
                    {"bent_angle_deg", c.bent_deg}};
  }
  j["timings_s"] = {{"height", seg.timings.height},       {"graph", seg.timings.graph},
                    {"watershed", seg.timings.watershed}, {"merge", seg.timings.merge},
                    {"labels", seg.timings.labels},       {"total", seg.timings.total()}};
  return j.dump(2) + "\n";
}

}  // namespace basin::cli
