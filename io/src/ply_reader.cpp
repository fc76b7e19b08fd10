// PLY reader (Turk's polygon file format): the whole file mapped, the header parsed line by line, then the body
// read element by element in ASCII, binary little-endian or binary big-endian.
//
// Positions are the vertex element's x, y and z (any numeric type, read into doubles); faces are the face
// element's vertex_indices (or vertex_index) list. Every other property and element is read past and reported
// in LoadReport::not_carried. Every count is checked against the bytes left before anything is reserved or
// read, so a header declaring billions of elements, or a list of millions of items in a short file, is a
// one-line error; errors name the header line, the body line (ASCII) or byte offset (binary), and the element.
// A corner repeating an earlier one of the same face is removed, and a face left with fewer than 3 corners is
// dropped and counted, as the OBJ and OFF readers do.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <cctype>
#include <filesystem>
#include <limits>
#include <string_view>

#include "basin/error.hpp"
#include "file_bytes.hpp"
#include "io_internal.hpp"
#include "basin/internal/byte_order.hpp"

namespace basin::detail {

namespace {

using Kind = IoError::Kind;

enum class Type : uint8_t { kNone, kInt8, kUint8, kInt16, kUint16, kInt32, kUint32, kFloat32, kFloat64 };

int size_of(Type t) {
  switch (t) {
    case Type::kInt8: case Type::kUint8: return 1;
    case Type::kInt16: case Type::kUint16: return 2;
    case Type::kInt32: case Type::kUint32: case Type::kFloat32: return 4;
    case Type::kFloat64: return 8;
    default: return 0;
  }
}
bool is_float(Type t) { return t == Type::kFloat32 || t == Type::kFloat64; }

// Both naming schemes of the format ("uchar" and "uint8", ...).
Type type_named(std::string_view s) {
  static const std::pair<const char*, Type> kNames[] = {
      {"char", Type::kInt8},     {"int8", Type::kInt8},      {"uchar", Type::kUint8},   {"uint8", Type::kUint8},
      {"short", Type::kInt16},   {"int16", Type::kInt16},    {"ushort", Type::kUint16}, {"uint16", Type::kUint16},
      {"int", Type::kInt32},     {"int32", Type::kInt32},    {"uint", Type::kUint32},   {"uint32", Type::kUint32},
      {"float", Type::kFloat32}, {"float32", Type::kFloat32}, {"double", Type::kFloat64}, {"float64", Type::kFloat64}};
  for (const auto& [name, t] : kNames) {
    if (s == name) return t;
  }
  return Type::kNone;
}

struct Property {
  std::string name;
  Type type = Type::kNone;        // a scalar's type, or a list's item type
  Type count_type = Type::kNone;  // a list's count type; kNone for a scalar
  bool is_list() const { return count_type != Type::kNone; }
};

struct Element {
  std::string name;
  int64_t count = 0;
  std::vector<Property> properties;
};

enum class Format { kAscii, kLittle, kBig };

std::string lower(std::string_view s) {
  std::string out(s);
  for (char& c : out) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return out;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f'; }


class PlyParser {
 public:
  explicit PlyParser(const std::string& path) : path_(path), file_(path) {}

  RawPolygons run() {
    parse_header();
    swap_ = format_ != Format::kAscii && (format_ == Format::kLittle) != host_little_endian();
    out_.polygon_start.push_back(0);
    int vertex_elements = 0, face_elements = 0;
    for (const Element& e : elements_) {
      vertex_elements += e.name == "vertex";
      face_elements += e.name == "face";
    }
    if (vertex_elements > 1 || face_elements > 1) fail_header("more than one vertex or face element");
    for (const Element& e : elements_) {
      if (e.name == "vertex") vertex_count_ = e.count;
    }
    for (const Element& e : elements_) read_element(e);
    if (!texture_files_.empty()) read_texture_files();
    CornerAttributes& a = out_.attributes;
    if (a.stride > 0) {
      // One wedge per vertex; texture v flipped to glTF's convention (PLY's, like OBJ's, runs up the image);
      // colours as written (sRGB bytes, taken as they are).
      if (const AttributeChannel* t = a.channel("TEXCOORD_0")) {
        for (size_t w = 0; w < a.wedge_count(); ++w) {
          float& v = a.values[w * static_cast<size_t>(a.stride) + static_cast<size_t>(t->offset) + 1];
          v = 1.0f - v;
        }
      }
      if (const AttributeChannel* n = a.channel("NORMAL")) {
        for (size_t w = 0; w < a.wedge_count(); ++w) {
          float* x = a.values.data() + w * static_cast<size_t>(a.stride) + static_cast<size_t>(n->offset);
          const double l = std::sqrt(double(x[0]) * x[0] + double(x[1]) * x[1] + double(x[2]) * x[2]);
          if (l > 0) x[0] = float(x[0] / l), x[1] = float(x[1] / l), x[2] = float(x[2] / l);
        }
      }
      a.corners = out_.corners;
    }
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(Kind kind, const std::string& problem) const { throw IoError(kind, path_, problem); }
  [[noreturn]] void fail_header(const std::string& problem) const {
    fail(Kind::kParse, "PLY header line " + std::to_string(line_no_) + ": " + problem);
  }
  // A problem in the body: where it is (line or byte), and in which element.
  [[noreturn]] void fail_body(Kind kind, const Element& e, int64_t row, const std::string& problem) const {
    const std::string where = format_ == Format::kAscii ? "line " + std::to_string(line_no_)
                                                        : "byte " + std::to_string(pos_);
    fail(kind, where + ": " + e.name.substr(0, 40) + " " + std::to_string(row) + ": " + problem);
  }

  void parse_header() {
    const char* const data = file_.data();
    const size_t size = file_.size();
    bool have_format = false;
    // A UTF-8 byte-order mark (a Windows editor's) is no part of the 'ply' line.
    if (pos_ == 0 && size >= 3 && std::memcmp(data, "\xEF\xBB\xBF", 3) == 0) pos_ = 3;
    while (true) {
      if (pos_ >= size) fail(Kind::kParse, "PLY header has no end_header line");
      const char* eol = static_cast<const char*>(std::memchr(data + pos_, '\n', size - pos_));
      const size_t end = eol ? static_cast<size_t>(eol - data) : size;
      std::string_view line(data + pos_, end - pos_);
      pos_ = end < size ? end + 1 : size;
      ++line_no_;
      if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
      for (char c : line) {
        if (static_cast<unsigned char>(c) < 0x20 && c != '\t') fail_header("holds a control character (not a PLY header?)");
      }
      std::vector<std::string_view> w;
      for (size_t k = 0; k < line.size();) {
        while (k < line.size() && (line[k] == ' ' || line[k] == '\t')) ++k;
        const size_t b = k;
        while (k < line.size() && line[k] != ' ' && line[k] != '\t') ++k;
        if (k > b) w.push_back(line.substr(b, k - b));
      }
      if (line_no_ == 1) {
        if (w.size() != 1 || w[0] != "ply") fail(Kind::kParse, "not a PLY file (the first line must be 'ply')");
        continue;
      }
      if (w.empty()) continue;
      const std::string_view key = w[0];
      if (key == "comment" && w.size() >= 3 && lower(w[1]) == "texturefile") {
        // MeshLab's convention (and others'): the texture the u, v or texcoord properties map, by its name
        // beside the file; the rest of the line, so that a name may hold spaces.
        const size_t at = static_cast<size_t>(w[2].data() - line.data());
        std::string_view name = line.substr(at);
        while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.remove_suffix(1);
        texture_files_.emplace_back(name);
        continue;
      }
      if (key == "comment" || key == "obj_info") continue;
      if (key == "format") {
        if (have_format || w.size() != 3) fail_header("expected one 'format TYPE VERSION' line");
        double version = 0;
        const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), version);
        if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size()) {
          fail_header("format version '" + shown_token(w[2]) + "' is not a number");
        }
        if (w[1] == "ascii") {
          format_ = Format::kAscii;
        } else if (w[1] == "binary_little_endian") {
          format_ = Format::kLittle;
        } else if (w[1] == "binary_big_endian") {
          format_ = Format::kBig;
        } else {
          fail_header("unknown format '" + shown_token(w[1]) + "'");
        }
        have_format = true;
      } else if (key == "element") {
        if (w.size() != 3) fail_header("expected 'element NAME COUNT'");
        int64_t n = -1;
        const auto r = std::from_chars(w[2].data(), w[2].data() + w[2].size(), n);
        if (r.ec != std::errc() || r.ptr != w[2].data() + w[2].size() || n < 0 ||
            n > std::numeric_limits<int32_t>::max()) {
          fail_header("element count '" + shown_token(w[2]) + "' is not an integer in 0..2^31-1");
        }
        elements_.push_back({std::string(w[1]), n, {}});
      } else if (key == "property") {
        if (elements_.empty()) fail_header("a property before any element");
        Property p;
        if (w.size() == 5 && w[1] == "list") {
          p.count_type = type_named(w[2]);
          if (p.count_type == Type::kNone || is_float(p.count_type)) fail_header("list count type '" + shown_token(w[2]) + "'");
          p.type = type_named(w[3]);
          if (p.type == Type::kNone) fail_header("unknown list item type '" + shown_token(w[3]) + "'");
          p.name = w[4];
        } else if (w.size() == 3) {
          p.type = type_named(w[1]);
          if (p.type == Type::kNone) fail_header("unknown property type '" + shown_token(w[1]) + "'");
          p.name = w[2];
        } else {
          fail_header("expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME'");
        }
        elements_.back().properties.push_back(p);
      } else if (key == "end_header") {
        if (w.size() != 1) fail_header("'end_header' followed by more words");
        break;
      } else {
        fail_header("unknown keyword '" + shown_token(key) + "'");
      }
    }
    if (!have_format) fail(Kind::kParse, "PLY header has no format line");
    ++line_no_;  // the body's first line (ASCII)
  }

  // ---- Reading one value ------------------------------------------------------------------------------

  // ASCII: the next token; false at the end of the file. Newlines are counted for the messages.
  bool next_token(std::string_view& tok) {
    const char* const data = file_.data();
    const size_t size = file_.size();
    while (pos_ < size && is_space(data[pos_])) line_no_ += data[pos_++] == '\n';
    if (pos_ >= size) return false;
    const size_t b = pos_;
    while (pos_ < size && !is_space(data[pos_])) ++pos_;
    tok = std::string_view(data + b, pos_ - b);
    return true;
  }

  [[noreturn]] void truncated(const Element& e, int64_t row) const {
    fail(Kind::kParse, "truncated PLY: the header declares " + std::to_string(e.count) + " " + e.name.substr(0, 40) +
                           " elements, the data ends in number " + std::to_string(row));
  }

  double ascii_number(const Element& e, int64_t row) {
    std::string_view tok;
    if (!next_token(tok)) truncated(e, row);
    double v = 0;
    const auto r = parse_token(tok, v);
    if (r.ec == std::errc::result_out_of_range) {
      fail_body(Kind::kBadCoordinates, e, row, "value '" + shown_token(tok) + "' is out of the range of a double");
    }
    if (r.ec != std::errc()) fail_body(Kind::kParse, e, row, "'" + shown_token(tok) + "' is not a number");
    return v;
  }

  int64_t ascii_integer(const Element& e, int64_t row, const char* what) {
    std::string_view tok;
    if (!next_token(tok)) truncated(e, row);
    int64_t v = 0;
    const auto r = parse_token(tok, v);
    if (r.ec != std::errc()) {
      fail_body(Kind::kParse, e, row, "'" + shown_token(tok) + "' is not " + what);
    }
    return v;
  }

  template <typename T>
  T load(size_t at) const {
    unsigned char b[sizeof(T)];
    std::memcpy(b, file_.data() + at, sizeof(T));
    if (swap_) std::reverse(b, b + sizeof(T));
    T v;
    std::memcpy(&v, b, sizeof(T));
    return v;
  }

  // Binary: one value of type `t` at pos_, advanced past it; the caller has checked the bytes are there.
  double binary_value(Type t) {
    const size_t at = pos_;
    pos_ += static_cast<size_t>(size_of(t));
    switch (t) {
      case Type::kInt8: return load<int8_t>(at);
      case Type::kUint8: return load<uint8_t>(at);
      case Type::kInt16: return load<int16_t>(at);
      case Type::kUint16: return load<uint16_t>(at);
      case Type::kInt32: return load<int32_t>(at);
      case Type::kUint32: return load<uint32_t>(at);
      case Type::kFloat32: return load<float>(at);
      default: return load<double>(at);
    }
  }

  size_t bytes_left() const { return file_.size() - pos_; }

  // ---- Elements ---------------------------------------------------------------------------------------

  void read_element(const Element& e) {
    const bool is_vertex = e.name == "vertex", is_face = e.name == "face";
    int xyz[3] = {-1, -1, -1};
    int indices = -1, texnumber = -1;
    std::string others;
    // Per-vertex attributes: property -> (row offset); channels NORMAL, TEXCOORD_0, COLOR_0 as present.
    std::vector<int> slot(e.properties.size(), -1);
    std::vector<double> scale(e.properties.size(), 1.0);
    if (is_vertex) plan_vertex_attributes(e, slot, scale);
    for (size_t k = 0; k < e.properties.size(); ++k) {
      const Property& p = e.properties[k];
      bool used = slot[k] >= 0;
      if (is_vertex && !p.is_list()) {
        for (int c = 0; c < 3; ++c) {
          if (p.name == std::string(1, static_cast<char>('x' + c))) xyz[c] = static_cast<int>(k), used = true;
        }
      }
      if (is_face && p.is_list() && (p.name == "vertex_indices" || p.name == "vertex_index") && indices < 0) {
        if (is_float(p.type)) fail(Kind::kParse, "PLY face list '" + p.name + "' has float items, vertex indices needed");
        indices = static_cast<int>(k);
        used = true;
      }
      if (is_face && !p.is_list() && p.name == "texnumber" && !texture_files_.empty()) {
        texnumber = static_cast<int>(k);
        used = true;
      }
      if (!used) others += (others.empty() ? "" : ", ") + p.name.substr(0, 40);
    }
    if (is_vertex && (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0)) {
      fail(Kind::kParse, "PLY vertex element has no x, y and z properties");
    }
    if (is_face && indices < 0) fail(Kind::kParse, "PLY face element has no vertex_indices list");
    if (e.count > 0 && (is_vertex || is_face) && !others.empty()) {
      out_.not_carried["PLY " + e.name + " properties (" + others + ")"] = static_cast<size_t>(e.count);
    }
    if (e.count > 0 && !is_vertex && !is_face) {
      out_.not_carried["PLY '" + e.name.substr(0, 40) + "' elements"] = static_cast<size_t>(e.count);
    }

    // No more rows than the rest of the file can hold: a binary row takes at least its scalars and list
    // counts, an ASCII value at least 2 bytes (1 for the file's last).
    size_t min_row = 0;
    for (const Property& p : e.properties) {
      min_row += format_ == Format::kAscii ? 2 : static_cast<size_t>(size_of(p.is_list() ? p.count_type : p.type));
    }
    if (min_row > 0 && static_cast<uint64_t>(e.count) * min_row > bytes_left() + 1) {
      fail(Kind::kParse, "truncated PLY: the header declares " + std::to_string(e.count) + " " + e.name.substr(0, 40) +
                             " elements (at least " + std::to_string(static_cast<uint64_t>(e.count) * min_row) +
                             " bytes), " + std::to_string(bytes_left()) + " bytes follow");
    }
    if (is_vertex) out_.positions.reserve(3 * static_cast<size_t>(e.count));
    CornerAttributes& attr = out_.attributes;
    const size_t stride = static_cast<size_t>(attr.stride);
    if (is_vertex && stride > 0) attr.values.assign(stride * static_cast<size_t>(e.count), 0.0f);
    if (is_face) {
      out_.polygon_start.reserve(static_cast<size_t>(e.count) + 1);
      out_.corners.reserve(3 * static_cast<size_t>(e.count));
    }

    for (int64_t row = 0; row < e.count; ++row) {
      double x[3] = {0, 0, 0};
      double texture = 0;
      bool kept = false;
      for (size_t k = 0; k < e.properties.size(); ++k) {
        const Property& p = e.properties[k];
        if (!p.is_list()) {
          double v;
          if (format_ == Format::kAscii) {
            v = ascii_number(e, row);
          } else {
            if (bytes_left() < static_cast<size_t>(size_of(p.type))) truncated(e, row);
            v = binary_value(p.type);
          }
          for (int c = 0; c < 3; ++c) {
            if (xyz[c] == static_cast<int>(k)) x[c] = v;
          }
          if (texnumber == static_cast<int>(k)) texture = v;
          if (slot[k] >= 0) {
            // Attributes are floats: a value beyond a float's range is as unusable as a NaN.
            const float f = static_cast<float>(v * scale[k]);
            if (!std::isfinite(f)) {
              fail_body(Kind::kBadCoordinates, e, row, p.name + " is NaN, infinite or beyond a float's range");
            }
            attr.values[static_cast<size_t>(row) * stride + static_cast<size_t>(slot[k])] = f;
          }
          continue;
        }
        const bool corners = static_cast<int>(k) == indices;
        int64_t n;
        if (format_ == Format::kAscii) {
          n = ascii_integer(e, row, "a list count");
          // Every item takes at least 2 bytes (1 for the file's last).
          if (n < 0 || static_cast<uint64_t>(n) > (bytes_left() + 1) / 2) {
            fail_body(Kind::kParse, e, row, "list count " + std::to_string(n) + " is more than the items left in the file (truncated?)");
          }
        } else {
          if (bytes_left() < static_cast<size_t>(size_of(p.count_type))) truncated(e, row);
          const double c = binary_value(p.count_type);
          n = static_cast<int64_t>(c);
          if (n < 0 || static_cast<uint64_t>(n) * static_cast<uint64_t>(size_of(p.type)) > bytes_left()) {
            fail_body(Kind::kParse, e, row, "list count " + std::to_string(n) + " is more than the data left in the file (truncated?)");
          }
        }
        if (corners) {
          face_start_ = out_.corners.size();
          ++out_.faces_read;
        }
        for (int64_t i = 0; i < n; ++i) {
          if (!corners) {
            if (format_ == Format::kAscii) {
              (void)ascii_number(e, row);
            } else {
              pos_ += static_cast<size_t>(size_of(p.type));
            }
            continue;
          }
          const int64_t index = format_ == Format::kAscii ? ascii_integer(e, row, "a vertex index")
                                                          : static_cast<int64_t>(binary_value(p.type));
          if (index < 0 || index >= vertex_count_) {
            fail_body(Kind::kBadIndex, e, row, "uses vertex index " + std::to_string(index) + " but the file has " +
                                                   std::to_string(vertex_count_) + " vertices");
          }
          add_corner(static_cast<int32_t>(index));
        }
        if (corners) kept = end_face();
      }
      if (kept && texnumber >= 0) {
        face_texture_.push_back(std::isfinite(texture) && std::fabs(texture) < 1e9 ? static_cast<int64_t>(texture) : -2);
      }
      if (is_vertex) {
        for (int c = 0; c < 3; ++c) {
          if (!std::isfinite(x[c])) fail_body(Kind::kBadCoordinates, e, row, "a coordinate is NaN or infinite");
        }
        out_.positions.insert(out_.positions.end(), {x[0], x[1], x[2]});
      }
    }
  }

  // Which vertex properties are attributes: nx ny nz; u v (s t, texture_u texture_v, texture_s texture_t);
  // red green blue [alpha] (integers scaled to 0..1). A channel is taken only when all its components are there.
  void plan_vertex_attributes(const Element& e, std::vector<int>& slot, std::vector<double>& scale) {
    auto find = [&e](std::initializer_list<const char*> names) {
      for (const char* n : names) {
        for (size_t k = 0; k < e.properties.size(); ++k) {
          if (!e.properties[k].is_list() && e.properties[k].name == n) return static_cast<int>(k);
        }
      }
      return -1;
    };
    const int nx = find({"nx"}), ny = find({"ny"}), nz = find({"nz"});
    const int u = find({"u", "s", "texture_u", "texture_s"}), v = find({"v", "t", "texture_v", "texture_t"});
    const int r = find({"red", "diffuse_red"}), g = find({"green", "diffuse_green"}),
              b = find({"blue", "diffuse_blue"}), a = find({"alpha", "diffuse_alpha"});
    CornerAttributes& attr = out_.attributes;
    auto take = [&](std::initializer_list<int> props, const char* name, AttributeKind kind, int width) {
      for (int k : props) {
        if (k < 0) return;
      }
      const int offset = attr.stride;
      attr.add_channel(name, kind, width);
      int i = 0;
      for (int k : props) {
        slot[static_cast<size_t>(k)] = offset + i++;
        const Type t = e.properties[static_cast<size_t>(k)].type;
        if (kind == AttributeKind::kColor && !is_float(t)) {
          scale[static_cast<size_t>(k)] = t == Type::kUint16 || t == Type::kInt16 ? 1.0 / 65535.0 : 1.0 / 255.0;
        }
      }
    };
    take({nx, ny, nz}, "NORMAL", AttributeKind::kNormal, 3);
    take({u, v}, "TEXCOORD_0", AttributeKind::kTexcoord, 2);
    if (a >= 0) {
      take({r, g, b, a}, "COLOR_0", AttributeKind::kColor, 4);
    } else {
      take({r, g, b}, "COLOR_0", AttributeKind::kColor, 3);
    }
  }

  // A material per TextureFile comment, named by its file, its texture the file beside the PLY; a file that is
  // not there is said as the OBJ reader says a map_Kd it cannot find, and the mesh loads untextured. Each face
  // has the texture its texnumber property picks (MeshLab's, for several), else the first.
  void read_texture_files() {
    namespace fs = std::filesystem;
    for (const std::string& written : texture_files_) {
      MaterialInfo m;
      m.name = fs::path(forward_slashes(written)).stem().string();
      m.metallic = 0.0;  // a texture's colours, as an OBJ's: not a metal
      const fs::path file = fs::path(path_).parent_path() / forward_slashes(written);
      m.texture_file = file.string();
      std::error_code ec;
      if (fs::is_regular_file(file, ec)) {
        out_.files_read.push_back(file.lexically_normal().string());
      } else {
        out_.missing_files.push_back(path_ + ": TextureFile " + written + " not found at " +
                                     file.lexically_normal().string() + " (the mesh loads untextured)");
      }
      out_.materials.push_back(std::move(m));
    }
    const auto n = static_cast<int64_t>(out_.materials.size());
    if (face_texture_.empty()) face_texture_.assign(out_.polygon_count(), 0);
    out_.polygon_material.reserve(face_texture_.size());
    size_t beyond = 0;
    for (const int64_t t : face_texture_) {
      out_.polygon_material.push_back(t >= 0 && t < n ? static_cast<int32_t>(t) : -1);
      beyond += t < -1 || t >= n;  // -1 is MeshLab's own "no texture"
    }
    if (beyond) {
      out_.defaults_given["PLY faces whose texnumber names no TextureFile of the header: given no material"] += beyond;
    }
  }

  void add_corner(int32_t c) { add_polygon_corner(out_, face_start_, c); }
  bool end_face() { return end_polygon(out_, face_start_, path_); }

  const std::string& path_;
  const FileBytes file_;
  size_t pos_ = 0;
  int64_t line_no_ = 0;
  Format format_ = Format::kAscii;
  bool swap_ = false;
  std::vector<Element> elements_;
  std::vector<std::string> texture_files_;  ///< the header's TextureFile comments, as written
  std::vector<int64_t> face_texture_;        ///< per face kept: its texnumber (empty: the face has none)
  int64_t vertex_count_ = 0;
  size_t face_start_ = 0;
  RawPolygons out_;
};

}  // namespace

RawPolygons read_ply(const std::string& path) { return PlyParser(path).run(); }

}  // namespace basin::detail
