#pragma once
// Shared pieces of the `basin` subcommands: exit codes, input/output guards, segmentation flags, colours.
#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "basin/crease_merge.hpp"
#include "basin/io.hpp"
#include "basin/parts.hpp"
#include "basin/segment.hpp"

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
/// Throws UsageError when `dir` exists and is not a directory; creates it otherwise.
void ensure_dir(const std::string& dir);

/// The flags of `basin segment`, mapped 1:1 onto SegmentOptions, over the preset of --mode (parts.hpp).
struct SegmentFlags {
  std::string mode = "features";
  std::string height = "total", graph = "auto", saliency = "depth";
  double threshold = SegmentOptions{}.threshold;
  double min_depth = SegmentOptions{}.min_depth;
  int regions = 0;
  double flat = 0.0;
  int smooth = SegmentOptions{}.smooth;
  double feature_angle = SegmentOptions{}.feature_angle_deg;
  void add_to(CLI::App& app);
  /// The mode's preset (mode_options), with every flag given on the command line applied over it. Throws
  /// OptionError for bad names or ranges.
  SegmentOptions to_options() const;
  SegmentMode segment_mode() const { return parse_segment_mode(mode); }
  /// --mode parts with neither --regions nor --threshold: the part count is chosen automatically.
  bool automatic_count() const;
  /// Segments as the flags say: segment_parts when automatic_count() (volume heights, if any, are not used:
  /// parts need the concavity height), else segment_with_heights when `volume_height` is given, else segment().
  Segmentation run(const Mesh& mesh, std::vector<double> volume_height = {}) const;

 private:
  bool given(const char* flag) const { return app_ != nullptr && app_->count(flag) > 0; }
  const CLI::App* app_ = nullptr;
};

/// How a command that segments for decimation (decimate, compare, batch) treats boundaries off creases: by
/// default it snaps them onto creases and merges regions across smooth boundaries (crease_merge.hpp), in
/// features mode only (part borders at smooth necks are what parts mode is for).
struct CreaseMergeFlags {
  bool off = false;                                            ///< --keep-smooth-boundaries
  double fraction = CreaseMergeOptions{}.min_crease_fraction;  ///< --crease-fraction
  double angle = CreaseMergeOptions{}.crease_angle_deg;        ///< --crease-merge-angle
  void add_to(CLI::App& app);
  /// Whether to merge for a segmentation made in `mode`.
  bool enabled(SegmentMode mode) const { return !off && mode == SegmentMode::kFeatures; }
  /// The options; throws OptionError for values out of range.
  CreaseMergeOptions to_options() const;
};

/// Load flags shared by commands that read a mesh.
struct LoadFlags {
  bool weld = false;
  double weld_tolerance = 0.0;
  void add_to(CLI::App& app);
  LoadOptions to_options() const;
};

/// A distinct, deterministic colour per region id (golden-ratio hue steps).
Rgb region_colour(int region);

/// Loads `path`, prints load warnings to stderr (unless quiet), returns the mesh.
LoadedMesh load_input(const std::string& path, const LoadFlags& flags, bool quiet);

/// JSON text of a segmentation (mode, options, regions, timings). `automatic_regions`: the count was chosen by
/// the parts rule.
std::string segmentation_json(const Segmentation& seg, const SegmentOptions& options, const std::string& input,
                              SegmentMode mode = SegmentMode::kFeatures, bool automatic_regions = false);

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
