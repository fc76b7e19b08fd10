// Volume input flags and loading (see volume_input.hpp).
#include "volume_input.hpp"

#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>

#include "basin/error.hpp"
#include "cli.hpp"

namespace basin::cli {

void VolumeFlags::add_to(CLI::App& app) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const OptionRange kAnyFinite{-kInf, kInf, true, true}, kPositive{0, kInf, true, true};
  const char* group = "Volume input (instead of IN)";
  app_ = &app;
  app.add_option("--volume", volume, "Volume to take the isosurface of: .nrrd, .nhdr, or raw with --raw-dims")
      ->group(group);
  app.add_option("--shape", shape, "Built-in implicit volume: sphere, torus, cube, cylinder, union")
      ->group(group);
  app.add_option("--resolution", resolution, "Samples along the longest axis of --shape")
      ->capture_default_str()
      ->check(in_range(OptionType::kInteger, OptionRange::closed(8, 2048)))
      ->group(group);
  app.add_option("--volume-noise", noise, "Uniform noise in [-A, A] added to every sample (value units)")
      ->check(in_range(OptionType::kReal, OptionRange::at_least(0)))
      ->group(group);
  app.add_option("--volume-seed", seed, "Seed of --volume-noise")
      ->capture_default_str()
      ->check(in_range(OptionType::kInteger, OptionRange::closed(0, 4294967295.0)))
      ->group(group);
  app.add_option("--iso", iso, "Iso-value of the surface")
      ->capture_default_str()
      ->check(in_range(OptionType::kReal, kAnyFinite))
      ->group(group);
  app.add_option("--inside", inside, "Side of the iso-value that is solid: above (CT, density), below (SDF)")
      ->capture_default_str()
      ->group(group);
  app.add_option("--raw-dims", raw_dims, "Raw volume: samples along x y z")
      ->expected(3)
      ->check(in_range(OptionType::kInteger, OptionRange::closed(2, 65536)))
      ->group(group);
  app.add_option("--raw-spacing", raw_spacing, "Raw volume: spacing along x y z")
      ->expected(3)
      ->check(in_range(OptionType::kReal, kPositive))
      ->group(group);
  app.add_option("--raw-type", raw_type, "Raw volume: uchar, char, short, ushort, int, uint, float, double")
      ->capture_default_str()
      ->group(group);
  app.add_option("--raw-endian", raw_endian, "Raw volume: little, big")->capture_default_str()->group(group);
  app.add_option("--raw-header-bytes", raw_header_bytes, "Raw volume: bytes to skip before the samples")
      ->group(group);
}

namespace {

Volume read_volume(const VolumeFlags& f) {
  if (!f.shape.empty()) {
    ShapeVolumeOptions o;
    o.resolution = f.resolution;
    o.noise = f.noise;
    o.seed = f.seed;
    return make_shape_volume(f.shape, o);
  }
  Volume v;
  if (!f.raw_dims.empty()) {
    RawLayout layout;
    for (int a = 0; a < 3; ++a) {
      layout.dims[a] = f.raw_dims[a];
      if (!f.raw_spacing.empty()) layout.spacing[a] = f.raw_spacing[a];
    }
    layout.type = parse_scalar_type(f.raw_type);
    if (f.raw_endian != "little" && f.raw_endian != "big")
      throw OptionError("--raw-endian must be little or big");
    layout.endian = f.raw_endian == "big" ? Endian::kBig : Endian::kLittle;
    layout.header_bytes = f.raw_header_bytes;
    v = read_raw(f.volume, layout);
  } else {
    if (!f.raw_spacing.empty() || f.raw_header_bytes > 0) {
      throw OptionError("--raw-spacing and --raw-header-bytes need --raw-dims");
    }
    v = load_volume(f.volume);
  }
  if (f.noise > 0) add_volume_noise(v, f.noise, f.seed);
  return v;
}

}  // namespace

VolumeInput VolumeFlags::load() const {
  if (!volume.empty() && !shape.empty()) throw OptionError("give --volume or --shape, not both");
  if (!active()) throw OptionError("no volume given (--volume FILE or --shape NAME)");
  if (!(noise >= 0) || !std::isfinite(noise)) throw OptionError("--volume-noise must be a number >= 0");
  IsosurfaceOptions iso_options;
  iso_options.iso = iso;
  iso_options.inside = parse_inside(inside);
  const Volume v = read_volume(*this);
  VolumeSurface s = volume_surface(v, iso_options);
  VolumeInput in;
  in.name = name();
  std::ostringstream line;
  line << in.name << ": " << v.dims[0] << " x " << v.dims[1] << " x " << v.dims[2] << " samples, iso " << iso
       << " (inside " << inside << "): " << s.mesh.n_vertices() << " vertices, " << s.mesh.n_faces()
       << " faces";
  if (s.border_vertices > 0) line << ", " << s.border_vertices << " vertices capping the grid's border";
  if (s.curvature.degenerate > 0)
    line << ", " << s.curvature.degenerate << " vertices with no gradient (height 0)";
  in.summary = line.str();
  in.mesh = std::move(s.mesh);
  in.height = std::move(s.curvature.total);
  return in;
}

void VolumeFlags::resolve_positionals(std::string& input, std::string& output) const {
  if (!active()) {
    if (output.empty())
      throw UsageError("missing OUT (give IN OUT, or --volume FILE / --shape NAME and OUT)");
    return;
  }
  if (!output.empty()) throw UsageError("with --volume or --shape, give only OUT (the volume replaces IN)");
  output = input;
  input = name();
}

void VolumeFlags::refuse_unused(const LoadFlags& load) const {
  if (app_ == nullptr) return;
  const std::vector<std::string> raw = {"--raw-spacing", "--raw-type", "--raw-endian", "--raw-header-bytes"};
  if (!active()) {
    std::vector<std::string> flags = {"--iso", "--inside", "--resolution", "--volume-noise", "--volume-seed", "--raw-dims"};
    flags.insert(flags.end(), raw.begin(), raw.end());
    refuse_given(*app_, flags, "applies to volume input (--volume or --shape), not to a mesh IN");
    return;
  }
  load.refuse_unused("the isosurface of a volume has its vertices shared already");
  if (!volume.empty() && !shape.empty()) throw OptionError("give --volume or --shape, not both");
  if (!shape.empty()) {
    std::vector<std::string> flags = {"--raw-dims"};
    flags.insert(flags.end(), raw.begin(), raw.end());
    refuse_given(*app_, flags, "applies to a raw --volume file, not to --shape");
  } else {
    refuse_given(*app_, {"--resolution"}, "applies to --shape only (a --volume file has its own grid)");
    if (raw_dims.empty()) refuse_given(*app_, raw, "needs --raw-dims (without it the volume is read as NRRD)");
  }
  if (!(noise > 0)) refuse_given(*app_, {"--volume-seed"}, "needs a --volume-noise above 0 (it seeds the noise)");
}

std::string VolumeFlags::name() const {
  return shape.empty() ? volume : "shape:" + shape + "@" + std::to_string(resolution);
}

LoadedMesh load_mesh_or_volume(const std::string& input, const LoadFlags& load, const VolumeFlags& volume,
                               bool quiet, std::vector<double>& volume_height) {
  volume_height.clear();
  volume.refuse_unused(load);
  if (!volume.active()) return load_input(input, load, quiet);
  VolumeInput v = volume.load();
  if (!quiet) std::cout << v.summary << "\n";
  LoadedMesh m;
  m.mesh = std::move(v.mesh);
  m.report.format = "volume";
  m.report.vertices_read = m.mesh.n_vertices();
  m.report.faces_read = m.mesh.n_faces();
  volume_height = std::move(v.height);
  return m;
}

Segmentation segment_input(const Mesh& mesh, std::vector<double> volume_height,
                           const SegmentOptions& options) {
  if (volume_height.empty()) return segment(mesh, options);
  return segment_with_heights(mesh, std::move(volume_height), options);
}

}  // namespace basin::cli
