// The C API (basin.h) over the C++ libraries. Every entry point runs its body inside `guarded`, which turns
// each exception into a status and a thread-local message, so nothing C++ ever crosses the boundary. Pipeline
// order: errors, options, buffers in, segment, decimate, buffers out.
#include "basin.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <new>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "basin/attribute_transfer.hpp"
#include "basin/decimate.hpp"
#include "basin/decimate_options.hpp"
#include "basin/error.hpp"
#include "basin/mesh.hpp"
#include "basin/segment.hpp"
#include "basin/segment_options.hpp"

static_assert(BASIN_VERSION_MAJOR == BASIN_PROJECT_VERSION_MAJOR &&
                  BASIN_VERSION_MINOR == BASIN_PROJECT_VERSION_MINOR &&
                  BASIN_VERSION_PATCH == BASIN_PROJECT_VERSION_PATCH,
              "basin.h's version macros must match project(basin VERSION ...) in CMakeLists.txt");

namespace {

using Clock = std::chrono::steady_clock;

// ---- Errors ----

thread_local std::string last_error;

/// A caller mistake the C layer finds itself (null pointer, bad count, unknown enum value).
class ArgumentError : public basin::Error {
 public:
  using basin::Error::Error;
};

/// The caller's allocator returned NULL.
class AllocationFailed : public basin::Error {
 public:
  using basin::Error::Error;
};

/// Records "FUNCTION: message" for basin_last_error and returns `status`. Building the message can itself run
/// out of memory; then the message stays empty rather than an exception escaping.
basin_status fail(basin_status status, const char* function, const char* message) noexcept {
  try {
    last_error = std::string(function) + ": " + message;
  } catch (...) {
    last_error.clear();
  }
  return status;
}

template <class Body>
basin_status guarded(const char* function, Body&& body) noexcept {
  try {
    last_error.clear();
    body();
    return BASIN_OK;
  } catch (const basin::Cancelled& e) {
    return fail(BASIN_ERROR_CANCELLED, function, e.what());
  } catch (const ArgumentError& e) {
    return fail(BASIN_ERROR_INVALID_ARGUMENT, function, e.what());
  } catch (const basin::OptionError& e) {
    return fail(BASIN_ERROR_INVALID_ARGUMENT, function, e.what());
  } catch (const AllocationFailed& e) {
    return fail(BASIN_ERROR_OUT_OF_MEMORY, function, e.what());
  } catch (const basin::Error& e) {
    // MeshError, and any other typed bad-input error of the libraries.
    return fail(BASIN_ERROR_INVALID_MESH, function, e.what());
  } catch (const std::bad_alloc&) {
    return fail(BASIN_ERROR_OUT_OF_MEMORY, function, "out of memory");
  } catch (const std::exception& e) {
    return fail(BASIN_ERROR_INTERNAL, function, e.what());
  } catch (...) {
    return fail(BASIN_ERROR_INTERNAL, function, "unknown exception");
  }
}

// ---- Options ----

/// The caller's options over the defaults: the first struct_size bytes are the caller's, so a program built
/// against an older (shorter) struct gets the defaults for the fields it does not know.
template <class T>
T read_options(const T* given, void (*defaults)(T*), const char* name) {
  T options;
  defaults(&options);
  if (given == nullptr) return options;
  if (given->struct_size < sizeof(size_t)) {
    throw ArgumentError(std::string(name) + ".struct_size is " + std::to_string(given->struct_size) +
                        ": initialise the options with " + name + "_default()");
  }
  if (given->struct_size > sizeof(T)) {
    throw ArgumentError(std::string(name) + ".struct_size is " + std::to_string(given->struct_size) +
                        ", larger than this library's " + std::to_string(sizeof(T)) +
                        " (built against a newer basin.h?)");
  }
  std::memcpy(static_cast<void*>(&options), given, given->struct_size);
  return options;
}

// C lets an enum object hold any int; in C++ reading a value outside the enumerators' range as the enum type
// is undefined. So a caller's enum field is read as its bytes, checked, and only then converted.
static_assert(sizeof(basin_policy) == sizeof(int) && sizeof(basin_height) == sizeof(int),
              "basin.h's enums are int-sized, as C compilers make them");

/// The caller's enum `field` as Out (a C++ enum, or the C enum itself), if it is one of the first `count`
/// values.
template <class Out, class CEnum>
Out checked_enum(const CEnum& field, int count, const char* what) {
  int value = 0;
  std::memcpy(&value, &field, sizeof value);
  if (value < 0 || value >= count) {
    throw ArgumentError(std::string(what) + " " + std::to_string(value) + " is not a valid value");
  }
  return static_cast<Out>(value);
}

// Each row of the option tables (segment_options.hpp, decimate_options.hpp) has the C field of its name, read
// and written through a double as the row is; the test of the option table checks that every row has one and
// that basin.h documents the row's default.
template <class CStruct>
struct CField {
  const char* name;
  double (*get)(const CStruct&);
  void (*set)(CStruct&, double);
};

/// A C field's value; an enum is read as its bytes (see checked_enum), so any int the caller stored is seen.
template <auto Member>
double c_get(const typename basin::option_detail::MemberOf<decltype(Member)>::Class& o) {
  using T = typename basin::option_detail::MemberOf<decltype(Member)>::Type;
  if constexpr (std::is_enum_v<T>) {
    int value = 0;
    std::memcpy(&value, &(o.*Member), sizeof value);
    return value;
  } else {
    return basin::option_get<Member>(o);
  }
}

// clang-format off
#define BASIN_C_FIELD(S, field) CField<S>{#field, c_get<&S::field>, basin::option_set<&S::field>}
// clang-format on
const CField<basin_segment_options> kSegmentFields[] = {
    BASIN_C_FIELD(basin_segment_options, height),     BASIN_C_FIELD(basin_segment_options, graph),
    BASIN_C_FIELD(basin_segment_options, threshold),  BASIN_C_FIELD(basin_segment_options, min_depth),
    BASIN_C_FIELD(basin_segment_options, regions),    BASIN_C_FIELD(basin_segment_options, flat),
    BASIN_C_FIELD(basin_segment_options, smooth),     BASIN_C_FIELD(basin_segment_options, feature_angle_deg),
    BASIN_C_FIELD(basin_segment_options, saliency),   BASIN_C_FIELD(basin_segment_options, noise),
    BASIN_C_FIELD(basin_segment_options, noise_seed),
};
const CField<basin_decimate_options> kDecimateFields[] = {
    BASIN_C_FIELD(basin_decimate_options, ratio),
    BASIN_C_FIELD(basin_decimate_options, target_faces),
    BASIN_C_FIELD(basin_decimate_options, max_error),
    BASIN_C_FIELD(basin_decimate_options, max_error_absolute),
    BASIN_C_FIELD(basin_decimate_options, policy),
    BASIN_C_FIELD(basin_decimate_options, placement),
    BASIN_C_FIELD(basin_decimate_options, cost),
    BASIN_C_FIELD(basin_decimate_options, curvature_weight),
    BASIN_C_FIELD(basin_decimate_options, keep_borders),
    BASIN_C_FIELD(basin_decimate_options, curve_weight),
    BASIN_C_FIELD(basin_decimate_options, crease_weight),
    BASIN_C_FIELD(basin_decimate_options, seam_weight),
    BASIN_C_FIELD(basin_decimate_options, uv_weight),
    BASIN_C_FIELD(basin_decimate_options, normal_weight),
    BASIN_C_FIELD(basin_decimate_options, color_weight),
    BASIN_C_FIELD(basin_decimate_options, curve_tolerance),
    BASIN_C_FIELD(basin_decimate_options, corner_angle_deg),
    BASIN_C_FIELD(basin_decimate_options, feature_angle_deg),
    BASIN_C_FIELD(basin_decimate_options, crease_angle_deg),
    BASIN_C_FIELD(basin_decimate_options, crease_plane_weight),
    BASIN_C_FIELD(basin_decimate_options, curve_vertex_share),
    BASIN_C_FIELD(basin_decimate_options, max_normal_angle_deg),
    BASIN_C_FIELD(basin_decimate_options, max_drift_angle_deg),
    BASIN_C_FIELD(basin_decimate_options, max_surface_distance),
    BASIN_C_FIELD(basin_decimate_options, remove_parts),
    BASIN_C_FIELD(basin_decimate_options, seam_corner_angle_deg),
    BASIN_C_FIELD(basin_decimate_options, min_quality),
    BASIN_C_FIELD(basin_decimate_options, threads),
};
#undef BASIN_C_FIELD

template <class CStruct, size_t N, class Options>
const CField<CStruct>& c_field(const CField<CStruct> (&fields)[N], const basin::OptionField<Options>& row) {
  for (const CField<CStruct>& f : fields) {
    if (std::strcmp(f.name, row.name) == 0) return f;
  }
  throw std::logic_error(std::string("basin.h has no field for the option ") + row.name);
}

/// Every table row's default into its C field.
template <class CStruct, size_t N, class Options>
void c_defaults(const std::vector<basin::OptionField<Options>>& table, const CField<CStruct> (&fields)[N],
                CStruct& c) {
  for (const auto& row : table) c_field(fields, row).set(c, row.default_value());
}

/// The C fields as the library's options, every one checked against its row.
template <class CStruct, size_t N, class Options>
Options from_c(const std::vector<basin::OptionField<Options>>& table, const CField<CStruct> (&fields)[N],
               const CStruct& c) {
  Options o;
  for (const auto& row : table) {
    const double v = c_field(fields, row).get(c);
    if (row.type == basin::OptionType::kChoice && !basin::option_admits(row, v)) {
      throw ArgumentError(std::string(row.name) + " " + basin::format_option_value(v) +
                          " is not a valid value");
    }
    row.set(o, v);
  }
  basin::validate(o);
  return o;
}

basin::SegmentOptions segment_options(const basin_segment_options& o) {
  basin::SegmentOptions s = from_c(basin::segment_option_table(), kSegmentFields, o);
  if (o.progress != nullptr) {
    basin_progress_fn fn = o.progress;
    void* user = o.progress_user_data;
    s.progress = [fn, user](double fraction, const char*) { return fn(fraction, user) != 0; };
  }
  return s;
}

basin::DecimateOptions decimate_options(const basin_decimate_options& o) {
  basin::DecimateOptions d = from_c(basin::decimate_option_table(), kDecimateFields, o);
  if (o.progress != nullptr) {
    basin_progress_fn fn = o.progress;
    void* user = o.progress_user_data;
    d.progress = [fn, user](double fraction) { return fn(fraction, user) != 0; };
  }
  return d;
}

// ---- Buffers in ----

template <class Scalar>
void read_positions(const basin_mesh& m, size_t stride, std::vector<double>& out) {
  const auto* bytes = static_cast<const unsigned char*>(m.positions);
  out.resize(3 * m.vertex_count);
  for (size_t v = 0; v < m.vertex_count; ++v) {
    Scalar p[3];
    std::memcpy(p, bytes + v * stride, sizeof p);  // the stride need not keep Scalar's alignment
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(p[k])) {
        throw basin::MeshError("vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
      }
      out[3 * v + k] = static_cast<double>(p[k]);
    }
  }
}

/// The caller's buffers as MeshArrays, checked: every problem is named, with the element it is in.
basin::MeshArrays read_mesh(const basin_mesh* m) {
  if (m == nullptr) throw ArgumentError("mesh is NULL");
  const size_t kMaxVertices = static_cast<size_t>(std::numeric_limits<int32_t>::max());
  if (m->vertex_count > kMaxVertices) {
    throw ArgumentError("vertex_count " + std::to_string(m->vertex_count) + " exceeds 2^31 - 1");
  }
  if (m->face_count > kMaxVertices) {
    throw ArgumentError("face_count " + std::to_string(m->face_count) + " exceeds 2^31 - 1");
  }
  if (m->face_count == 0) throw basin::MeshError("the mesh has no faces");
  if (m->positions == nullptr && m->vertex_count > 0) throw ArgumentError("positions is NULL");
  if (m->indices == nullptr) throw ArgumentError("indices is NULL");
  const basin_scalar type = checked_enum<basin_scalar>(m->position_type, 2, "position_type");
  const size_t scalar = type == BASIN_FLOAT64 ? sizeof(double) : sizeof(float);
  const size_t stride = m->position_stride == 0 ? 3 * scalar : m->position_stride;
  if (stride < 3 * scalar) {
    throw ArgumentError("position_stride " + std::to_string(stride) + " is smaller than one position (" +
                        std::to_string(3 * scalar) + " bytes)");
  }
  // The buffer spans (vertex_count - 1) strides and a position: a size past the address space is no buffer.
  if (m->vertex_count > 0 && stride > (std::numeric_limits<size_t>::max() - 3 * scalar) / m->vertex_count) {
    throw ArgumentError("position_stride " + std::to_string(stride) + " times vertex_count " +
                        std::to_string(m->vertex_count) + " is beyond any buffer");
  }
  basin::MeshArrays a;
  if (type == BASIN_FLOAT64) {
    read_positions<double>(*m, stride, a.positions);
  } else {
    read_positions<float>(*m, stride, a.positions);
  }
  a.triangles.resize(3 * m->face_count);
  for (size_t i = 0; i < a.triangles.size(); ++i) {
    const uint32_t v = m->indices[i];
    if (v >= m->vertex_count) {
      throw basin::MeshError("face " + std::to_string(i / 3) + " uses vertex index " + std::to_string(v) +
                             ", out of range" +
                             (m->vertex_count == 0 ? std::string(" (no vertices)")
                                                   : " 0.." + std::to_string(m->vertex_count - 1)));
    }
    a.triangles[i] = static_cast<int32_t>(v);
  }
  return a;
}

/// The mesh of the caller's buffers; per-face data then follows build.skipped_faces.
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// ---- Buffers out ----

void* default_alloc(size_t size, void*) {
  return std::malloc(size);
}
void default_free(void* p, void*) {
  std::free(p);
}

/// Buffers from the caller's allocator, released again unless `release()` hands them over.
class Buffers {
 public:
  explicit Buffers(const basin_allocator& a) : allocator_(a) {}
  Buffers(const Buffers&) = delete;
  Buffers& operator=(const Buffers&) = delete;
  ~Buffers() {
    for (void* p : owned_) allocator_.free(p, allocator_.user_data);
  }
  template <class T>
  T* make(size_t count, const char* what) {
    if (count == 0) return nullptr;
    if (count > std::numeric_limits<size_t>::max() / sizeof(T))
      throw AllocationFailed(std::string(what) + " too large");
    void* p = allocator_.alloc(count * sizeof(T), allocator_.user_data);
    if (p == nullptr) {
      throw AllocationFailed("the allocator returned NULL for " + std::string(what) + " (" +
                             std::to_string(count * sizeof(T)) + " bytes)");
    }
    owned_.push_back(p);
    return static_cast<T*>(p);
  }
  void release() { owned_.clear(); }

 private:
  basin_allocator allocator_;
  std::vector<void*> owned_;
};

/// The output positions in the caller's scalar type.
void* positions_buffer(const basin::MeshArrays& out, basin_scalar type, Buffers& buffers) {
  const size_t n = out.positions.size();
  if (type == BASIN_FLOAT64) {
    double* p = buffers.make<double>(n, "positions");
    std::copy(out.positions.begin(), out.positions.end(), p);
    return p;
  }
  float* p = buffers.make<float>(n, "positions");
  for (size_t i = 0; i < n; ++i) p[i] = static_cast<float>(out.positions[i]);
  return p;
}

uint32_t* indices_buffer(const basin::MeshArrays& out, Buffers& buffers) {
  uint32_t* indices = buffers.make<uint32_t>(out.triangles.size(), "indices");
  for (size_t i = 0; i < out.triangles.size(); ++i) indices[i] = static_cast<uint32_t>(out.triangles[i]);
  return indices;
}

basin_decimate_report c_report(const basin::DecimateReport& r, size_t skipped) {
  basin_decimate_report c{};
  c.faces_before = r.faces_before;
  c.faces_after = r.faces_after;
  c.vertices_before = r.vertices_before;
  c.vertices_after = r.vertices_after;
  c.target_faces = r.target_faces;
  c.collapses = r.collapses;
  c.skipped_faces = skipped;
  c.max_error = r.max_error;
  c.max_error_relative = r.max_error_relative;
  c.stop = static_cast<basin_stop_reason>(r.stop);
  c.refused_locked = r.refused.locked;
  c.refused_boundary = r.refused.boundary;
  c.refused_border = r.refused.border;
  c.refused_topology = r.refused.topology;
  c.refused_normal_flip = r.refused.normal_flip;
  c.refused_degenerate = r.refused.degenerate;
  c.refused_quality = r.refused.quality;
  c.refused_curve = r.refused.curve;
  c.refused_total = r.refused.total();
  c.seconds_decimate = r.seconds();
  c.relaxation = static_cast<basin_relaxation>(r.relaxation);
  c.regions_merged = r.regions_merged;
  c.corners_removed = r.corners_removed;
  c.boundary_vertices_removed = r.boundary_vertices_removed;
  c.boundary_deviation = r.boundary_deviation;
  c.regions_beyond_tolerance = r.regions_beyond_tolerance.size();
  c.refused_distance = r.refused.distance;
  c.parts_removed = r.parts_removed;
  c.part_faces_removed = r.part_faces_removed;
  return c;
}

/// The report's regions_beyond_tolerance for a result (null when there is none).
int32_t* regions_buffer(const basin::DecimateReport& r, Buffers& buffers) {
  const std::vector<int32_t>& l = r.regions_beyond_tolerance;
  int32_t* p = buffers.make<int32_t>(l.size(), "regions_beyond_tolerance");
  std::copy(l.begin(), l.end(), p);
  return p;
}

}  // namespace

// ---- Entry points ----

extern "C" {

const char* basin_version(void) {
  return BASIN_VERSION_STRING;
}

uint32_t basin_version_number(void) {
  return BASIN_VERSION_NUMBER;
}

const char* basin_last_error(void) {
  return last_error.c_str();
}

const char* basin_status_string(basin_status status) {
  switch (status) {
    case BASIN_OK:
      return "ok";
    case BASIN_ERROR_INVALID_ARGUMENT:
      return "invalid argument";
    case BASIN_ERROR_INVALID_MESH:
      return "invalid mesh";
    case BASIN_ERROR_OUT_OF_MEMORY:
      return "out of memory";
    case BASIN_ERROR_CANCELLED:
      return "cancelled";
    case BASIN_ERROR_INTERNAL:
      return "internal error";
  }
  return "unknown status";
}

void basin_segment_options_default(basin_segment_options* options) {
  if (options == nullptr) return;
  *options = basin_segment_options{};
  options->struct_size = sizeof(basin_segment_options);
  c_defaults(basin::segment_option_table(), kSegmentFields, *options);
}

basin_status basin_segment(const basin_mesh* mesh, const basin_segment_options* options,
                           basin_label_kind label_kind, int32_t* labels, basin_segment_report* report) {
  return guarded("basin_segment", [&] {
    const auto t0 = Clock::now();
    const basin_segment_options o =
        read_options(options, basin_segment_options_default, "basin_segment_options");
    const basin::SegmentOptions so = segment_options(o);
    checked_enum<basin_label_kind>(label_kind, 2, "label_kind");
    basin::MeshArrays arrays = read_mesh(mesh);
    const size_t given_vertices = arrays.vertex_count();
    if (labels == nullptr) throw ArgumentError("labels is NULL");
    basin::BuildReport build;
    const basin::Mesh m = basin::from_arrays_keeping_faces(arrays, build);
    basin::Segmentation seg = basin::segment(m, so);
    seg.vertex_labels.resize(given_vertices);  // (the copies of the faces kept apart are not the caller's)

    size_t unused = 0;
    for (int32_t l : seg.vertex_labels) unused += l < 0 ? 1 : 0;
    if (label_kind == BASIN_LABELS_PER_FACE) {
      const std::vector<int32_t> per_input = basin::values_of_input_faces(seg.face_labels, build);
      std::copy(per_input.begin(), per_input.end(), labels);
    } else {
      std::copy(seg.vertex_labels.begin(), seg.vertex_labels.end(), labels);
    }
    if (report != nullptr) {
      report->region_count = seg.region_count();
      report->skipped_faces = build.skipped_faces.size();
      report->unused_vertices = unused;
      report->graph = static_cast<basin_graph>(seg.graph_kind);
      report->seconds = seconds_since(t0);
    }
  });
}

void basin_decimate_options_default(basin_decimate_options* options) {
  if (options == nullptr) return;
  *options = basin_decimate_options{};
  options->struct_size = sizeof(basin_decimate_options);
  c_defaults(basin::decimate_option_table(), kDecimateFields, *options);
}

basin_status basin_decimate(const basin_mesh* mesh, const int32_t* labels, basin_label_kind label_kind,
                            const basin_decimate_options* options, const basin_allocator* allocator,
                            basin_decimate_result* result) {
  if (result != nullptr) *result = basin_decimate_result{};
  return guarded("basin_decimate", [&] {
    const auto t0 = Clock::now();
    if (result == nullptr) throw ArgumentError("result is NULL");
    basin_allocator alloc{default_alloc, default_free, nullptr};
    if (allocator != nullptr) {
      if (allocator->alloc == nullptr || allocator->free == nullptr) {
        throw ArgumentError("allocator has a NULL alloc or free function");
      }
      alloc = *allocator;
    }
    const basin_decimate_options o =
        read_options(options, basin_decimate_options_default, "basin_decimate_options");
    basin::DecimateOptions d = decimate_options(o);
    checked_enum<basin_label_kind>(label_kind, 2, "label_kind");
    basin::MeshArrays arrays = read_mesh(mesh);
    const size_t given_vertices = arrays.vertex_count();
    basin::BuildReport build;
    std::vector<int32_t> copies;  // the vertex each copy made for a face kept apart copies
    basin::Mesh m = basin::from_arrays_keeping_faces(arrays, build, &copies);
    if (labels != nullptr && label_kind == BASIN_LABELS_PER_FACE) {
      d.face_labels =
          basin::values_of_added_faces(std::vector<int32_t>(labels, labels + arrays.face_count()), build);
    } else if (labels != nullptr) {
      d.vertex_labels.assign(labels, labels + given_vertices);
      for (int32_t c : copies) d.vertex_labels.push_back(labels[c]);
    }

    const basin::DecimateReport r = basin::decimate(m, d);
    const basin::MeshArrays out = basin::to_arrays(m);

    Buffers buffers(alloc);
    const size_t nv = out.vertex_count(), nf = out.face_count();
    const basin_scalar type = mesh->position_type;
    void* positions = positions_buffer(out, type, buffers);
    uint32_t* indices = indices_buffer(out, buffers);
    int32_t* out_labels = nullptr;
    if (labels != nullptr) {
      const std::vector<int32_t>& l = label_kind == BASIN_LABELS_PER_FACE ? r.face_labels : r.vertex_labels;
      out_labels = buffers.make<int32_t>(l.size(), "labels");
      std::copy(l.begin(), l.end(), out_labels);
    }
    uint32_t* source = buffers.make<uint32_t>(r.source_vertex.size(), "source_vertex");
    for (size_t i = 0; i < r.source_vertex.size(); ++i) {
      const size_t v = static_cast<size_t>(r.source_vertex[i]);
      source[i] = static_cast<uint32_t>(v < given_vertices ? v : static_cast<size_t>(copies[v - given_vertices]));
    }
    int32_t* regions = regions_buffer(r, buffers);

    buffers.release();
    result->positions = positions;
    result->position_type = type;
    result->vertex_count = nv;
    result->indices = indices;
    result->face_count = nf;
    result->labels = out_labels;
    result->source_vertex = source;
    result->allocator = alloc;
    result->report = c_report(r, build.skipped_faces.size());
    // The caller's vertices, not the copies the faces kept apart were given (the output's are its own).
    result->report.vertices_before = given_vertices;
    result->report.seconds = seconds_since(t0);
    result->regions_beyond_tolerance = regions;
  });
}

void basin_decimate_result_free(basin_decimate_result* result) {
  if (result == nullptr) return;
  const basin_allocator a = result->allocator;
  if (a.free != nullptr) {
    for (void* p :
         {result->positions, static_cast<void*>(result->indices), static_cast<void*>(result->labels),
          static_cast<void*>(result->source_vertex), static_cast<void*>(result->regions_beyond_tolerance)}) {
      if (p != nullptr) a.free(p, a.user_data);
    }
  }
  result->positions = nullptr;
  result->indices = nullptr;
  result->labels = nullptr;
  result->source_vertex = nullptr;
  result->regions_beyond_tolerance = nullptr;
  result->vertex_count = 0;
  result->face_count = 0;
}

}  // extern "C"

namespace {

/// The C attributes as wedge rows, one per input vertex, and their channels.
basin::CornerAttributes read_attributes(const basin_mesh* mesh, const basin_attribute* attributes, size_t count,
                                        std::vector<float>& values) {
  basin::CornerAttributes a;
  if (count > 0 && attributes == nullptr) throw ArgumentError("attributes is NULL with attribute_count > 0");
  if (count > 16) throw ArgumentError("attribute_count " + std::to_string(count) + " is more than 16");
  static const basin::AttributeKind kinds[] = {basin::AttributeKind::kNormal, basin::AttributeKind::kTexcoord,
                                               basin::AttributeKind::kColor, basin::AttributeKind::kTangent,
                                               basin::AttributeKind::kOther};
  static const char* names[] = {"NORMAL", "TEXCOORD", "COLOR", "TANGENT", "OTHER"};
  for (size_t i = 0; i < count; ++i) {
    const basin_attribute& at = attributes[i];
    const std::string which = "attribute " + std::to_string(i);
    if (at.data == nullptr) throw ArgumentError(which + ": data is NULL");
    if (at.width < 1 || at.width > 4) throw ArgumentError(which + ": width " + std::to_string(at.width) + " is not 1..4");
    checked_enum<basin_attribute_kind>(at.kind, 5, "attribute kind");
    const size_t need = at.kind == BASIN_ATTRIBUTE_NORMAL ? 3 : at.kind == BASIN_ATTRIBUTE_TEXCOORD ? 2
                        : at.kind == BASIN_ATTRIBUTE_TANGENT                                ? 4
                                                                                            : 0;
    if (need && static_cast<size_t>(at.width) != need) {
      throw ArgumentError(which + ": width " + std::to_string(at.width) + " for a kind that has " + std::to_string(need));
    }
    if (at.stride != 0 && at.stride < sizeof(float) * static_cast<size_t>(at.width)) {
      throw ArgumentError(which + ": stride " + std::to_string(at.stride) + " is shorter than an element");
    }
    a.add_channel(std::string(names[at.kind]) + "_" + std::to_string(i), kinds[at.kind], at.width);
  }
  const size_t nv = mesh->vertex_count;
  values.assign(nv * static_cast<size_t>(a.stride), 0.0f);
  for (size_t i = 0; i < count; ++i) {
    const basin_attribute& at = attributes[i];
    const size_t stride = at.stride ? at.stride : sizeof(float) * static_cast<size_t>(at.width);
    const auto* base = reinterpret_cast<const unsigned char*>(at.data);
    for (size_t v = 0; v < nv; ++v) {
      float x[4];
      std::memcpy(x, base + v * stride, sizeof(float) * static_cast<size_t>(at.width));
      for (int k = 0; k < at.width; ++k) {
        if (!std::isfinite(x[k])) {
          throw basin::MeshError("attribute " + std::to_string(i) + ": vertex " + std::to_string(v) +
                                 " has a NaN or infinite value");
        }
        values[v * static_cast<size_t>(a.stride) + static_cast<size_t>(a.channels[i].offset + k)] = x[k];
      }
    }
  }
  return a;
}

/// One level's buffers, split at its seams, into `result` (owned by `buffers` until released).
void fill_textured(const basin::Mesh& m, const basin::CornerAttributes& attributes, const basin::DecimateReport& r,
                   const basin::SplitMesh& in, basin_scalar type, size_t skipped, Buffers& buffers,
                   const basin_allocator& alloc, basin_textured_result& result) {
  const std::vector<int32_t>& split_of_welded = in.first_split_vertex;
  std::vector<float> values;
  std::vector<int32_t> vertex_of;
  const basin::MeshArrays out = basin::split_vertices(m, attributes, values, &vertex_of);
  const size_t nv = out.vertex_count(), nf = out.face_count();
  void* positions = positions_buffer(out, type, buffers);
  uint32_t* indices = indices_buffer(out, buffers);
  int32_t* labels = nullptr;
  if (!r.face_labels.empty()) {
    labels = buffers.make<int32_t>(r.face_labels.size(), "labels");
    std::copy(r.face_labels.begin(), r.face_labels.end(), labels);
  }
  uint32_t* source = buffers.make<uint32_t>(nv, "source_vertex");
  for (size_t i = 0; i < nv; ++i) {
    const int32_t welded = r.source_vertex[static_cast<size_t>(vertex_of[i])];
    source[i] = static_cast<uint32_t>(split_of_welded.empty() ? welded : split_of_welded[static_cast<size_t>(welded)]);
  }
  float* attr = buffers.make<float>(values.size(), "attributes");
  if (attr) std::copy(values.begin(), values.end(), attr);
  result.mesh.positions = positions;
  result.mesh.position_type = type;
  result.mesh.vertex_count = nv;
  result.mesh.indices = indices;
  result.mesh.face_count = nf;
  result.mesh.labels = labels;
  result.mesh.source_vertex = source;
  result.mesh.allocator = alloc;
  result.mesh.report = c_report(r, skipped);
  // The vertices as the buffers count them, split at the seams (the report's are the joined mesh's).
  result.mesh.report.vertices_before = in.split_vertex_count;
  result.mesh.report.vertices_after = nv;
  result.mesh.regions_beyond_tolerance = regions_buffer(r, buffers);
  result.attributes = attr;
  result.attribute_width = static_cast<size_t>(attributes.stride);
  result.seam_edges = basin::seam_edge_count(r.seam_edges);
  result.hard_edges_given_up = r.hard_edges_given_up;
  result.texture_seams_given_up = r.texture_seams_given_up;
}

/// basin_decimate_textured and basin_decimate_lods: `ratios` empty for one result at the options' target.
void decimate_textured(const basin_mesh* mesh, const basin_attribute* attributes, size_t attribute_count,
                       const int32_t* face_labels, const basin_decimate_options* options,
                       const std::vector<double>& ratios, const basin_allocator* allocator,
                       basin_textured_result* results) {
  const auto t0 = Clock::now();
  basin_allocator alloc{default_alloc, default_free, nullptr};
  if (allocator != nullptr) {
    if (allocator->alloc == nullptr || allocator->free == nullptr) {
      throw ArgumentError("allocator has a NULL alloc or free function");
    }
    alloc = *allocator;
  }
  const basin_decimate_options o = read_options(options, basin_decimate_options_default, "basin_decimate_options");
  basin::DecimateOptions d = decimate_options(o);
  const basin::MeshArrays split = read_mesh(mesh);
  std::vector<float> values;
  const basin::CornerAttributes channels = read_attributes(mesh, attributes, attribute_count, values);
  basin::SplitMesh in = basin::from_split_arrays(split, values, channels);
  if (face_labels != nullptr) {
    d.face_labels =
        basin::values_of_added_faces(std::vector<int32_t>(face_labels, face_labels + split.face_count()), in.build);
  }
  Buffers buffers(alloc);
  const size_t skipped = in.build.skipped_faces.size();
  // Filled aside and handed over only once every buffer is made: an allocation that fails part way frees
  // what was made (~Buffers), and the caller's results must not point at it (freed again, they were a
  // double free).
  const size_t n = ratios.empty() ? 1 : ratios.size();
  std::vector<basin_textured_result> filled(n, basin_textured_result{});
  if (ratios.empty()) {
    const basin::DecimateReport r = basin::decimate(in.mesh, in.attributes, d);
    fill_textured(in.mesh, in.attributes, r, in, mesh->position_type, skipped, buffers, alloc,
                  filled[0]);
  } else {
    const std::vector<basin::Lod> lods = basin::decimate_lods(in.mesh, in.attributes, d, ratios);
    for (size_t i = 0; i < lods.size(); ++i) {
      fill_textured(lods[i].mesh, lods[i].attributes, lods[i].report, in, mesh->position_type,
                    skipped, buffers, alloc, filled[i]);
    }
  }
  buffers.release();
  std::copy(filled.begin(), filled.end(), results);
  for (size_t i = 0; i < n; ++i) results[i].mesh.report.seconds = seconds_since(t0);
}

}  // namespace

basin_status basin_decimate_textured(const basin_mesh* mesh, const basin_attribute* attributes,
                                     size_t attribute_count, const int32_t* face_labels,
                                     const basin_decimate_options* options, const basin_allocator* allocator,
                                     basin_textured_result* result) {
  if (result != nullptr) *result = basin_textured_result{};
  return guarded("basin_decimate_textured", [&] {
    if (result == nullptr) throw ArgumentError("result is NULL");
    decimate_textured(mesh, attributes, attribute_count, face_labels, options, {}, allocator, result);
  });
}

basin_status basin_decimate_lods(const basin_mesh* mesh, const basin_attribute* attributes, size_t attribute_count,
                                 const int32_t* face_labels, const basin_decimate_options* options,
                                 const double* ratios, size_t lod_count, const basin_allocator* allocator,
                                 basin_textured_result* results) {
  // The ratios must decrease in (0, 1): more levels than that leaves room for are no chain (and results is not
  // that long either), refused before the results are touched.
  constexpr size_t kMaxLods = 1024;
  if (results != nullptr && lod_count <= kMaxLods) {
    for (size_t i = 0; i < lod_count; ++i) results[i] = basin_textured_result{};
  }
  return guarded("basin_decimate_lods", [&] {
    if (results == nullptr) throw ArgumentError("results is NULL");
    if (lod_count > kMaxLods) {
      throw ArgumentError("lod_count " + std::to_string(lod_count) + ": at most " + std::to_string(kMaxLods) +
                          " levels");
    }
    if (ratios == nullptr || lod_count == 0) throw ArgumentError("no ratios (ratios NULL or lod_count 0)");
    decimate_textured(mesh, attributes, attribute_count, face_labels, options,
                      std::vector<double>(ratios, ratios + lod_count), allocator, results);
  });
}

void basin_textured_result_free(basin_textured_result* result) {
  if (result == nullptr) return;
  const basin_allocator a = result->mesh.allocator;
  if (a.free != nullptr && result->attributes != nullptr) a.free(result->attributes, a.user_data);
  result->attributes = nullptr;
  result->attribute_width = 0;
  basin_decimate_result_free(&result->mesh);
}
