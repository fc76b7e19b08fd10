#pragma once
// The per-file work of `basin decimate` and `basin segment` (their work flags, checked once, and what they do
// to one mesh), shared with `basin batch`, which runs it over many files.
#include <CLI/CLI.hpp>

#include <limits>
#include <string>
#include <vector>

#include "basin/attribute_transfer.hpp"
#include "basin/decimate.hpp"
#include "basin/decimate_options.hpp"
#include "basin/io.hpp"
#include "basin/segment.hpp"
#include "cli.hpp"
#include "materials.hpp"

namespace basin::cli {

/// What one file's work did, for summaries (`basin batch` writes it to batch.csv).
struct FileResult {
  size_t faces_in = 0, faces_out = 0;
  /// decimate: the largest error as a fraction of the bounding-box diagonal; segment: NaN (none).
  double error = std::numeric_limits<double>::quiet_NaN();
  size_t regions = 0;                 ///< regions of the segmentation, 0 when there was none
  std::string stop;                   ///< decimate: why it stopped
  std::vector<std::string> warnings;  ///< load warnings, then the output format's losses and the run's own
  std::vector<std::string> files_read;  ///< the input's side files (LoadReport::files_read)
};

/// The flags of `basin segment` that shape its output (not the paths of side outputs).
struct SegmentWork {
  SegmentFlags seg;
  LoadFlags load;
  bool binary = false;
  void add_to(CLI::App& app);
  /// Loads `input`, segments it and writes `output` with one colour per region. Throws like the command.
  FileResult run(const std::string& input, const std::string& output) const;
};

/// The flags of `basin decimate` that shape its output (not the label files, JSON or volume input).
struct DecimateWork {
  /// The flags as parsed: one per row of decimate_option_table(), over DecimateOptions{} but for the CLI's
  /// own ratio, 0.1 (a command line usually wants far fewer faces than the library's half).
  DecimateOptions values = cli_defaults();
  std::string preserve;  ///< --preserve-boundaries: "" (none), "lock" or "preserve"
  bool binary = false;
  std::string labels_source =
      "auto";  ///< --labels-from: how the input's materials join the labels (materials.hpp)
  SegmentFlags seg;
  CreaseMergeFlags crease;
  LoadFlags load;
  std::string lods;  ///< --lods: ratios of a LOD chain, "0.5,0.25,0.1" (empty: one output)
  void add_to(CLI::App& app);
  /// The --lods ratios (empty without the flag). Throws UsageError for a list that is not decreasing ratios
  /// in (0, 1).
  std::vector<double> lod_ratios() const;
  /// refuse_output for the files a run writes: OUT, or with --lods each level's (OUT itself is not written),
  /// and refuse_unwritable_format for OUT, whose extension names every level's format.
  void refuse_overwriting_input(const std::string& input, const std::string& output) const;
  /// The labels to decimate with from a segmentation this command made: crease-merged unless turned off
  /// (CreaseMergeFlags). `regions` gets their count.
  std::vector<int32_t> labels_from(const Mesh& mesh, const Segmentation& s, size_t* regions) const;
  /// To call from the command's parse callback: a bare --preserve-boundaries means preserve.
  void finish_parse();
  /// The decimation options the flags say (no labels yet). Throws OptionError or UsageError for bad flags.
  DecimateOptions to_options() const;
  /// Whether the mesh is segmented first: a boundary policy and no labels given.
  bool segments() const { return !preserve.empty(); }
  /// Refuses (UsageError) the segmentation and crease-merge flags given that the run leaves unused: all of
  /// them when `why_unsegmented` is not empty (it says why nothing is segmented), else those the mode leaves
  /// unused (CreaseMergeFlags::refuse_unused). The caller knows whether it segments.
  void refuse_unused_segmentation(const std::string& why_unsegmented) const;
  /// Why a run given no label file does not segment, or "" when it does: --labels-from materials, or no
  /// boundary policy and no labels to write (`writes_labels`; `labels_flag` names the flag that asks for them,
  /// "" where the command has none).
  std::string why_unsegmented(bool writes_labels = false, const std::string& labels_flag = "") const;
  /// Writes the decimated mesh, with one colour per region when `report` carries labels. With `in` (the
  /// loaded input, its attributes now the output's): the attributes, and the input's materials (for glTF
  /// with its textures and images), each face with the material of the input face it was (InputCarried).
  /// `textures`: base_color_textures_for(*in, output), for a run that saves several outputs (LOD levels)
  /// from one input; null: worked out here.
  void save(const Mesh& mesh, const DecimateReport& report, const std::string& output,
            const LoadedMesh* in = nullptr, const CornerAttributes* attributes = nullptr,
            const std::vector<EncodedImage>* textures = nullptr) const;
  /// With --lods: decimates `in` to every level in one run and writes each to lod_path(output, i). Returns
  /// the levels (the last is the deepest). The caller has called refuse_overwriting_input.
  std::vector<Lod> run_lods(LoadedMesh& in, const DecimateOptions& o, const std::string& input,
                            const std::string& output) const;
  /// Loads `input`, segments it when segments(), decimates and writes `output`. Throws like the command.
  FileResult run(const std::string& input, const std::string& output) const;

 private:
  static DecimateOptions cli_defaults() {
    DecimateOptions o;
    o.ratio = 0.1;
    return o;
  }
  const CLI::App* app_ = nullptr;
  CLI::Option* max_error_option_ = nullptr;
  CLI::Option* preserve_option_ = nullptr;
  CLI::Option* keep_borders_option_ = nullptr;

 public:
  /// `o` for the mesh `in` loaded: an input with attributes (a textured asset) lets its mesh borders move
  /// along themselves unless --keep-borders was given (see docs/cli.md, Textured assets).
  DecimateOptions for_input(DecimateOptions o, const LoadedMesh& in) const;
};

/// What an output made of faces of a loaded input carries of it (`basin decimate`'s outputs, `basin extract`'s
/// regions): its attributes, and each face's material (that of the input face it was: glTF primitives, OBJ
/// usemtl with or without a library, a PLY's TextureFile) with the base colour textures the output's format
/// needs. Holds what `so` points at.
struct InputCarried {
  std::vector<int32_t> face_material;
  /// Each face's part names (OBJ o and g, glTF node and mesh): the input face's.
  std::vector<int32_t> face_name;
  std::vector<EncodedImage> own_textures;
  /// Points `so` at them. `source_face[f]`: the input face output face f was; `attributes`: the output's (one
  /// wedge per corner), null for the input's own; `textures`: base_color_textures_for(in, output), null to
  /// work them out here.
  void apply(SaveOptions& so, const LoadedMesh& in, const std::vector<int32_t>& source_face,
             const CornerAttributes* attributes, const std::string& output,
             const std::vector<EncodedImage>* textures = nullptr);
};

/// decimate() on a loaded mesh: with its attributes when it has them (seams kept, attributes carried into
/// in.attributes), else positions only.
DecimateReport decimate_loaded(LoadedMesh& in, const DecimateOptions& options);

/// The base colour textures (base_color_textures) an output at `output` needs from `in`: where its format
/// holds them otherwise than the input's (glTF to OBJ, OBJ to glTF); empty otherwise.
std::vector<EncodedImage> base_color_textures_for(const LoadedMesh& in, const std::string& output);

/// Where LOD `level` (0 for the first) of a chain written as `output` goes: <stem>_LOD<level + 1>.<ext> beside
/// it, the naming Unity and Unreal import as LOD groups.
std::string lod_path(const std::string& output, size_t level);

/// The warnings of a decimation run `r` with options `o`, as `basin decimate` prints them after
/// "basin: IN: warning: " and lists them in its JSON (and `basin batch` in its rows): separate parts removed,
/// texture seams given up, a stop above the target (with what pinned it when that is the kept mesh borders).
/// For level `level` of a LOD chain of `levels` (0: one output), each starts "LOD<level + 1> "; a chain gives
/// its texture seams up for every level at once (each reports the same count), so only the first says so.
std::vector<std::string> run_warnings(const DecimateReport& r, const DecimateOptions& o, size_t level = 0,
                                      size_t levels = 0);
/// run_warnings of every level of a LOD chain, in order.
std::vector<std::string> run_warnings(const std::vector<Lod>& levels, const DecimateOptions& o);

/// The load's warnings, what the output's format leaves out (`lost`, not_written()) and the run's own (`run`,
/// run_warnings), in the order `basin decimate` prints them: its JSON's "warnings", a batch row's.
std::vector<std::string> all_warnings(const LoadedMesh& in, const std::vector<std::string>& lost,
                                      const std::vector<std::string>& run);

/// Colours one per face from region ids (region_colour).
std::vector<Rgb> region_colours(const std::vector<int32_t>& labels);

}  // namespace basin::cli
