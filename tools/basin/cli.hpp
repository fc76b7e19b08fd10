#pragma once
// Shared pieces of the `basin` subcommands: exit codes, input/output guards, segmentation flags, colours.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "basin/crease_merge.hpp"
#include "basin/io.hpp"
#include "basin/parts.hpp"
#include "basin/segment.hpp"
#include "basin/segment_options.hpp"

namespace basin::cli {

constexpr int kExitOk = 0;
constexpr int kExitBadInput = 1;
constexpr int kExitUsage = 2;

/// Thrown by the CLI for bad usage (exit 2) with a one-line message.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Throws UsageError when `output` names the same file as `input` (never overwrite an input).
void refuse_overwrite(const std::string& input, const std::string& output);
/// refuse_overwrite for an output file, which also must not be a folder and must be in one that exists: said
/// before the work, not after it.
void refuse_output(const std::string& input, const std::string& output);
/// Throws UsageError when `output`'s extension names no format save_mesh writes ("OUT: unknown output format
/// 'xyz' (writable: obj, ...)"): said before the input is read, not after the work.
void refuse_unwritable_format(const std::string& output);
/// refuse_output and refuse_unwritable_format for a mesh output.
void refuse_mesh_output(const std::string& input, const std::string& output);
/// Throws UsageError unless `format` (a flag's value, without its dot) is a format name save_mesh writes, not
/// a path: "FLAG: unknown output format 'xyz' (writable: obj, ...)".
void refuse_unwritable_format_name(const std::string& flag, const std::string& format);
/// Refuses (UsageError) two outputs of one run that are the same file: a side output (--json, a label file)
/// named as the mesh output or as another side output would replace it. `outputs`: (what it is, as the
/// message names it, path); empty paths are skipped.
void refuse_same_outputs(const std::vector<std::pair<std::string, std::string>>& outputs);
/// Refuses (UsageError, "FLAG WHY") the first of `flags` given on `app`'s command line, even at its default
/// value: for flags that would have no effect in this run, said before any work instead of ignored.
void refuse_given(const CLI::App& app, const std::vector<std::string>& flags, const std::string& why);

/// Throws UsageError when `dir` exists and is not a directory; creates it otherwise.
void ensure_dir(const std::string& dir);

/// A check that a flag's value is a number of `type` (kReal, or kInteger: whole) in `range`; otherwise a
/// usage error naming the flag: "--density: must be in 1..4096, not 0".
CLI::Validator in_range(OptionType type, const OptionRange& range);
/// A check that a flag's value is one of `choices`: "--height: must be one of covariance, total, ..., not
/// 'x'".
CLI::Validator choice_check(std::vector<const char*> choices);

/// Shape densities and seeds, as make_shape takes them (shapes.cpp checks the same density range).
constexpr OptionRange kShapeDensity{1, 4096, false, false};
constexpr OptionRange kSeeds{0, 4294967295.0, false, false};
/// The --density and --seed flags of a generated shape, range-checked; `when` starts their help ("" or
/// "With --shape: ").
void add_shape_flags(CLI::App& sub, int& density, uint32_t& seed, const std::string& when);
/// A check that a flag's value is an image size parse_image_size takes ("WxH").
CLI::Validator image_size_check();

/// A check that a boolean flag's value, where one is given (--keep-borders=false), is a truth value CLI11
/// reads: true/false, yes/no, on/off, 1/0 (or a flag count).
CLI::Validator truth_value_check();

/// A CLI option for one row of an option table (segment_options.hpp, decimate_options.hpp): its flag, doc and
/// the default `values` holds now, parsed into `values`. A value the row's range refuses is a usage error
/// naming the flag ("--faces: must be >= 1, not 0"); a row whose minimum means "not set" refuses that minimum
/// (leaving the flag out says it). Bools are flags (--keep-borders=false turns one off).
template <class Options>
CLI::Option* add_table_option(CLI::App& app, const OptionField<Options>& row, Options& values) {
  OptionField<Options> accepted = row;
  if (row.min_is_unset) accepted.range.min_open = true;
  std::string names = row.flag;
  if (*row.short_flag) names = std::string(row.short_flag) + "," + names;
  const double current = row.get(values);
  CLI::Option* option = nullptr;
  if (row.type == OptionType::kBool) {
    // A value that is no truth value is a usage error here: CLI11's conversion of it would throw past its
    // own handling (--keep-borders=maybe aborted).
    return app
        .add_flag_function(
            names, [&values, set = row.set](std::int64_t count) { set(values, count > 0 ? 1 : 0); }, row.doc)
        ->check(truth_value_check());
  }
  if (row.type == OptionType::kChoice) {
    option = app.add_option_function<std::string>(
        names,
        [&values, accepted](const std::string& name) {
          for (size_t i = 0; i < accepted.choices.size(); ++i) {
            if (name == accepted.choices[i]) accepted.set(values, static_cast<double>(i));
          }
        },
        row.doc);
    option->default_str(row.choices.at(static_cast<size_t>(current)));
    option->check(choice_check(row.choices));
    return option;
  }
  option = app.add_option_function<double>(
      names, [&values, set = row.set](double v) { set(values, v); }, row.doc);
  if (row.type == OptionType::kInteger) option->type_name("INT");
  if (!row.min_is_unset) option->default_str(format_option_value(current));
  return option->check(in_range(row.type, accepted.range));
}

/// The flags of `basin segment`: one per row of segment_option_table(), over the preset of --mode
/// (parts.hpp).
struct SegmentFlags {
  std::string mode = "features";
  /// The flags as parsed, over SegmentOptions{} (the features preset, whose values --help shows).
  SegmentOptions values;
  void add_to(CLI::App& app);
  /// The mode's preset (mode_options), with every flag given on the command line applied over it. Throws
  /// OptionError for a bad mode.
  SegmentOptions to_options() const;
  SegmentMode segment_mode() const { return parse_segment_mode(mode); }
  /// --mode parts with neither --regions nor --threshold: the part count is chosen automatically.
  bool automatic_count() const;
  /// For a run that does not segment: refuses --mode or any table flag given, "FLAG has no effect: WHY".
  void refuse_unused(const std::string& why) const;
  /// Segments as the flags say: segment_parts when automatic_count() (volume heights, if any, are not used:
  /// parts need the concavity height) or in parts mode with --regions and no volume heights, else
  /// segment_with_heights when `volume_height` is given, else segment().
  Segmentation run(const Mesh& mesh, std::vector<double> volume_height = {}) const;

 private:
  bool given(const char* flag) const { return app_ != nullptr && app_->count(flag) > 0; }
  const CLI::App* app_ = nullptr;
};

/// How a command that segments for decimation (decimate, compare, batch) treats boundaries off creases: by
/// default it snaps them onto creases and merges regions across smooth boundaries (crease_merge.hpp), in
/// features mode only (part borders at smooth necks are what parts mode is for). One flag per row of
/// crease_merge_option_table().
struct CreaseMergeFlags {
  bool off = false;           ///< --keep-smooth-boundaries
  CreaseMergeOptions values;  ///< the flags as parsed
  void add_to(CLI::App& app);
  /// Whether to merge for a segmentation made in `mode`.
  bool enabled(SegmentMode mode) const { return !off && mode == SegmentMode::kFeatures; }
  /// The options; throws OptionError for values out of range.
  CreaseMergeOptions to_options() const;
  /// Refuses (UsageError) the flags that have no effect on a segmentation made in `mode`: all of them in parts
  /// mode (only features mode merges), the merge's own with --keep-smooth-boundaries.
  void refuse_unused(SegmentMode mode) const;
  /// For a run that does not segment: refuses any of the flags given, "FLAG has no effect: WHY".
  void refuse_unused(const std::string& why) const;

 private:
  std::vector<std::string> flags() const;  ///< --keep-smooth-boundaries, then one per table row
  const CLI::App* app_ = nullptr;
};

/// Load flags shared by commands that read a mesh.
struct LoadFlags {
  bool weld = false;
  double weld_tolerance = 0.0;
  void add_to(CLI::App& app);
  /// Throws OptionError for a tolerance out of range, UsageError for --weld-tolerance without --weld.
  LoadOptions to_options() const;
  /// For a run that reads no mesh file: refuses --weld or --weld-tolerance given, "FLAG has no effect: WHY".
  void refuse_unused(const std::string& why) const;

 private:
  const CLI::App* app_ = nullptr;
};

/// A distinct, deterministic colour per region id (golden-ratio hue steps).
Rgb region_colour(int region);

/// Loads `path`, prints load warnings to stderr (unless quiet), returns the mesh.
LoadedMesh load_input(const std::string& path, const LoadFlags& flags, bool quiet);

/// JSON text of a segmentation (mode, options, regions, timings). `automatic_regions`: the count was chosen
/// by the parts rule. `warnings`: every warning the run printed (the load's), its "warnings".
std::string segmentation_json(const Segmentation& seg, const SegmentOptions& options,
                              const std::string& input, SegmentMode mode = SegmentMode::kFeatures,
                              bool automatic_regions = false, const std::vector<std::string>& warnings = {});

/// A subcommand adds itself to the app and, when chosen, sets `*run` to its body.
using CommandFactory = void (*)(CLI::App& app, std::function<int()>* run);

/// Each cmd_*.cpp registers its subcommand with a static CommandRegistrar, so adding a command touches no
/// other file. `order` fixes the order in --help.
struct CommandRegistrar {
  CommandRegistrar(int order, CommandFactory factory);
};
/// The registered commands, in registration order (main sorts them by `order`).
std::vector<std::pair<int, CommandFactory>>& command_registry();

}  // namespace basin::cli
