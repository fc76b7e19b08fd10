#pragma once
// Volumes (paper, 4.1): a scalar grid read from NRRD or raw binary or sampled from built-in implicit shapes,
// its isosurface extracted by marching cubes, and the isosurface's curvature taken from the volume itself
// (eqs. 1-3) rather than from the triangles, ready for segment_with_heights (segment.hpp).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "basin/mesh.hpp"

namespace basin {

/// A scalar field on a regular axis-aligned grid. Sample (i, j, k) lies at origin + (i sx, j sy, k sz) and is
/// stored at values[i + nx (j + ny k)] (x fastest, as NRRD and raw dumps store it).
struct Volume {
  std::array<int, 3> dims{0, 0, 0};        ///< samples per axis
  std::array<double, 3> spacing{1, 1, 1};  ///< distance between samples per axis, > 0
  std::array<double, 3> origin{0, 0, 0};   ///< position of sample (0, 0, 0)
  std::vector<float> values;               ///< dims[0] * dims[1] * dims[2] samples

  size_t size() const { return static_cast<size_t>(dims[0]) * dims[1] * dims[2]; }
  size_t index(int i, int j, int k) const {
    return static_cast<size_t>(i) +
           static_cast<size_t>(dims[0]) * (static_cast<size_t>(j) + static_cast<size_t>(dims[1]) * k);
  }
  float at(int i, int j, int k) const { return values[index(i, j, k)]; }
};

/// A zero-filled volume. Throws OptionError for a dimension < 2, more than 2^31 samples, or a spacing that is
/// not a finite number > 0.
Volume make_volume(std::array<int, 3> dims, std::array<double, 3> spacing = {1, 1, 1},
                   std::array<double, 3> origin = {0, 0, 0});

// ---- Files -----------------------------------------------------------------------------------------------

/// Sample types of NRRD and raw files (NRRD's names: uchar, char, short, ushort, int, uint, float, double).
enum class ScalarType { kUInt8, kInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat, kDouble };
enum class Endian { kLittle, kBig };

/// Bytes per sample.
int scalar_size(ScalarType t);
/// NRRD's canonical name ("uchar", "short", ...).
const char* to_string(ScalarType t);
/// Any of NRRD's names for the supported types ("uint8", "unsigned char", "int16_t", ...); throws
/// OptionError.
ScalarType parse_scalar_type(const std::string& name);

/// Reads a NRRD volume: `.nrrd` with the data attached after the header's blank line, or `.nhdr` (any header
/// whose "data file" names a single file, relative to the header's folder). Supported: dimension 3, the eight
/// types above, encodings raw and ascii, either endian, "byte skip" (including -1: the data ends the file)
/// and "line skip", spacing from "spacings" or from the lengths of "space directions" (an oblique or mirrored
/// frame is dropped: the grid is placed axis-aligned), origin from "space origin". Values are converted to
/// float. Throws IoError naming the file (and, for a detached data file, that file) when it is missing, the
/// magic or a field is malformed, a required field (type, dimension, sizes, encoding; endian for multi-byte
/// raw data) is absent, the header is inconsistent (sizes count differs from the dimension, ...), or the data
/// is shorter than the sizes need.
Volume read_nrrd(const std::string& path);

struct NrrdWriteOptions {
  ScalarType type = ScalarType::kFloat;  ///< integer types round to nearest and clamp to the type's range
  Endian endian = Endian::kLittle;
  /// Detached data: write the header to `path` and the raw data beside it (the header's stem + ".raw").
  /// Implied when `path` ends in ".nhdr".
  bool detached = false;
};

/// Writes a NRRD file (NRRD0004, raw encoding, "space directions" and "space origin"). Files are written
/// atomically (temporary file, then rename). Throws IoError(kWrite) naming the file.
void write_nrrd(const Volume& volume, const std::string& path, const NrrdWriteOptions& options = {});

/// A headerless dump: samples x fastest, from byte `header_bytes` on.
struct RawLayout {
  std::array<int, 3> dims{0, 0, 0};
  std::array<double, 3> spacing{1, 1, 1};
  std::array<double, 3> origin{0, 0, 0};
  ScalarType type = ScalarType::kUInt8;
  Endian endian = Endian::kLittle;
  uint64_t header_bytes = 0;
};

/// Reads raw binary samples with the layout given by the caller. The file must be exactly header_bytes plus
/// dims x sample size long (anything else means the layout is wrong): IoError naming the file and both sizes.
Volume read_raw(const std::string& path, const RawLayout& layout);

/// read_nrrd for ".nrrd" and ".nhdr"; IoError(kUnknownFormat) otherwise (raw files need a RawLayout).
Volume load_volume(const std::string& path);

// ---- Built-in implicit volumes
// -----------------------------------------------------------------------------

struct ShapeVolumeOptions {
  /// Samples along the longest axis of the shape's sampling box (the others follow at the same spacing);
  /// >= 8.
  int resolution = 64;
  /// Uniform noise in [-noise, +noise] added to every sample, in the volume's value units, which for the
  /// built-in shapes (signed distances) are lengths: 0.5 * spacing moves the surface by up to half a voxel.
  double noise = 0.0;
  uint32_t seed = 1;  ///< seed of the noise
};

/// Names accepted by make_shape_volume: sphere (radius 1), torus (tube centre radius 1, tube radius 0.4, axis
/// z), cube ([-1, 1]^3), cylinder (radius 1, height 2, axis z, flat caps), union (the cube with a sphere of
/// radius 0.75 centred on its top face, the paper's Fig. 1 setting of two bodies meeting in a concave
/// crease).
std::vector<std::string> shape_volume_names();

/// Samples the named shape's negated signed distance (positive inside, so the surface is the iso-value 0 with
/// Inside::kAbove) on a grid covering its bounding box plus a margin of 10% and 2 samples, then adds the
/// noise. The shapes match those of shapes.hpp. Throws OptionError for an unknown name, a resolution below 8
/// or above 2048, or a negative noise.
Volume make_shape_volume(const std::string& name, const ShapeVolumeOptions& options = {});

/// Adds uniform noise in [-amplitude, +amplitude] (value units) to every sample, from `seed`.
void add_volume_noise(Volume& volume, double amplitude, uint32_t seed);

// ---- Isosurface -------------------------------------------------------------------------------------------

/// Which side of the iso-value is the solid. CT and density data are kAbove (bone is bright); signed distance
/// fields with negative inside are kBelow. Triangles are oriented with their normals pointing out of the
/// solid.
enum class Inside { kAbove, kBelow };
Inside parse_inside(const std::string& s);  ///< "above", "below"; throws OptionError
const char* to_string(Inside s);

struct IsosurfaceOptions {
  double iso = 0.0;
  Inside inside = Inside::kAbove;
};

struct Isosurface {
  MeshArrays arrays;           ///< welded: one vertex per crossed grid edge, shared by the cells around it
  size_t border_vertices = 0;  ///< vertices on the caps where the solid meets the grid's border (see below)
};

/// Marching cubes with a consistent face-ambiguity rule, producing a closed, edge- and vertex-manifold,
/// consistently oriented triangle mesh whatever the data.
///
/// The case table is not typed in: it is derived in code (at first use) for every corner sign pattern and
/// every decision on the ambiguous faces, by tracing on the cube's six faces the segments that separate
/// inside from outside corners and joining them into loops, each triangulated as a fan. A face with two
/// diagonally opposite inside corners is decided by the asymptotic decider (the sign of the bilinear
/// interpolant's saddle, fa*fc - fb*fd with f = value - iso), computed from the face's four samples alone, so
/// the two cells sharing the face always cut it alike: the mesh is closed and manifold across cells by
/// construction, unlike a fixed 256-entry table whose ambiguous cases can leave holes. Inside a cell each
/// loop is a disk (the "tunnel" of some interior-ambiguous cases is never built); that keeps every vertex a
/// single fan.
///
/// Samples exactly at the iso-value count as outside; edge crossings are kept at least 1/1000 of an edge away
/// from a sample so no two vertices coincide. The grid is treated as surrounded by outside samples, so a
/// solid that reaches the border is capped there (cap vertices half a spacing outside the grid) and the mesh
/// stays closed. Throws OptionError for a volume smaller than 2 samples along an axis or a non-finite
/// iso-value.
Isosurface extract_isosurface(const Volume& volume, const IsosurfaceOptions& options = {});

// ---- Curvature from the volume (4.1, eqs. 1-3) -----------------------------------------------------------

struct VolumeCurvatureOptions {
  Inside inside = Inside::kAbove;  ///< fixes the outward normal, hence the sign of H
  /// Fig. 8: total curvatures below this (in 1/length, the volume's spacing units) become exactly 0. 0 = off.
  double flat = 0.0;
};

/// Per point: mean curvature H, Gaussian curvature K, total curvature D = sqrt(4H^2 - 2K) = sqrt(k1^2 +
/// k2^2).
struct VolumeCurvature {
  std::vector<double> mean;      ///< H = (k1 + k2) / 2, > 0 where the surface is convex (a sphere: 1/r)
  std::vector<double> gaussian;  ///< K = k1 k2 (a sphere: 1/r^2; the torus's inner hull: < 0)
  std::vector<double> total;     ///< D, after the flat threshold; the height for segment_with_heights
  size_t degenerate = 0;         ///< points where the gradient vanished; their H, K and D are 0
};

/// Curvature of the level set through each point (x, y, z triples, in the volume's coordinates).
///
/// The gradient and Hessian of the field are taken by central differences at the samples (divided by each
/// axis's spacing, so anisotropic grids are handled; a sample on the grid's border takes its inner
/// neighbour's derivatives), interpolated trilinearly to the point (points outside the grid are clamped onto
/// it), and put into eqs. 1 and 2. Eq. 1 as printed is div(grad phi / |grad phi|) = k1 + k2 (its denominator
/// lacks the 2 of a mean), so it is halved: then eq. 3 is k1^2 + k2^2 as the paper intends (its 2K^2 is a
/// typo for 2K). Eq. 1's sign is that of the normal grad phi / |grad phi|, which points out of the solid for
/// Inside::kBelow and into it for kAbove; H is negated for kAbove so that it is positive on convex parts
/// either way. K and D do not depend on the sign of phi. Rounding can make 4H^2 - 2K slightly negative; D is
/// then 0.
VolumeCurvature volume_curvature(const Volume& volume, const std::vector<double>& xyz,
                                 const VolumeCurvatureOptions& options = {});

/// An extracted, welded isosurface as a Mesh with its curvature from the volume (the CLI's volume input).
struct VolumeSurface {
  Mesh mesh;
  VolumeCurvature curvature;  ///< per vertex of `mesh`
  size_t border_vertices = 0;
};

/// extract_isosurface, from_arrays, then volume_curvature at the vertices (same inside convention). Throws
/// MeshError when the iso-value crosses no grid edge (an empty surface).
VolumeSurface volume_surface(const Volume& volume, const IsosurfaceOptions& iso, double flat = 0.0);

}  // namespace basin
