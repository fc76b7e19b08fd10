// bench/quality: every corpus mesh (bench/corpus.tsv) taken to a few face ratios by basin (plain, lock,
// preserve) and by the peers (meshoptimizer plain and with vertices split per region, OpenMesh's Decimater),
// all to the same face count, each output measured against the input; one table as CSV and Markdown, with
// summary lines that make issue 14's quality bars visible. Run through the wrapper script bench/quality.
//
// Textured assets (kind `asset`) get two more rows: basin with their attributes (`textured`, as `basin
// decimate` runs it: seams kept, attributes carried, open borders free to move along themselves) and
// meshoptimizer on the split-vertex buffer a glTF holds (`meshopt-uv`: one vertex per wedge, so its seams
// are where copies share a position), each with the UV and normal error of issue 16 beside the distances.
//
// Labels are what `basin decimate --preserve-boundaries preserve` decimates with: the features-mode
// segmentation, then the crease merge. Distances are fractions of the input's bounding-box diagonal; boundary
// and crease keeping use basin compare's tolerance, spacing and crease angle (CompareOptions).
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "basin/attribute_transfer.hpp"
#include "basin/compare.hpp"
#include "basin/crease_merge.hpp"
#include "basin/decimate.hpp"
#include "basin/decimate_options.hpp"
#include "basin/io.hpp"
#include "basin/metrics.hpp"
#include "basin/parts.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "bench_shapes.hpp"
#include "peers.hpp"

namespace {

namespace fs = std::filesystem;
using basin::Mesh;

enum class Method { kPlain, kLock, kPreserve, kMeshopt, kMeshoptRegions, kOpenMesh, kTextured, kMeshoptUv };
constexpr Method kAllMethods[] = {Method::kPlain,    Method::kLock,           Method::kPreserve,
                                  Method::kMeshopt,  Method::kMeshoptRegions, Method::kOpenMesh,
                                  Method::kTextured, Method::kMeshoptUv};
constexpr Method kPeers[] = {Method::kMeshopt, Method::kMeshoptRegions, Method::kOpenMesh};

/// The methods that decimate a mesh with its attributes: they run on textured assets only.
bool with_attributes(Method m) { return m == Method::kTextured || m == Method::kMeshoptUv; }

const char* name_of(Method m) {
  switch (m) {
    case Method::kPlain:
      return "plain";
    case Method::kLock:
      return "lock";
    case Method::kPreserve:
      return "preserve";
    case Method::kMeshopt:
      return "meshopt";
    case Method::kMeshoptRegions:
      return "meshopt-regions";
    case Method::kOpenMesh:
      return "openmesh";
    case Method::kTextured:
      return "textured";
    case Method::kMeshoptUv:
      return "meshopt-uv";
  }
  return "?";
}

struct Args {
  std::string manifest, shared, out = "bench/results";
  std::vector<double> ratios{0.1, 0.02, 0.01};
  std::string only;  ///< regex on the mesh name; empty: all
  std::vector<Method> methods{std::begin(kAllMethods), std::end(kAllMethods)};
  size_t samples = basin::SampleOptions{}.samples;
  int threads = 0;
  size_t max_faces = 0;  ///< 0: no limit
  /// --set NAME=VALUE: decimate options of basin's methods other than their defaults (a default measured
  /// on the corpus before it is changed)
  std::vector<std::pair<const basin::OptionField<basin::DecimateOptions>*, double>> sets;
};

const char* const kUsage =
    "usage: quality --manifest FILE [--shared DIR] [--out DIR] [--ratios 0.1,0.02,0.01] [--only REGEX]\n"
    "               [--methods plain,lock,preserve,meshopt,meshopt-regions,openmesh,textured,meshopt-uv]\n"
    "               [--samples N]\n"
    "               [--threads N] [--max-faces N] [--set NAME=VALUE ...]\n"
    "  --set: a basin decimate option by its batch/C API name (seam_weight=0.3, placement=endpoint), for\n"
    "         plain, lock, preserve and textured\n";

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(s);
  while (std::getline(in, item, sep)) out.push_back(item);
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

[[noreturn]] void usage_error(const std::string& what) {
  std::cerr << "quality: " << what << "\n" << kUsage;
  std::exit(2);
}

/// NAME=VALUE of --set: a row of decimate_option_table() and its value (a choice by its name).
std::pair<const basin::OptionField<basin::DecimateOptions>*, double> parse_set(const std::string& arg) {
  const size_t eq = arg.find('=');
  if (eq == std::string::npos) usage_error("--set takes NAME=VALUE, not '" + arg + "'");
  const std::string name = arg.substr(0, eq), value = arg.substr(eq + 1);
  for (const auto& row : basin::decimate_option_table()) {
    if (name != row.name) continue;
    if (name == "ratio" || name == "target_faces") usage_error("--set " + name + ": use --ratios");
    if (row.type == basin::OptionType::kChoice) {
      for (size_t k = 0; k < row.choices.size(); ++k) {
        if (value == row.choices[k]) return {&row, static_cast<double>(k)};
      }
      usage_error("--set " + name + ": unknown choice '" + value + "'");
    }
    if (row.type == basin::OptionType::kBool) {
      if (value == "true" || value == "1") return {&row, 1.0};
      if (value == "false" || value == "0") return {&row, 0.0};
      usage_error("--set " + name + ": true or false, not '" + value + "'");
    }
    size_t used = 0;
    double v = 0;
    try {
      v = std::stod(value, &used);
    } catch (const std::logic_error&) {
      used = 0;
    }
    if (used == 0 || used != value.size() || !basin::option_admits(row, v)) {
      usage_error("--set " + name + ": bad value '" + value + "'");
    }
    return {&row, v};
  }
  usage_error("--set: no decimate option named '" + name + "'");
}

Args parse_args(int argc, char** argv) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      std::cout << kUsage;
      std::exit(0);
    }
    if (i + 1 >= argc) usage_error(flag + " needs a value");
    const std::string value = argv[++i];
    try {
      if (flag == "--manifest") {
        a.manifest = value;
      } else if (flag == "--shared") {
        a.shared = value;
      } else if (flag == "--out") {
        a.out = value;
      } else if (flag == "--only") {
        a.only = value;
      } else if (flag == "--ratios") {
        a.ratios.clear();
        for (const std::string& r : split(value, ',')) a.ratios.push_back(std::stod(r));
      } else if (flag == "--methods") {
        a.methods.clear();
        for (const std::string& m : split(value, ',')) {
          bool known = false;
          for (Method k : kAllMethods) {
            if (m != name_of(k)) continue;
            a.methods.push_back(k);
            known = true;
          }
          if (!known) usage_error("unknown method '" + m + "'");
        }
      } else if (flag == "--samples") {
        a.samples = std::stoul(value);
      } else if (flag == "--threads") {
        a.threads = std::stoi(value);
      } else if (flag == "--max-faces") {
        a.max_faces = std::stoul(value);
      } else if (flag == "--set") {
        a.sets.push_back(parse_set(value));
      } else {
        usage_error("unknown option " + flag);
      }
    } catch (const std::logic_error&) {
      usage_error("bad value '" + value + "' for " + flag);
    }
  }
  if (a.manifest.empty()) usage_error("--manifest is required");
  if (a.shared.empty()) a.shared = (fs::path(a.manifest).parent_path() / ".." / ".." / "shared").string();
  for (double r : a.ratios) {
    if (!(r > 0 && r <= 1)) usage_error("every ratio must be in (0, 1]");
  }
  if (a.samples < 1) usage_error("--samples must be >= 1");
  if (a.threads < 0 || a.threads > 1024) usage_error("--threads must be in [0, 1024]");
  return a;
}

// ---- the corpus ----

struct Entry {
  std::string name, source, kind;
  std::string labels;  ///< a label file relative to the shared folder (one label per face), or empty
};

/// Lines of `name<TAB>source<TAB>kind[<TAB>labels=PATH]`; '#' starts a comment line.
std::vector<Entry> read_manifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read the manifest " + path);
  std::vector<Entry> entries;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty() || line[0] == '#') continue;
    const std::vector<std::string> f = split(line, '\t');
    const std::string labels_key = "labels=";
    if ((f.size() != 3 && f.size() != 4) || (f.size() == 4 && f[3].rfind(labels_key, 0) != 0)) {
      throw std::runtime_error(path + ":" + std::to_string(number) +
                               ": want name, source, kind and optionally labels=PATH, tab-separated");
    }
    entries.push_back({f[0], f[1], f[2], f.size() == 4 ? f[3].substr(labels_key.size()) : std::string()});
  }
  return entries;
}

/// `shape:NAME:DENSITY[:irregular,rotate]`, `bench:NAME:FACES`, `textured:sphere:FACES` (bench_shapes.hpp's
/// sphere with normals and a UV seam, into `mesh` and `textured`) or a path relative to the shared folder (kind
/// `asset`: welded on load, as `basin --weld` does, since UV seams split its vertices; and into `textured`
/// with its attributes, as `basin decimate` loads it). Returns false, with `skip` saying why, for a mesh that
/// is not there or is over `max_faces`. With a label file, its labels go to `labels` (absent: false too; a
/// count other than the mesh's faces: std::runtime_error).
bool load_entry(const Entry& e, const Args& a, Mesh& mesh, basin::LoadedMesh& textured, std::vector<int32_t>& labels,
                std::string& skip) {
  const std::vector<std::string> f = split(e.source, ':');
  if (f[0] == "shape" && (f.size() == 3 || f.size() == 4)) {
    basin::ShapeOptions o;
    o.density = std::stoi(f[2]);
    if (f.size() == 4) {
      for (const std::string& flag : split(f[3], ',')) {
        if (flag == "irregular") {
          o.irregular = true;
        } else if (flag == "rotate") {
          o.rotate = true;
        } else {
          throw std::runtime_error(e.name + ": unknown shape flag '" + flag + "'");
        }
      }
    }
    mesh = basin::make_shape(f[1], o).mesh;
  } else if (f[0] == "textured" && f.size() == 3 && f[1] == "sphere") {
    const basin::bench::Textured& t = basin::bench::textured_sphere(std::stol(f[2]));
    mesh = t.mesh;
    textured.mesh = t.mesh;
    textured.attributes = t.attributes;
  } else if (f[0] == "bench" && f.size() == 3) {
    const size_t faces = std::stoul(f[2]);
    if (a.max_faces > 0 && faces > a.max_faces) {
      skip = "over --max-faces";
      return false;
    }
    mesh = basin::bench::irregular_shape(f[1], static_cast<int64_t>(faces));
  } else {
    const fs::path path = fs::path(a.shared) / e.source;
    if (!fs::is_directory(path.parent_path())) {
      skip = path.parent_path().string() + " is absent";
      return false;
    }
    if (!fs::exists(path)) {
      skip = path.string() + " is absent";
      return false;
    }
    basin::LoadOptions lo;
    lo.weld = e.kind == "asset";
    mesh = basin::load_mesh(path.string(), lo).mesh;
    if (e.kind == "asset") textured = basin::load_mesh(path.string());
  }
  if (a.max_faces > 0 && mesh.n_faces() > a.max_faces) {
    skip = "over --max-faces";
    return false;
  }
  if (!e.labels.empty()) {
    const fs::path path = fs::path(a.shared) / e.labels;
    if (!fs::exists(path)) {
      skip = path.string() + " is absent";
      return false;
    }
    const std::vector<int> read = basin::read_labels(path.string());
    if (read.size() != mesh.n_faces()) {
      throw std::runtime_error(path.string() + ": " + std::to_string(read.size()) + " labels for the " +
                               std::to_string(mesh.n_faces()) + " faces of " + e.source + " as loaded");
    }
    labels.assign(read.begin(), read.end());
  }
  return true;
}

// ---- one row of the table ----

struct Row {
  std::string mesh, kind;
  size_t faces_in = 0, regions = 0;
  /// The vertices an output needs to keep the region boundaries within the tolerance on their own vertices
  /// (basin::boundary_vertex_needs; 0 without boundaries), the same on every row of a mesh.
  size_t boundary_needs = 0;
  double ratio = 0;
  size_t target = 0;
  Method method = Method::kPlain;
  size_t faces = 0, vertices = 0;  ///< vertices: the output's, those of its faces
  std::string stop;
  basin::SurfaceComparison surface;
  double crease_kept = NAN, boundary_kept = NAN;  ///< NaN: the input has no such curve
  /// With attributes: the 95th percentile of the UV error (texture widths) and of the normal error (unit-vector
  /// distance) at the output's samples (basin::attribute_error); NaN where the method or the input has none.
  double uv_p95 = NAN, normal_p95 = NAN;
  double seconds = 0;
  std::string note;
  bool ok = false;  ///< measured (false: the method or the measurement threw; `stop` says why)
};

/// What every method of one mesh is measured against.
struct Reference {
  const Mesh* mesh = nullptr;
  const basin::LoadedMesh* textured = nullptr;  ///< a textured asset as loaded with its attributes, or null
  std::vector<int32_t> labels;
  size_t regions = 0, boundary_needs = 0;
  std::vector<basin::Segment3> boundary, creases;
  double tolerance = 0, spacing = 0;  ///< absolute
};

/// The reference of `mesh`: its region labels are `given` (a label file's) if not empty, else the
/// segmentation's.
Reference make_reference(const Mesh& mesh, const basin::LoadedMesh& textured, const std::vector<int32_t>& given) {
  const basin::CompareOptions co;
  Reference r;
  r.mesh = &mesh;
  if (!textured.attributes.empty()) r.textured = &textured;
  if (given.empty()) {
    basin::CreaseMergeReport merge;
    r.labels = basin::merge_smooth_boundaries(
        mesh, basin::segment(mesh, basin::mode_options(basin::SegmentMode::kFeatures)).face_labels,
        co.crease_merge, &merge);
    r.regions = merge.regions_after;
  } else {
    r.labels = given;
    r.regions = std::set<int32_t>(given.begin(), given.end()).size();
  }
  const std::vector<int> labels(r.labels.begin(), r.labels.end());
  r.boundary = basin::label_boundary_segments(mesh, labels);
  r.creases = basin::sharp_edge_segments(mesh, co.crease_angle_deg);
  const double diagonal = basin::bbox_diagonal(mesh);
  r.tolerance = co.boundary_tolerance * diagonal;
  r.spacing = co.boundary_spacing * diagonal;
  r.boundary_needs = basin::boundary_vertex_needs(mesh, labels, r.tolerance).needed;
  return r;
}

double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

const char* peer_stop(size_t faces, size_t target) {
  return faces <= target ? "target reached" : "stopped short";
}

/// meshopt_run, timed, with the faces it reached and its stop in `row`; returns the indices written to `dst`.
size_t timed_meshopt(const basin::bench::MeshoptInput& mi, size_t target, std::vector<unsigned>& dst, Row& row) {
  const auto t0 = std::chrono::steady_clock::now();
  const size_t n = basin::bench::meshopt_run(mi, target, dst);
  row.seconds = seconds_since(t0);
  row.faces = n / 3;
  row.stop = peer_stop(row.faces, target);
  return n;
}

/// A peer's output faces that the mesh could not take, in the row's note.
void note_left_out(const basin::BuildReport& built, Row& row) {
  if (built.nonmanifold_faces + built.degenerate_faces == 0) return;
  row.note = std::to_string(built.nonmanifold_faces + built.degenerate_faces) +
             " non-manifold or degenerate faces left out of the measurement";
}

/// Runs `method` to `target` faces; fills faces, stop, seconds and note, and returns the output to measure
/// (with its attributes in `attributes`, for the methods with_attributes()).
Mesh run_method(const Reference& ref, Method method, size_t target, double ratio, const Args& args, Row& row,
                basin::CornerAttributes& attributes) {
  const int threads = args.threads;
  const Mesh& in = *ref.mesh;
  Mesh out;
  switch (method) {
    case Method::kPlain:
    case Method::kLock:
    case Method::kPreserve: {
      basin::DecimateOptions o;
      o.ratio = ratio;
      o.target_faces = target;
      o.threads = threads;
      // As basin decimate --preserve-boundaries (DecimateWork::for_input): its mesh borders move.
      if (method == Method::kPreserve) o.keep_borders = false;
      for (const auto& [row_of, v] : args.sets) row_of->set(o, v);
      if (method != Method::kPlain) {
        o.policy = method == Method::kLock ? basin::BoundaryPolicy::kLock : basin::BoundaryPolicy::kPreserve;
        o.face_labels = ref.labels;
      }
      out = in;
      const auto t0 = std::chrono::steady_clock::now();
      const basin::DecimateReport r = basin::decimate(out, o);
      row.seconds = seconds_since(t0);
      row.faces = r.faces_after;
      row.stop = basin::to_string(r.stop);
      break;
    }
    case Method::kMeshopt:
    case Method::kMeshoptRegions: {
      const basin::bench::MeshoptInput mi = method == Method::kMeshopt
                                                ? basin::bench::meshopt_input(in)
                                                : basin::bench::meshopt_input_split(in, ref.labels);
      std::vector<unsigned> dst;
      const size_t n = timed_meshopt(mi, target, dst, row);
      basin::BuildReport built;
      out = basin::bench::meshopt_output(in, mi, dst, n, &built);
      note_left_out(built, row);
      break;
    }
    case Method::kOpenMesh: {
      out = in;
      const auto t0 = std::chrono::steady_clock::now();
      basin::bench::openmesh_decimate(out, target);
      row.seconds = seconds_since(t0);
      row.faces = out.n_faces();
      row.stop = peer_stop(row.faces, target);
      break;
    }
    case Method::kTextured: {
      // As basin decimate runs a file with attributes (DecimateWork::for_input): its open borders move.
      basin::DecimateOptions o;
      o.ratio = ratio;
      o.target_faces = target;
      o.threads = threads;
      o.keep_borders = false;
      for (const auto& [row_of, v] : args.sets) row_of->set(o, v);
      out = ref.textured->mesh;
      attributes = ref.textured->attributes;
      const auto t0 = std::chrono::steady_clock::now();
      const basin::DecimateReport r = basin::decimate(out, attributes, o);
      row.seconds = seconds_since(t0);
      row.faces = r.faces_after;
      row.stop = basin::to_string(r.stop);
      if (r.hard_edges_given_up > 0) row.note = std::to_string(r.hard_edges_given_up) + " hard edges given up";
      if (r.texture_seams_given_up > 0) {
        row.note += (row.note.empty() ? "" : ", ") + std::to_string(r.texture_seams_given_up) + " texture seam edges given up";
      }
      break;
    }
    case Method::kMeshoptUv: {
      // One vertex per wedge at its vertex's position, as a glTF buffer holds the asset.
      const basin::LoadedMesh& t = *ref.textured;
      const basin::MeshArrays a = basin::to_arrays(t.mesh);
      const basin::CornerAttributes& ta = t.attributes;
      basin::bench::MeshoptInput mi;
      mi.source_vertex.assign(ta.wedge_count(), 0);
      for (size_t c = 0; c < ta.corners.size(); ++c) {
        mi.source_vertex[static_cast<size_t>(ta.corners[c])] = static_cast<unsigned>(a.triangles[c]);
      }
      for (unsigned v : mi.source_vertex) {
        for (int k = 0; k < 3; ++k) mi.positions.push_back(static_cast<float>(a.positions[3 * v + k]));
      }
      mi.indices.assign(ta.corners.begin(), ta.corners.end());
      std::vector<unsigned> dst;
      const size_t n = timed_meshopt(mi, target, dst, row);
      basin::MeshArrays b;
      b.positions = a.positions;
      b.triangles.resize(n);
      for (size_t c = 0; c < n; ++c) b.triangles[c] = static_cast<int32_t>(mi.source_vertex[dst[c]]);
      basin::BuildReport built;
      out = basin::from_arrays(b, &built);
      attributes.channels = ta.channels;
      attributes.stride = ta.stride;
      attributes.values = ta.values;
      const std::vector<int32_t> wedges(dst.begin(), dst.begin() + static_cast<long>(n));
      attributes.corners = basin::corners_of_built_faces(b, out, built, wedges);
      note_left_out(built, row);
      break;
    }
  }
  return out;
}

void measure(const Reference& ref, const Mesh& out, const basin::CornerAttributes& attributes, size_t samples,
             Row& row) {
  basin::SampleOptions so;
  so.samples = samples;
  row.surface = basin::compare_surfaces(*ref.mesh, out, so);
  row.vertices = 0;  // those of its faces (a peer's output keeps the input's unused positions)
  for (Mesh::VertexHandle v : out.vertices()) row.vertices += out.is_isolated(v) ? 0 : 1;
  if (with_attributes(row.method)) {
    const basin::LoadedMesh& t = *ref.textured;
    for (const basin::AttributeChannel& c : t.attributes.channels) {
      double& p95 = c.name == "TEXCOORD_0" ? row.uv_p95 : row.normal_p95;
      if (c.name != "TEXCOORD_0" && c.name != "NORMAL") continue;
      p95 = basin::attribute_error(t.mesh, t.attributes, out, attributes, c.name, so).p95;
    }
  }
  const std::vector<basin::Segment3> edges = basin::mesh_edge_segments(out);
  if (!ref.boundary.empty()) {
    row.boundary_kept =
        basin::boundary_keeping(ref.boundary, edges, ref.tolerance, ref.spacing).kept_fraction;
  }
  if (!ref.creases.empty()) {
    row.crease_kept = basin::boundary_keeping(ref.creases, edges, ref.tolerance, ref.spacing).kept_fraction;
  }
  row.ok = true;
}

// ---- output ----

/// `x` to `digits` significant digits (`fixed_point`: digits after the point); `missing` when not finite.
std::string format(double x, int digits, bool fixed_point, const char* missing) {
  if (!std::isfinite(x)) return missing;
  std::ostringstream s;
  if (fixed_point) s << std::fixed;
  s << std::setprecision(digits) << x;
  return s.str();
}
std::string num(double x, int digits = 4) {
  return format(x, digits, false, "");
}
std::string percent(double fraction) {
  return format(fraction * 100, 3, false, "n/a");
}
std::string fixed(double x, int digits) {
  return format(x, digits, true, "n/a");
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

const char* const kCsvHeader =
    "mesh,kind,faces_in,regions,ratio,target,method,faces,stop,hausdorff,hausdorff_in_out,hausdorff_out_in,"
    "rms,"
    "rms_in_out,rms_out_in,normal_mean_deg,normal_p95_deg,crease_kept,boundary_kept,uv_p95,normal_error_p95,"
    "seconds,note,vertices,boundary_needs";

std::string csv(const std::vector<Row>& rows) {
  std::ostringstream s;
  s << kCsvHeader << "\n";
  for (const Row& r : rows) {
    const basin::DistanceReport& d = r.surface.distance;
    const bool m = r.ok;
    s << csv_field(r.mesh) << "," << r.kind << "," << r.faces_in << "," << r.regions << "," << r.ratio << ","
      << r.target << "," << name_of(r.method) << "," << r.faces << "," << csv_field(r.stop) << ","
      << (m ? num(d.hausdorff, 6) : "") << "," << (m ? num(d.forward.max, 6) : "") << ","
      << (m ? num(d.backward.max, 6) : "") << "," << (m ? num(d.rms, 6) : "") << ","
      << (m ? num(d.forward.rms, 6) : "") << "," << (m ? num(d.backward.rms, 6) : "") << ","
      << (m ? num(r.surface.normals.mean_deg) : "") << "," << (m ? num(r.surface.normals.p95_deg) : "") << ","
      << (m ? num(r.crease_kept) : "") << "," << (m ? num(r.boundary_kept) : "") << ","
      << (m ? num(r.uv_p95) : "") << "," << (m ? num(r.normal_p95) : "") << "," << num(r.seconds)
      << "," << csv_field(r.note) << "," << (m ? std::to_string(r.vertices) : "") << "," << r.boundary_needs
      << "\n";
  }
  return s.str();
}

std::string markdown_table(const std::vector<Row>& rows) {
  std::ostringstream s;
  s << "| mesh | faces | ratio | target | method | faces reached | stop | Hausdorff % (in→out / out→in) | "
       "RMS % (in→out / out→in) | normal dev. mean / p95 (°) | crease kept | boundary kept | "
       "UV / normal error p95 | time (s) |\n"
    << "|---|---:|---:|---:|---|---:|---|---|---|---|---:|---:|---|---:|\n";
  for (const Row& r : rows) {
    const basin::DistanceReport& d = r.surface.distance;
    s << "| " << r.mesh << " | " << r.faces_in << " | " << r.ratio << " | " << r.target << " | "
      << name_of(r.method) << " | " << r.faces << " | " << r.stop
      << (r.note.empty() ? "" : " (" + r.note + ")");
    if (r.ok) {
      s << " | " << percent(d.hausdorff) << " (" << percent(d.forward.max) << " / " << percent(d.backward.max)
        << ") | " << percent(d.rms) << " (" << percent(d.forward.rms) << " / " << percent(d.backward.rms)
        << ") | " << fixed(r.surface.normals.mean_deg, 2) << " / " << fixed(r.surface.normals.p95_deg, 1)
        << " | " << fixed(r.crease_kept, 3) << " | " << fixed(r.boundary_kept, 3) << " | "
        << (with_attributes(r.method) ? fixed(r.uv_p95, 4) + " / " + fixed(r.normal_p95, 3) : "");
    } else {
      s << " | | | | | | ";
    }
    s << " | " << fixed(r.seconds, 3) << " |\n";
  }
  return s.str();
}

// ---- summary: issue 14's bars, cell by cell ----

/// Issue 14 judges the cells (mesh, ratio) whose target is at least this many faces.
constexpr size_t kMinJudgedTarget = 100;
/// Hausdorff distances below this fraction of the diagonal count as this in ratios (an exact output).
constexpr double kHausdorffFloor = 1e-7;

struct Cell {
  std::string mesh;
  double ratio = 0;
  size_t target = 0;
  std::map<Method, const Row*> rows;  ///< the methods that ran and were measured
};

double hausdorff(const Row* r) {
  return std::max(r->surface.distance.hausdorff, kHausdorffFloor);
}

std::string cell_name(const Cell& c) {
  return c.mesh + " @ " + num(c.ratio * 100, 3) + "%";
}

/// "K of N" and, when K > 0, the first few cells named.
std::string count_of(const std::vector<std::string>& failing, size_t total) {
  std::ostringstream s;
  s << failing.size() << " of " << total;
  if (!failing.empty()) {
    s << " (";
    for (size_t i = 0; i < failing.size() && i < 8; ++i) s << (i ? ", " : "") << failing[i];
    if (failing.size() > 8) s << ", ...";
    s << ")";
  }
  return s.str();
}

/// Geometric mean, worst value and its cell of `values` (one per cell); "n/a" for none.
std::string geomean_worst(const std::vector<std::pair<double, std::string>>& values) {
  if (values.empty()) return "n/a (no cell)";
  double log_sum = 0;
  size_t worst = 0;
  for (size_t i = 0; i < values.size(); ++i) {
    log_sum += std::log(values[i].first);
    if (values[i].first > values[worst].first) worst = i;
  }
  return "geomean " + fixed(std::exp(log_sum / static_cast<double>(values.size())), 3) + ", worst " +
         fixed(values[worst].first, 3) + " (" + values[worst].second + ") over " +
         std::to_string(values.size()) + " cells";
}

/// The preserve run's output vertices against the vertices its boundaries need (Row::boundary_needs).
const Row* preserve_row(const Cell& c) {
  return c.rows.count(Method::kPreserve) ? c.rows.at(Method::kPreserve) : nullptr;
}
bool over_budget(const Cell& c) {
  const Row* r = preserve_row(c);
  return r && r->boundary_needs > r->vertices;
}
/// " (boundary needs N of V vertices)" for a cell with boundaries, else "".
std::string boundary_share(const Cell& c) {
  const Row* r = preserve_row(c);
  if (!r || r->boundary_needs == 0) return "";
  return " (boundary needs " + std::to_string(r->boundary_needs) + " of " + std::to_string(r->vertices) +
         " vertices)";
}

std::vector<std::string> summary_lines(const std::vector<Row>& rows, const std::vector<double>& ratios) {
  std::vector<Cell> cells;
  size_t small = 0;
  for (const Row& r : rows) {
    if (cells.empty() || cells.back().mesh != r.mesh || cells.back().ratio != r.ratio) {
      cells.push_back({r.mesh, r.ratio, r.target, {}});
      if (r.target < kMinJudgedTarget) ++small;
    }
    if (r.ok) cells.back().rows[r.method] = &r;
  }
  std::vector<Cell> judged;
  for (const Cell& c : cells) {
    if (c.target >= kMinJudgedTarget) judged.push_back(c);
  }
  std::vector<std::string> lines;
  lines.push_back(std::to_string(judged.size()) + " cells (mesh, ratio) with a target of " +
                  std::to_string(kMinJudgedTarget) + "+ faces are judged; " + std::to_string(small) +
                  " smaller ones are in the table only.");

  // Each method's Hausdorff over the best peer's in the same cell.
  for (Method m : kAllMethods) {
    std::vector<std::pair<double, std::string>> v;
    std::vector<std::string> worse;
    for (const Cell& c : judged) {
      double best = INFINITY;
      for (Method p : kPeers) {
        if (c.rows.count(p)) best = std::min(best, hausdorff(c.rows.at(p)));
      }
      if (!c.rows.count(m) || !std::isfinite(best)) continue;
      v.emplace_back(hausdorff(c.rows.at(m)) / best, cell_name(c));
      if (v.back().first > 1) worse.push_back(cell_name(c));
    }
    if (v.empty()) continue;
    lines.push_back(std::string(name_of(m)) + ": Hausdorff / best peer's: " + geomean_worst(v) +
                    "; above the best peer in " + count_of(worse, v.size()));
  }

  auto both = [](const Cell& c, Method a, Method b) { return c.rows.count(a) && c.rows.count(b); };
  // preserve over plain, per ratio, against the bar (1.25 at 10% and 2%, 1.5 below).
  for (double ratio : ratios) {
    const double bar = ratio >= 0.02 - 1e-12 ? 1.25 : 1.5;
    std::vector<std::pair<double, std::string>> v;
    std::vector<std::string> over;
    size_t cannot = 0;
    for (const Cell& c : judged) {
      if (c.ratio != ratio || !both(c, Method::kPreserve, Method::kPlain)) continue;
      v.emplace_back(hausdorff(c.rows.at(Method::kPreserve)) / hausdorff(c.rows.at(Method::kPlain)), c.mesh);
      if (v.back().first > bar) {
        over.push_back(c.mesh + " " + fixed(v.back().first, 2) + boundary_share(c));
        cannot += over_budget(c) ? 1 : 0;
      }
    }
    if (v.empty()) continue;
    lines.push_back("preserve / plain Hausdorff at " + num(ratio * 100, 3) + "%: " + geomean_worst(v) +
                    "; above " + fixed(bar, 2) + " in " + count_of(over, v.size()) + "; in " +
                    std::to_string(cannot) + " of them the boundary needs more vertices than the output has");
  }

  // preserve reaches the target: at most 1% of it plus 2 faces above, wherever plain does (issue 14: "preserve
  // reaches the requested face count whenever the plain run does"); the cells where plain stops short too are
  // named apart.
  {
    auto short_of_target = [](const Cell& c, const Row* r) {
      return static_cast<double>(r->faces) > static_cast<double>(c.target) * 1.01 + 2;
    };
    std::vector<std::string> short_of, both_short;
    size_t n = 0;
    for (const Cell& c : judged) {
      if (!c.rows.count(Method::kPreserve)) continue;
      const Row* r = c.rows.at(Method::kPreserve);
      const bool plain_short = c.rows.count(Method::kPlain) && short_of_target(c, c.rows.at(Method::kPlain));
      const std::string faces = std::to_string(r->faces) + "/" + std::to_string(c.target);
      if (plain_short) {
        if (short_of_target(c, r)) both_short.push_back(cell_name(c) + ": " + faces);
        continue;
      }
      ++n;
      if (short_of_target(c, r)) short_of.push_back(cell_name(c) + ": " + faces);
    }
    if (n > 0) {
      std::string line = "preserve more than 1% + 2 faces above the target where plain reaches it in " +
                         count_of(short_of, n);
      if (!both_short.empty()) line += "; where plain stops short too: " + count_of(both_short, both_short.size());
      lines.push_back(line);
    }
  }

  // Curves preserve keeps, against plain's.
  for (const bool crease : {true, false}) {
    std::vector<std::string> below;
    size_t n = 0;
    for (const Cell& c : judged) {
      if (!both(c, Method::kPreserve, Method::kPlain)) continue;
      const double p =
          crease ? c.rows.at(Method::kPreserve)->crease_kept : c.rows.at(Method::kPreserve)->boundary_kept;
      const double q =
          crease ? c.rows.at(Method::kPlain)->crease_kept : c.rows.at(Method::kPlain)->boundary_kept;
      if (!std::isfinite(p) || !std::isfinite(q)) continue;
      ++n;
      if (p < q - 1e-9) below.push_back(cell_name(c) + ": " + fixed(p, 3) + " < " + fixed(q, 3));
    }
    if (n > 0) {
      lines.push_back(std::string("preserve's ") + (crease ? "crease" : "boundary") +
                      " kept below plain's in " + count_of(below, n));
    }
  }
  {
    std::vector<std::string> below;
    size_t n = 0, cannot = 0;
    for (const Cell& c : judged) {
      if (std::abs(c.ratio - 0.1) > 1e-12 || !c.rows.count(Method::kPreserve)) continue;
      const double k = c.rows.at(Method::kPreserve)->boundary_kept;
      if (!std::isfinite(k)) continue;
      ++n;
      if (k < 0.99) below.push_back(cell_name(c) + ": " + fixed(k, 3) + boundary_share(c));
      if (k < 0.99 && over_budget(c)) ++cannot;
    }
    if (n > 0) {
      lines.push_back("preserve's boundary kept below 0.99 at 10% in " + count_of(below, n) + "; in " +
                      std::to_string(cannot) + " of them the boundary needs more vertices than the output has");
    }
  }

  // Textured assets (issue 16): the shape against the positions-only run, the UV error against its bar, and
  // the shape against meshoptimizer on the same split-vertex buffer.
  {
    std::vector<std::pair<double, std::string>> shape, peer;
    std::vector<std::string> over, uv_over, peer_uv_worse;
    size_t uv_n = 0, peer_short = 0, peer_uv_n = 0;
    for (const Cell& c : judged) {
      if (!c.rows.count(Method::kTextured)) continue;
      const Row* t = c.rows.at(Method::kTextured);
      if (c.rows.count(Method::kPlain)) {
        shape.emplace_back(hausdorff(t) / hausdorff(c.rows.at(Method::kPlain)), cell_name(c));
        if (shape.back().first > 1.5) over.push_back(cell_name(c) + ": " + fixed(shape.back().first, 2) + "x");
      }
      if (c.rows.count(Method::kMeshoptUv)) {
        // Against meshoptimizer only where it reached the target too (within 1% and 2 faces, issue 14's
        // reach): where its seams held it far above the target, its output is most of the input.
        const Row* q = c.rows.at(Method::kMeshoptUv);
        if (static_cast<double>(q->faces) > 1.01 * static_cast<double>(c.target) + 2) {
          ++peer_short;
        } else {
          peer.emplace_back(hausdorff(t) / hausdorff(q), cell_name(c));
          if (std::isfinite(t->uv_p95) && std::isfinite(q->uv_p95)) {
            ++peer_uv_n;
            if (t->uv_p95 > q->uv_p95) peer_uv_worse.push_back(cell_name(c));
          }
        }
      }
      if (std::isfinite(t->uv_p95)) {
        ++uv_n;
        if (t->uv_p95 > 0.01) uv_over.push_back(cell_name(c) + ": " + fixed(t->uv_p95, 4));
      }
    }
    if (!shape.empty()) {
      lines.push_back("textured / plain Hausdorff: " + geomean_worst(shape) + "; above 1.50 in " +
                      count_of(over, shape.size()));
    }
    if (uv_n > 0) lines.push_back("textured UV error p95 above 0.01 in " + count_of(uv_over, uv_n));
    if (!peer.empty() || peer_short > 0) {
      std::string line = "textured / meshopt-uv Hausdorff";
      if (!peer.empty()) {
        line += ": " + geomean_worst(peer) + "; UV error p95 above meshopt-uv's in " +
                count_of(peer_uv_worse, peer_uv_n) + ";";
      }
      lines.push_back(line + " meshopt-uv short of the target in " + std::to_string(peer_short) + " of " +
                      std::to_string(peer.size() + peer_short) + " cells (not compared)");
    }
  }

  // plain against OpenMesh's Decimater, cell by cell.
  {
    std::vector<std::string> worse;
    size_t n = 0;
    for (const Cell& c : judged) {
      if (!both(c, Method::kPlain, Method::kOpenMesh)) continue;
      ++n;
      const double ratio = hausdorff(c.rows.at(Method::kPlain)) / hausdorff(c.rows.at(Method::kOpenMesh));
      if (ratio > 1) worse.push_back(cell_name(c) + ": " + fixed(ratio, 2) + "x");
    }
    if (n > 0) lines.push_back("plain's Hausdorff above OpenMesh's in " + count_of(worse, n));
  }
  size_t failed = 0;
  for (const Row& r : rows) failed += r.ok ? 0 : 1;
  if (failed > 0)
    lines.push_back(std::to_string(failed) + " runs failed or were not measured (see the stop column)");
  return lines;
}

void write_atomic(const fs::path& path, const std::string& text) {
  const fs::path tmp = path.string() + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  }
  fs::rename(tmp, path);
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M UTC", std::gmtime(&t));
  return buf;
}

/// What the run has so far, and writes it (CSV and Markdown) into `args.out`. Called after every mesh, so a
/// run stopped early leaves the table of the meshes it finished (`complete` false says so in the heading).
struct Progress {
  explicit Progress(const Args& a) : args(a) {}
  const Args& args;
  std::string command;
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now();
  std::vector<Row> rows;
  std::vector<std::string> skipped;
  size_t meshes = 0;

  std::vector<std::string> write(bool complete) const {
    const double wall = seconds_since(start);
    const std::vector<std::string> summary = summary_lines(rows, args.ratios);
    std::ostringstream md;
    const basin::CompareOptions co;
    md << "# Quality on the corpus\n\n"
       << "`" << command << "`, " << utc_now() << ", " << meshes << " meshes, " << fixed(wall, 0) << " s wall"
       << (complete ? "" : " (partial: the run goes on or was stopped)") << ".\n\n"
       << "Distances in percent of the input's bounding-box diagonal, " << args.samples
       << " area-weighted samples each way; *in→out* from samples on the input. Normal deviation: at the "
          "input's samples. *Crease kept*: length fraction of the input's edges sharper than "
       << co.crease_angle_deg << "° within " << co.boundary_tolerance * 100
       << "% of the diagonal of an output edge; *boundary kept* the same for the region boundaries basin "
          "decimates with (features segmentation + crease merge, as `basin decimate --preserve-boundaries`; "
          "a mesh with a label file in the manifest: that file's labels, as `--face-labels FILE`). "
          "Time: the decimation call alone, wall seconds.\n";
    if (!skipped.empty()) {
      md << "\nSkipped:";
      for (const std::string& s : skipped) md << " " << s << ";";
      md << "\n";
    }
    md << "\n## Summary\n\n";
    for (const std::string& line : summary) md << "- " << line << "\n";
    md << "\n## Table\n\n" << markdown_table(rows);
    fs::create_directories(args.out);
    write_atomic(fs::path(args.out) / "quality.csv", csv(rows));
    write_atomic(fs::path(args.out) / "quality.md", md.str());
    return summary;
  }
};

}  // namespace

int main(int argc, char** argv) {
  const Args a = parse_args(argc, argv);
#ifdef _OPENMP
  if (a.threads > 0) omp_set_num_threads(a.threads);
#endif
  // The wrapper script says how it was called (its defaults are not the user's words).
  Progress run{a};
  const char* given = std::getenv("BASIN_QUALITY_COMMAND");
  run.command = given ? given : argv[0];
  if (!given) {
    for (int i = 1; i < argc; ++i) run.command += std::string(" ") + argv[i];
  }
  try {
    const std::regex only(a.only.empty() ? ".*" : a.only);
    std::set<std::string> told;
    for (const Entry& e : read_manifest(a.manifest)) {
      if (!std::regex_search(e.name, only)) continue;
      Mesh mesh;
      basin::LoadedMesh textured;
      std::vector<int32_t> labels;
      std::string skip;
      if (!load_entry(e, a, mesh, textured, labels, skip)) {
        if (told.insert(skip).second) std::cerr << "quality: skipping " << e.name << ": " << skip << "\n";
        run.skipped.push_back(e.name + " (" + skip + ")");
        continue;
      }
      ++run.meshes;
      const auto t_mesh = std::chrono::steady_clock::now();
      const Reference ref = make_reference(mesh, textured, labels);
      std::cerr << e.name << ": " << mesh.n_faces() << " faces, " << ref.regions << " regions\n";
      for (double ratio : a.ratios) {
        const size_t target = std::max<size_t>(
            1, static_cast<size_t>(std::llround(ratio * static_cast<double>(mesh.n_faces()))));
        for (Method m : a.methods) {
          if (with_attributes(m) && !ref.textured) continue;
          Row row;
          row.mesh = e.name;
          row.kind = e.kind;
          row.faces_in = mesh.n_faces();
          row.regions = ref.regions;
          row.boundary_needs = ref.boundary_needs;
          row.ratio = ratio;
          row.target = target;
          row.method = m;
          Mesh out;
          basin::CornerAttributes attributes;
          try {
            out = run_method(ref, m, target, ratio, a, row, attributes);
          } catch (const std::exception& ex) {
            row.stop = std::string("failed: ") + ex.what();
          }
          try {
            if (row.stop.rfind("failed", 0) != 0) measure(ref, out, attributes, a.samples, row);
          } catch (const std::exception& ex) {
            row.note = std::string("not measured: ") + ex.what();
          }
          std::cerr << "  " << ratio << " " << name_of(m) << ": " << row.faces << " faces, Hausdorff "
                    << (row.ok ? percent(row.surface.distance.hausdorff) + "%" : row.stop + " " + row.note)
                    << ", " << fixed(row.seconds, 3) << " s\n";
          run.rows.push_back(std::move(row));
        }
      }
      std::cerr << "  (" << fixed(seconds_since(t_mesh), 1) << " s)\n";
      run.write(false);
    }
  } catch (const std::exception& ex) {
    std::cerr << "quality: " << ex.what() << "\n";
    return 1;
  }
  const std::vector<std::string> summary = run.write(true);
  for (const std::string& line : summary) std::cout << line << "\n";
  std::cout << run.rows.size() << " rows, " << run.meshes << " meshes, " << fixed(seconds_since(run.start), 1)
            << " s -> " << (fs::path(a.out) / "quality.md").string() << ", quality.csv\n";
  return 0;
}
