// The Python module `basin`: segmentation, decimation, IO and shape generators over numpy arrays.
//
// Arrays in are read where they lie when they are C-contiguous float64 (positions) and int32/uint32/int64
// (indices); other layouts and dtypes are converted by numpy first. Arrays out are the library's own buffers,
// handed over without a copy: each owns its std::vector through a capsule. The GIL is released while the
// library works, so Python threads can run meshes in parallel. Library errors become basin.MeshError,
// basin.OptionError, basin.IoError (all basin.Error) with the library's message.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "basin/attribute_transfer.hpp"
#include "basin/decimate.hpp"
#include "basin/decimate_options.hpp"
#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/mesh.hpp"
#include "basin/parts.hpp"
#include "basin/segment.hpp"
#include "basin/segment_options.hpp"
#include "basin/shapes.hpp"

namespace py = pybind11;

namespace {

using Clock = std::chrono::steady_clock;

// ---- Arrays in ----

/// Positions as an (n, 3) float64 array: no copy when the caller's array is already one, C-contiguous.
std::vector<double> read_positions(const py::handle& v_in) {
  auto v = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(v_in);
  if (!v) throw py::type_error("V must be an array of numbers of shape (n, 3)");
  if (v.ndim() != 2 || v.shape(1) != 3) {
    std::string shape;
    for (py::ssize_t i = 0; i < v.ndim(); ++i) shape += (i ? ", " : "") + std::to_string(v.shape(i));
    throw py::value_error("V must have shape (n, 3), not (" + shape + ")");
  }
  return std::vector<double>(v.data(), v.data() + v.size());
}

template <class T>
void copy_indices(const py::array& a, size_t vertex_count, std::vector<int32_t>& out) {
  const auto typed = py::array_t<T, py::array::c_style | py::array::forcecast>::ensure(a);
  if (!typed) throw py::type_error("F could not be read as integers");
  const T* p = typed.data();
  out.resize(static_cast<size_t>(typed.size()));
  for (size_t i = 0; i < out.size(); ++i) {
    const T v = p[i];
    // One comparison for either signedness: a negative value wraps to a huge unsigned one.
    if (static_cast<uint64_t>(v) >= vertex_count) {
      throw basin::MeshError(
          "face " + std::to_string(i / 3) + " uses vertex index " + std::to_string(v) + ", out of range" +
          (vertex_count == 0 ? std::string(" (no vertices)") : " 0.." + std::to_string(vertex_count - 1)));
    }
    out[i] = static_cast<int32_t>(v);
  }
}

/// Triangle indices as an (m, 3) integer array, each below vertex_count.
std::vector<int32_t> read_indices(const py::handle& f_in, size_t vertex_count) {
  py::array f = py::array::ensure(f_in);
  if (!f) throw py::type_error("F must be an array of integers of shape (m, 3)");
  const char kind = f.dtype().kind();
  if (kind != 'i' && kind != 'u') {
    throw py::type_error("F must hold integers, not " + std::string(py::str(f.dtype())));
  }
  if (f.ndim() != 2 || f.shape(1) != 3) throw py::value_error("F must have shape (m, 3)");
  std::vector<int32_t> out;
  if (f.dtype().is(py::dtype::of<int32_t>())) {
    copy_indices<int32_t>(f, vertex_count, out);
  } else if (f.dtype().is(py::dtype::of<uint32_t>())) {
    copy_indices<uint32_t>(f, vertex_count, out);
  } else if (kind == 'u') {
    copy_indices<uint64_t>(f, vertex_count, out);
  } else {
    copy_indices<int64_t>(f, vertex_count, out);
  }
  return out;
}

basin::MeshArrays read_mesh(const py::handle& v, const py::handle& f) {
  basin::MeshArrays a;
  a.positions = read_positions(v);
  if (a.vertex_count() > static_cast<size_t>(std::numeric_limits<int32_t>::max())) {
    throw basin::MeshError("more than 2^31 - 1 vertices");
  }
  a.triangles = read_indices(f, a.vertex_count());
  if (a.triangles.empty()) throw basin::MeshError("the mesh has no faces");
  return a;
}

/// Labels as a 1-D integer array, each a 32-bit integer: a float or a value beyond that range is refused
/// (a cast would truncate or wrap it into another region's label).
std::vector<int32_t> read_labels(const py::handle& labels_in) {
  py::array a = py::array::ensure(labels_in);
  if (!a || a.ndim() != 1) throw py::value_error("labels must be a 1-D array of integers");
  const char kind = a.dtype().kind();
  if (kind != 'i' && kind != 'u' && !(kind == 'b' || a.size() == 0)) {
    throw py::type_error("labels must hold integers, not " + std::string(py::str(a.dtype())));
  }
  auto wide = py::array_t<int64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  std::vector<int32_t> out(static_cast<size_t>(wide.size()));
  const bool unsigned_big = kind == 'u' && a.dtype().itemsize() == 8;
  py::array_t<uint64_t, py::array::c_style | py::array::forcecast> raw;
  if (unsigned_big) raw = py::array_t<uint64_t, py::array::c_style | py::array::forcecast>::ensure(a);
  for (size_t i = 0; i < out.size(); ++i) {
    const int64_t v = wide.data()[i];
    const bool too_big = unsigned_big ? raw.data()[i] > static_cast<uint64_t>(std::numeric_limits<int32_t>::max())
                                      : v > std::numeric_limits<int32_t>::max();
    if (too_big || v < std::numeric_limits<int32_t>::min()) {
      throw basin::OptionError("label " + std::to_string(i) + " is " +
                               (unsigned_big ? std::to_string(raw.data()[i]) : std::to_string(v)) +
                               ", beyond a 32-bit integer");
    }
    out[i] = static_cast<int32_t>(v);
  }
  return out;
}

/// The mesh of the buffers; per-face data then follows build.skipped_faces (faces from_arrays could not
/// take).
// ---- Arrays out ----

/// A numpy array over the vector's own buffer: the vector moves into a capsule that frees it with the array.
template <class T>
py::array_t<T> hand_over(std::vector<T>&& values, std::vector<py::ssize_t> shape) {
  auto owner = std::make_unique<std::vector<T>>(std::move(values));
  T* data = owner->data();
  py::capsule capsule(owner.get(), [](void* p) { delete static_cast<std::vector<T>*>(p); });
  owner.release();  // the capsule owns it now, even if the array below cannot be made
  return py::array_t<T>(std::move(shape), data, capsule);
}

py::array_t<double> positions_out(std::vector<double>&& p) {
  const auto n = static_cast<py::ssize_t>(p.size() / 3);
  return hand_over(std::move(p), {n, 3});
}

py::array_t<int32_t> indices_out(std::vector<int32_t>&& t) {
  const auto n = static_cast<py::ssize_t>(t.size() / 3);
  return hand_over(std::move(t), {n, 3});
}

py::array_t<int32_t> labels_out(std::vector<int32_t>&& l) {
  const auto n = static_cast<py::ssize_t>(l.size());
  return hand_over(std::move(l), {n});
}

// ---- Options ----

/// Keywords of the Python functions before they were read from the option tables, and the rows they name.
const std::map<std::string, std::string> kOlderNames = {{"faces", "target_faces"},
                                                        {"absolute", "max_error_absolute"},
                                                        {"feature_angle", "feature_angle_deg"},
                                                        {"corner_angle", "corner_angle_deg"},
                                                        {"max_normal_angle", "max_normal_angle_deg"}};

/// Sets each keyword option (a row's name, or an older name) in `o` by its row in `table`: a number, a bool,
/// or a choice's name; None leaves the option as it is. A value out of the row's range raises OptionError (a
/// row whose minimum means "not set" refuses it: leaving the keyword out says that); an unknown keyword
/// TypeError, as Python's own functions do. Returns the rows' names given.
template <class Options>
std::set<std::string> apply_keywords(const char* function,
                                     const std::vector<basin::OptionField<Options>>& table,
                                     const py::kwargs& keywords, Options& o) {
  std::set<std::string> given;
  for (const auto& [key_handle, value] : keywords) {
    std::string key = py::cast<std::string>(key_handle);
    const auto older = kOlderNames.find(key);
    const basin::OptionField<Options>* row = basin::find_option(table, key);
    if (row == nullptr && older != kOlderNames.end()) row = basin::find_option(table, older->second);
    if (row == nullptr) {
      throw py::type_error(std::string(function) + "() got an unexpected keyword argument '" + key + "'");
    }
    if (value.is_none()) continue;
    basin::OptionField<Options> accepted = *row;
    if (row->min_is_unset) accepted.range.min_open = true;
    double x = 0;
    if (row->type == basin::OptionType::kChoice) {
      if (!py::isinstance<py::str>(value))
        throw py::type_error(key + " must be a str (" + basin::describe_range(*row) + ")");
      const std::string name = py::cast<std::string>(value);
      x = -1;
      for (size_t i = 0; i < row->choices.size(); ++i)
        x = name == row->choices[i] ? static_cast<double>(i) : x;
      if (x < 0)
        throw basin::OptionError("unknown " + key + " '" + name + "' (" + basin::describe_range(*row) + ")");
    } else if (row->type == basin::OptionType::kBool) {
      if (!py::isinstance<py::bool_>(value)) throw py::type_error(key + " must be a bool");
      x = py::cast<bool>(value) ? 1 : 0;
    } else {
      const bool integer = row->type == basin::OptionType::kInteger;
      // numpy's integer scalars (np.int64(100), what len() of an array slice or arr.sum() gives) are ints too:
      // they have __index__. Booleans are not numbers here, numpy's neither.
      const std::string type_name = py::str(py::type::of(value).attr("__name__"));
      const bool is_bool = py::isinstance<py::bool_>(value) || type_name.rfind("bool", 0) == 0;
      const bool is_int = !is_bool && (py::isinstance<py::int_>(value) || PyIndex_Check(value.ptr()));
      if (is_bool || (integer && !is_int) || (!integer && !is_int && !py::isinstance<py::float_>(value))) {
        throw py::type_error(key + (integer ? " must be an int" : " must be a number"));
      }
      x = is_int ? py::cast<double>(py::reinterpret_steal<py::object>(PyNumber_Index(value.ptr()))) : py::cast<double>(value);
    }
    if (!basin::option_admits(accepted, x)) {
      throw basin::OptionError(key + " must be " + basin::describe_range(accepted) + " (got " +
                               basin::format_option_value(x) + ")");
    }
    row->set(o, x);
    given.insert(row->name);
  }
  basin::validate(o);
  return given;
}

/// The rows of `table` as dicts (name, flag, doc, unit, type, default, min, max, min_open, max_open,
/// choices): basin.options().
template <class Options>
py::list table_rows(const std::vector<basin::OptionField<Options>>& table) {
  static const char* const kTypes[] = {"real", "integer", "bool", "choice"};
  py::list rows;
  for (const auto& row : table) {
    py::dict d;
    d["name"] = row.name;
    d["flag"] = row.flag;
    d["doc"] = row.doc;
    d["unit"] = row.unit;
    d["type"] = kTypes[static_cast<int>(row.type)];
    const double def = row.default_value();
    if (row.type == basin::OptionType::kChoice) {
      d["default"] = row.choices.at(static_cast<size_t>(def));
    } else if (row.type == basin::OptionType::kBool) {
      d["default"] = def != 0;
    } else if (row.type == basin::OptionType::kInteger) {
      d["default"] = static_cast<long long>(def);
    } else {
      d["default"] = def;
    }
    d["min"] = row.range.min;
    d["max"] = row.range.max;
    d["min_open"] = row.range.min_open || row.min_is_unset;
    d["max_open"] = row.range.max_open;
    py::list choices;
    for (const char* c : row.choices) choices.append(c);
    d["choices"] = choices;
    rows.append(d);
  }
  return rows;
}

/// "name=default (range): doc", one line per row, for the docstrings.
template <class Options>
std::string keyword_docs(const std::vector<basin::OptionField<Options>>& table) {
  std::string s;
  for (const auto& row : table) {
    const double def = row.default_value();
    const std::string shown = row.min_is_unset ? std::string("None")
                              : row.type == basin::OptionType::kChoice
                                  ? "\"" + std::string(row.choices.at(static_cast<size_t>(def))) + "\""
                              : row.type == basin::OptionType::kBool
                                  ? std::string(def != 0 ? "True" : "False")
                                  : basin::format_option_value(def);
    s += std::string("  ") + row.name + "=" + shown + " (" + basin::describe_range(row) + "): " + row.doc +
         "\n";
  }
  return s;
}

enum class Per { kFace, kVertex };

Per parse_per(const std::string& s) {
  if (s == "face") return Per::kFace;
  if (s == "vertex") return Per::kVertex;
  throw basin::OptionError("unknown label kind '" + s + "' (face, vertex)");
}

// ---- Functions ----

py::array_t<int32_t> segment(const py::handle& v, const py::handle& f, const std::string& per,
                             const std::string& mode, const py::kwargs& options) {
  const Per kind = parse_per(per);
  const basin::SegmentMode m = basin::parse_segment_mode(mode);
  basin::SegmentOptions o = basin::mode_options(m);
  const std::set<std::string> given = apply_keywords("segment", basin::segment_option_table(), options, o);
  // As the CLI: parts mode counts its parts itself unless a count or a threshold is asked for.
  const bool automatic =
      m == basin::SegmentMode::kParts && !given.count("regions") && !given.count("threshold");

  basin::MeshArrays arrays = read_mesh(v, f);
  std::vector<int32_t> labels;
  {
    py::gil_scoped_release unlocked;
    basin::BuildReport build;
    const size_t given_vertices = arrays.vertex_count();
    const basin::Mesh mesh = basin::from_arrays_keeping_faces(arrays, build);
    basin::Segmentation seg = automatic ? basin::segment_parts(mesh, o) : basin::segment(mesh, o);
    seg.vertex_labels.resize(given_vertices);  // (the copies of the faces kept apart are not V's)
    // Skipped faces (a repeated index, a duplicate) get -1.
    labels = kind == Per::kVertex ? std::move(seg.vertex_labels)
                                  : basin::values_of_input_faces(seg.face_labels, build);
  }
  return labels_out(std::move(labels));
}

py::dict refusals_dict(const basin::Refusals& r) {
  py::dict d;
  d["locked"] = r.locked;
  d["boundary"] = r.boundary;
  d["border"] = r.border;
  d["topology"] = r.topology;
  d["normal_flip"] = r.normal_flip;
  d["degenerate"] = r.degenerate;
  d["quality"] = r.quality;
  d["curve"] = r.curve;
  d["distance"] = r.distance;
  d["total"] = r.total();
  return d;
}

/// The report fields every decimating function gives.
py::dict report_dict(const basin::DecimateReport& r, size_t skipped) {
  py::dict report;
  report["faces_before"] = r.faces_before;
  report["faces_after"] = r.faces_after;
  report["vertices_before"] = r.vertices_before;
  report["vertices_after"] = r.vertices_after;
  report["target_faces"] = r.target_faces;
  report["collapses"] = r.collapses;
  report["skipped_faces"] = skipped;
  report["max_error"] = r.max_error;
  report["max_error_relative"] = r.max_error_relative;
  report["diagonal"] = r.diagonal;
  report["stop"] = basin::to_string(r.stop);
  report["refused"] = refusals_dict(r.refused);
  report["parts_removed"] = r.parts_removed;
  report["part_faces_removed"] = r.part_faces_removed;
  return report;
}

py::tuple decimate(const py::handle& v, const py::handle& f, const py::object& labels_in,
                   std::optional<std::string> labels_per, const py::kwargs& options) {
  const auto t0 = Clock::now();
  basin::DecimateOptions o;
  // Without a policy given: preserve the labels' boundaries when there are labels.
  if (!labels_in.is_none()) o.policy = basin::BoundaryPolicy::kPreserve;
  apply_keywords("decimate", basin::decimate_option_table(), options, o);

  basin::MeshArrays arrays = read_mesh(v, f);
  std::optional<Per> kind;
  std::vector<int32_t> labels;
  if (!labels_in.is_none()) {
    labels = read_labels(labels_in);
    if (labels_per) {
      kind = parse_per(*labels_per);
    } else if (labels.size() == arrays.face_count() && labels.size() == arrays.vertex_count()) {
      throw basin::OptionError(
          "labels fit both the faces and the vertices: pass labels_per='face' or 'vertex'");
    } else {
      kind = labels.size() == arrays.vertex_count() ? Per::kVertex : Per::kFace;
    }
    const size_t expected = *kind == Per::kFace ? arrays.face_count() : arrays.vertex_count();
    if (labels.size() != expected) {
      throw basin::OptionError(std::to_string(labels.size()) + " labels for " + std::to_string(expected) +
                               (*kind == Per::kFace ? " faces" : " vertices"));
    }
  }

  basin::DecimateReport r;
  basin::MeshArrays out;
  size_t skipped = 0;
  const size_t given_vertices = arrays.vertex_count();
  {
    py::gil_scoped_release unlocked;
    basin::BuildReport build;
    std::vector<int32_t> copies;  // the vertex each copy made for a face kept apart copies
    basin::Mesh mesh = basin::from_arrays_keeping_faces(arrays, build, &copies);
    skipped = build.skipped_faces.size();
    if (kind == Per::kFace) {
      o.face_labels = basin::values_of_added_faces(labels, build);
    } else if (kind == Per::kVertex) {
      o.vertex_labels = std::move(labels);
      for (int32_t c : copies) o.vertex_labels.push_back(o.vertex_labels[static_cast<size_t>(c)]);
    }
    r = basin::decimate(mesh, o);
    out = basin::to_arrays(mesh);
    for (int32_t& s : r.source_vertex) {
      if (static_cast<size_t>(s) >= given_vertices) s = copies[static_cast<size_t>(s) - given_vertices];
    }
  }

  py::dict report = report_dict(r, skipped);
  report["vertices_before"] = given_vertices;  // V's, not the copies the faces kept apart were given
  py::dict given_up;
  given_up["relaxation"] = basin::to_string(r.relaxation);
  given_up["regions_merged"] = r.regions_merged;
  given_up["corners_removed"] = r.corners_removed;
  given_up["boundary_vertices_removed"] = r.boundary_vertices_removed;
  given_up["boundary_deviation"] = r.boundary_deviation;
  given_up["regions_beyond_tolerance"] = r.regions_beyond_tolerance;
  given_up["curve_vertices_needed"] = r.curve_vertices_needed;
  given_up["curve_weights_lowered"] = r.curve_weights_lowered;
  report["given_up"] = given_up;
  report["seconds_decimate"] = r.seconds();
  report["source_vertex"] = labels_out(std::move(r.source_vertex));
  py::object labels_result = py::none();
  if (kind == Per::kFace) labels_result = labels_out(std::move(r.face_labels));
  if (kind == Per::kVertex) labels_result = labels_out(std::move(r.vertex_labels));
  report["seconds"] = std::chrono::duration<double>(Clock::now() - t0).count();
  return py::make_tuple(positions_out(std::move(out.positions)), indices_out(std::move(out.triangles)),
                        labels_result, report);
}

// ---- Textured meshes ----

/// The kind of an attribute by its name: normal, uv*/texcoord*, color*/colour*, tangent; anything else is
/// interpolated as it is.
basin::AttributeKind kind_of(const std::string& name) {
  auto starts = [&name](const char* p) { return name.rfind(p, 0) == 0; };
  if (name == "normal" || name == "normals") return basin::AttributeKind::kNormal;
  if (starts("uv") || starts("texcoord")) return basin::AttributeKind::kTexcoord;
  if (starts("color") || starts("colour")) return basin::AttributeKind::kColor;
  if (starts("tangent")) return basin::AttributeKind::kTangent;
  return basin::AttributeKind::kOther;
}

/// A split-vertex mesh (one vertex per position and attribute set) with its attributes, joined, ready to go;
/// per-face labels into `o`.
basin::SplitMesh read_textured(const py::handle& v, const py::handle& f, const py::dict& attributes,
                               const py::object& labels_in, basin::DecimateOptions& o) {
  basin::MeshArrays split = read_mesh(v, f);
  const size_t nv = split.vertex_count();
  basin::CornerAttributes a;
  std::vector<py::array_t<float, py::array::c_style | py::array::forcecast>> arrays;
  for (const auto& [key, value] : attributes) {
    const std::string name = py::str(key);
    auto arr = py::array_t<float, py::array::c_style | py::array::forcecast>::ensure(value);
    if (!arr || arr.ndim() != 2 || static_cast<size_t>(arr.shape(0)) != nv || arr.shape(1) < 1 || arr.shape(1) > 4) {
      throw basin::OptionError("attribute '" + name + "' must be an (n, 1..4) array, one row per vertex of V");
    }
    // The widths the C API takes for each kind: a normal of 1 value would be renormalised into (1, 0, 0)s.
    const basin::AttributeKind kind = kind_of(name);
    const long width = static_cast<long>(arr.shape(1));
    const bool fits = kind == basin::AttributeKind::kNormal     ? width == 3
                      : kind == basin::AttributeKind::kTexcoord ? width == 2
                      : kind == basin::AttributeKind::kTangent  ? width == 4
                                                                : true;
    if (!fits) {
      const char* want = kind == basin::AttributeKind::kNormal     ? "3 columns (a normal)"
                         : kind == basin::AttributeKind::kTexcoord ? "2 columns (u, v)"
                                                                   : "4 columns (xyz and the handedness)";
      throw basin::OptionError("attribute '" + name + "' has " + std::to_string(width) + " columns; its name says " +
                               want);
    }
    a.add_channel(name, kind, static_cast<int>(width));
    arrays.push_back(std::move(arr));
  }
  std::vector<float> values(nv * static_cast<size_t>(a.stride));
  for (size_t c = 0; c < arrays.size(); ++c) {
    const basin::AttributeChannel& ch = a.channels[c];
    const float* src = arrays[c].data();
    for (size_t i = 0; i < nv; ++i) {
      for (int k = 0; k < ch.width; ++k) {
        const float x = src[i * static_cast<size_t>(ch.width) + static_cast<size_t>(k)];
        if (!std::isfinite(x)) {
          throw basin::MeshError("attribute '" + ch.name + "': vertex " + std::to_string(i) + " is not finite");
        }
        values[i * static_cast<size_t>(a.stride) + static_cast<size_t>(ch.offset + k)] = x;
      }
    }
  }
  std::vector<int32_t> labels;
  if (!labels_in.is_none()) {
    labels = read_labels(labels_in);
    if (labels.size() != split.face_count()) {
      throw basin::OptionError(std::to_string(labels.size()) + " labels for " + std::to_string(split.face_count()) +
                               " faces (textured meshes take labels per face)");
    }
  }
  py::gil_scoped_release unlocked;
  basin::SplitMesh in = basin::from_split_arrays(split, values, a);
  if (!labels.empty()) o.face_labels = basin::values_of_added_faces(labels, in.build);
  return in;
}

/// (V2, F2, attributes2, labels2, report) of one decimated level, its vertices split where attributes part.
py::tuple textured_out(const basin::Mesh& mesh, const basin::CornerAttributes& a, basin::DecimateReport r,
                       const basin::SplitMesh& in, bool labelled) {
  std::vector<float> values;
  std::vector<int32_t> vertex_of;
  basin::MeshArrays out = basin::split_vertices(mesh, a, values, &vertex_of);
  const size_t nv = out.vertex_count();
  py::dict attrs;
  for (const basin::AttributeChannel& ch : a.channels) {
    std::vector<float> column(nv * static_cast<size_t>(ch.width));
    for (size_t i = 0; i < nv; ++i) {
      for (int k = 0; k < ch.width; ++k) {
        column[i * static_cast<size_t>(ch.width) + static_cast<size_t>(k)] =
            values[i * static_cast<size_t>(a.stride) + static_cast<size_t>(ch.offset + k)];
      }
    }
    attrs[py::str(ch.name)] = hand_over(std::move(column), {static_cast<py::ssize_t>(nv), ch.width});
  }
  std::vector<int32_t> source(nv);
  for (size_t i = 0; i < nv; ++i) {
    const int32_t w = r.source_vertex[static_cast<size_t>(vertex_of[i])];
    source[i] = in.first_split_vertex.empty() ? w : in.first_split_vertex[static_cast<size_t>(w)];
  }
  py::dict report = report_dict(r, in.build.skipped_faces.size());
  // The vertices as the buffers count them, split at the seams (the report's are the joined mesh's).
  report["vertices_before"] = in.split_vertex_count;
  report["vertices_after"] = nv;
  report["seam_edges"] = basin::seam_edge_count(r.seam_edges);
  report["hard_edges_given_up"] = r.hard_edges_given_up;
  report["texture_seams_given_up"] = r.texture_seams_given_up;
  report["source_vertex"] = labels_out(std::move(source));
  py::object labels_result = py::none();
  if (labelled) labels_result = labels_out(std::move(r.face_labels));
  return py::make_tuple(positions_out(std::move(out.positions)), indices_out(std::move(out.triangles)), attrs,
                        labels_result, report);
}

py::tuple decimate_textured(const py::handle& v, const py::handle& f, const py::dict& attributes,
                            const py::object& labels_in, const py::kwargs& options) {
  basin::DecimateOptions o;
  if (!labels_in.is_none()) o.policy = basin::BoundaryPolicy::kPreserve;
  apply_keywords("decimate_textured", basin::decimate_option_table(), options, o);
  basin::SplitMesh in = read_textured(v, f, attributes, labels_in, o);
  basin::DecimateReport r;
  {
    py::gil_scoped_release unlocked;
    r = basin::decimate(in.mesh, in.attributes, o);
  }
  return textured_out(in.mesh, in.attributes, std::move(r), in, !labels_in.is_none());
}

py::list decimate_lods(const py::handle& v, const py::handle& f, const std::vector<double>& ratios,
                       const py::object& attributes_in, const py::object& labels_in, const py::kwargs& options) {
  basin::DecimateOptions o;
  if (!labels_in.is_none()) o.policy = basin::BoundaryPolicy::kPreserve;
  apply_keywords("decimate_lods", basin::decimate_option_table(), options, o);
  const py::dict attributes = attributes_in.is_none() ? py::dict() : py::dict(attributes_in);
  basin::SplitMesh in = read_textured(v, f, attributes, labels_in, o);
  std::vector<basin::Lod> lods;
  {
    py::gil_scoped_release unlocked;
    lods = basin::decimate_lods(in.mesh, in.attributes, o, ratios);
  }
  py::list out;
  for (basin::Lod& lod : lods) {
    out.append(textured_out(lod.mesh, lod.attributes, std::move(lod.report), in, !labels_in.is_none()));
  }
  return out;
}

py::tuple load(const std::string& path, bool weld, double weld_tolerance) {
  basin::MeshArrays a;
  {
    py::gil_scoped_release unlocked;
    basin::LoadOptions o;
    o.weld = weld || weld_tolerance > 0;
    o.weld_tolerance = weld_tolerance;
    a = basin::to_arrays(basin::load_mesh(path, o).mesh);
  }
  return py::make_tuple(positions_out(std::move(a.positions)), indices_out(std::move(a.triangles)));
}

void save(const std::string& path, const py::handle& v, const py::handle& f, bool binary) {
  const basin::MeshArrays arrays = read_mesh(v, f);
  py::gil_scoped_release unlocked;
  basin::BuildReport build;
  const basin::Mesh mesh = basin::from_arrays(arrays, &build);
  if (!build.skipped_faces.empty()) {
    // Writing fewer faces than given would shift every per-face array the caller keeps beside the file.
    throw basin::MeshError(path + ": " + std::to_string(build.skipped_faces.size()) +
                           " faces have a repeated index or are non-manifold (first: face " +
                           std::to_string(build.skipped_faces.front()) + "); nothing written");
  }
  basin::SaveOptions o;
  o.binary = binary;
  basin::save_mesh(mesh, path, o);
}

py::tuple shape(const std::string& name, int density, bool irregular, double jitter, bool rotate,
                uint32_t seed) {
  basin::ShapeOptions o;
  o.density = density;
  o.irregular = irregular;
  o.jitter = jitter;
  o.rotate = rotate;
  o.seed = seed;
  basin::Shape s;
  basin::MeshArrays a;
  {
    py::gil_scoped_release unlocked;
    s = basin::make_shape(name, o);
    a = basin::to_arrays(s.mesh);
  }
  std::vector<int32_t> patch(s.face_patch.begin(), s.face_patch.end());
  return py::make_tuple(positions_out(std::move(a.positions)), indices_out(std::move(a.triangles)),
                        labels_out(std::move(patch)));
}

/// An exception class of the module with the given bases (a tuple), e.g. (basin.Error, ValueError).
py::object make_exception(py::module_& m, const char* name, py::tuple bases, const char* doc) {
  const std::string qualified = std::string("basin.") + name;
  py::object type = py::reinterpret_steal<py::object>(
      PyErr_NewExceptionWithDoc(qualified.c_str(), doc, bases.ptr(), nullptr));
  if (!type) throw py::error_already_set();
  m.attr(name) = type;
  return type;
}

}  // namespace

PYBIND11_MODULE(basin, m) {
  m.doc() = "Watershed mesh segmentation and boundary-keeping decimation over numpy arrays.";
  m.attr("__version__") = BASIN_VERSION;

  const py::object error = make_exception(m, "Error", py::make_tuple(py::handle(PyExc_Exception)),
                                          "Base of the errors basin raises for bad input.");
  const py::object mesh_error =
      make_exception(m, "MeshError", py::make_tuple(error, py::handle(PyExc_ValueError)),
                     "The mesh is unusable: NaN coordinates, bad indices, no faces.");
  const py::object option_error =
      make_exception(m, "OptionError", py::make_tuple(error, py::handle(PyExc_ValueError)),
                     "An option is out of its documented range, or labels do not fit the mesh.");
  const py::object io_error =
      make_exception(m, "IoError", py::make_tuple(error, py::handle(PyExc_OSError)),
                     "A file could not be read, parsed or written; the message names it.");
  // Held for the life of the process: the translator runs long after this function returns.
  static py::handle error_types[4];
  error_types[0] = error.inc_ref();
  error_types[1] = mesh_error.inc_ref();
  error_types[2] = option_error.inc_ref();
  error_types[3] = io_error.inc_ref();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const basin::MeshError& e) {
      PyErr_SetString(error_types[1].ptr(), e.what());
    } catch (const basin::OptionError& e) {
      PyErr_SetString(error_types[2].ptr(), e.what());
    } catch (const basin::IoError& e) {
      PyErr_SetString(error_types[3].ptr(), e.what());
    } catch (const basin::Error& e) {
      PyErr_SetString(error_types[0].ptr(), e.what());
    }
  });

  using namespace pybind11::literals;
  // The docstrings list the option tables' rows; pybind11 keeps a pointer to them, so they live as long.
  static const std::string segment_doc =
      R"(Segments a triangle mesh into regions of consistent curvature (watershed).

V: (n, 3) positions; F: (m, 3) vertex indices. Returns int32 labels, one per face (per="face": -1 for a face
that was skipped, having a repeated index or being non-manifold) or per vertex (per="vertex": -1 for a vertex
no face uses). Regions are numbered 0..k-1 by their smallest face index. mode "features"|"parts" is the preset
the options apply over; with mode="parts" and neither regions nor threshold, the part count is automatic.
Options, as `basin segment`'s flags (keyword=features default (range): doc; None: the mode's preset):
)" + keyword_docs(basin::segment_option_table());
  m.def("segment", &segment, "V"_a, "F"_a, py::kw_only(), "per"_a = "face", "mode"_a = "features",
        segment_doc.c_str());

  static const std::string decimate_doc =
      R"(Decimates a triangle mesh by quadric edge collapse, keeping region boundaries.

Returns (V2, F2, labels2, report). labels: region ids per face or per vertex (told apart by their length, or by
labels_per="face"|"vertex"); labels2 carries them to the output (None without labels). Stops at target_faces
faces, else at ceil(ratio * faces), or earlier before a collapse whose error exceeds max_error. policy defaults
to "preserve" with labels, "none" without. report: faces/vertices before and after, target_faces, collapses,
max_error, max_error_relative, stop, refused (by reason), parts_removed and part_faces_removed (separate parts
removed to reach the target, remove_parts), given_up (what preserve gave up to reach the target:
relaxation, regions_merged, corners_removed, boundary_vertices_removed, boundary_deviation as a fraction of the
diagonal, and regions_beyond_tolerance, the labels of the regions whose boundary ended further than
curve_tolerance from its course, curve_vertices_needed and curve_weights_lowered: see curve_vertex_share),
skipped_faces, seconds, and source_vertex (per output
vertex, its index in V, to carry other attributes over). The older keywords faces, absolute, feature_angle,
corner_angle and max_normal_angle still name target_faces, max_error_absolute and the *_deg options.
Options, as `basin decimate`'s flags (keyword=default (range): doc; None: the default):
)" + keyword_docs(basin::decimate_option_table());
  m.def("decimate", &decimate, "V"_a, "F"_a, "labels"_a = py::none(), py::kw_only(),
        "labels_per"_a = py::none(), decimate_doc.c_str());

  m.def("decimate_textured", &decimate_textured, "V"_a, "F"_a, "attributes"_a, "labels"_a = py::none(),
        R"(Decimates a mesh whose vertices carry attributes, as GPU buffers hold them (a seam's vertices twice).

attributes: {name: (n, w) float array}, one row per vertex of V; the name tells the kind: "normal" (3 columns),
"uv*" or "texcoord*" (2), "color*", "tangent*" (4), else interpolated as it is. Vertices at identical positions are joined, the
seams (where corners' attributes part) kept as curves, and the output split again where its attributes part.
Returns (V2, F2, attributes2, labels2, report); labels per face (None without). report: faces_before,
faces_after, target_faces, max_error, max_error_relative, stop, refused, parts_removed, part_faces_removed,
seam_edges, hard_edges_given_up, texture_seams_given_up, skipped_faces, source_vertex (per output vertex, a vertex of V at its position). Options as decimate's.)");
  m.def("decimate_lods", &decimate_lods, "V"_a, "F"_a, "ratios"_a, "attributes"_a = py::none(),
        "labels"_a = py::none(),
        R"(A LOD chain in one run: one (V2, F2, attributes2, labels2, report) per ratio (decreasing, each in
(0, 1)), each level continuing the collapses of the one before. attributes, labels and options as
decimate_textured's (attributes None: positions only).)");

  m.def(
      "options",
      [](const std::string& which) {
        if (which == "segment") return table_rows(basin::segment_option_table());
        if (which == "decimate") return table_rows(basin::decimate_option_table());
        if (which == "crease_merge") return table_rows(basin::crease_merge_option_table());
        throw basin::OptionError("unknown option table '" + which + "' (segment, decimate, crease_merge)");
      },
      "which"_a,
      "The option table of segment, decimate or crease_merge: one dict per option (name, flag, doc, unit, "
      "type, default, min, max, min_open, max_open, choices), the rows the CLI, the C API and this module "
      "read.");

  m.def(
      "load", &load, "path"_a, py::kw_only(), "weld"_a = false, "weld_tolerance"_a = 0.0,
      "Loads OBJ, OFF, PLY or STL: returns (V, F), float64 (n, 3) and int32 (m, 3). Polygons are fanned into "
      "triangles. weld merges vertices closer than weld_tolerance times the bounding-box diagonal.");
  m.def("save", &save, "path"_a, "V"_a, "F"_a, py::kw_only(), "binary"_a = false,
        "Writes (V, F) by the path's extension (OBJ, OFF, PLY, STL), atomically: to a temporary file beside "
        "path, then renamed over it.");
  m.def("shape", &shape, "name"_a, py::kw_only(), "density"_a = basin::ShapeOptions{}.density,
        "irregular"_a = false, "jitter"_a = basin::ShapeOptions{}.jitter, "rotate"_a = false,
        "seed"_a = basin::ShapeOptions{}.seed,
        "A generated closed mesh: returns (V, F, patch), patch the smooth patch id of each face (the cube's "
        "six "
        "sides, ...). Names: cube, sparse-cube, cylinder, sphere, torus, cad-part.");
  m.attr("shape_names") = basin::shape_names();
}
