#pragma once
// Volume input shared by the commands that take a mesh (`basin segment`, `basin decimate`): instead of a mesh
// file, an isosurface of a volume (--volume FILE --iso V, or a built-in --shape NAME --resolution N), with
// its curvature taken from the volume (paper 4.1) as the segmentation height.
#include <CLI/CLI.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "basin/io.hpp"
#include "basin/mesh.hpp"
#include "basin/segment.hpp"
#include "basin/volume.hpp"
#include "cli.hpp"

namespace basin::cli {

/// The extracted, welded isosurface and the raw height of each of its vertices (total curvature from the
/// volume, eq. 3), for segment_with_heights.
struct VolumeInput {
  Mesh mesh;
  std::vector<double> height;
  std::string name;     ///< the volume file or "shape:NAME@RESOLUTION", for messages and reports
  std::string summary;  ///< one line: grid, iso-value, vertices, faces, curvature notes
};

/// The volume flags, mapped onto RawLayout, ShapeVolumeOptions and IsosurfaceOptions.
struct VolumeFlags {
  std::string volume;  ///< --volume FILE: .nrrd / .nhdr, or raw samples with --raw-dims
  std::string shape;   ///< --shape NAME: a built-in implicit volume
  int resolution = ShapeVolumeOptions{}.resolution;
  double noise = 0.0;  ///< --volume-noise: added to the samples (value units)
  uint32_t seed = 1;
  double iso = 0.0;
  std::string inside = "above";
  std::vector<int> raw_dims;
  std::vector<double> raw_spacing;
  std::string raw_type = "uchar", raw_endian = "little";
  uint64_t raw_header_bytes = 0;

  void add_to(CLI::App& app);
  /// True when --volume or --shape was given (the command then takes no input mesh).
  bool active() const { return !volume.empty() || !shape.empty(); }
  /// The volume file, or "shape:NAME@RESOLUTION".
  std::string name() const;
  /// Reads or samples the volume, extracts the isosurface and its curvature. Throws OptionError for bad flags
  /// (both --volume and --shape, a raw flag without --raw-dims, ...), IoError for the file, MeshError for an
  /// empty isosurface.
  VolumeInput load() const;
  /// With volume input the command's one positional argument is OUT: moves it from `input` to `output` and
  /// sets `input` to the volume's name (so outputs are still checked against it). Throws UsageError when both
  /// positionals are given with a volume, or OUT is missing without one.
  void resolve_positionals(std::string& input, std::string& output) const;
  /// Refuses (UsageError) the flags given that this input leaves unused: a volume flag with a mesh IN,
  /// --resolution without --shape, a raw flag without --raw-dims, --volume-seed without --volume-noise, and
  /// `load`'s --weld flags with a volume (the isosurface's vertices are shared already).
  void refuse_unused(const LoadFlags& load) const;

 private:
  const CLI::App* app_ = nullptr;
};

/// The mesh a command works on: the isosurface of `volume` when its flags are active (`volume_height` then
/// receives its raw heights, and the summary goes to stdout unless quiet), else the mesh file `input`
/// (load_input; `volume_height` is cleared). First refuses the flags the input leaves unused (refuse_unused).
LoadedMesh load_mesh_or_volume(const std::string& input, const LoadFlags& load, const VolumeFlags& volume,
                               bool quiet, std::vector<double>& volume_height);

/// segment_with_heights when `volume_height` is non-empty (a volume's curvature), else segment().
Segmentation segment_input(const Mesh& mesh, std::vector<double> volume_height,
                           const SegmentOptions& options);

}  // namespace basin::cli
