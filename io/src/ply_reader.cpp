// PLY reader (Turk's polygon file format): the whole file mapped, the header parsed line by line, then the
// body read element by element in ASCII, binary little-endian or binary big-endian.
//
// Positions are the vertex element's x, y and z (any numeric type, read into doubles); faces are the face
// element's vertex_indices (or vertex_index) list. Texture coordinates come per vertex (u v and its other
// names) or per face corner, as MeshLab and photogrammetry tools write a textured mesh: the face's texcoord
// list, u v for each corner in the order of its vertex_indices; a corner's own wins over its vertex's, since
// only it can hold a seam (a vertex whose faces map it to different places in the texture). Every other
// property and element is read past and reported in LoadReport::not_carried.
//
// Every count is checked against the bytes left before anything is reserved or read, so a header declaring
// billions of elements, or a list of millions of items in a short file, is a one-line error; errors name the
// header line, the body line (ASCII) or byte offset (binary), and the element. A corner repeating an earlier
// one of the same face is removed, and a face left with fewer than 3 corners is dropped and counted, as the
// OBJ and OFF readers do.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <limits>
#include <string_view>
#include <unordered_map>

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

// A corner's wedge: its vertex and its texture coordinates' bits (or the vertex's own, `own`).
struct WedgeKey {
  int32_t vertex;
  bool own;
  uint32_t u, v;
  bool operator==(const WedgeKey& o) const {
    return vertex == o.vertex && own == o.own && u == o.u && v == o.v;
  }
};
struct WedgeKeyHash {
  size_t operator()(const WedgeKey& k) const {
    uint64_t h =
        (static_cast<uint64_t>(static_cast<uint32_t>(k.vertex)) << 1 | k.own) * 0x9E3779B97F4A7C15ull;
    h ^= (static_cast<uint64_t>(k.u) << 32 | k.v) + 0x632BE59BD9B4E019ull + (h << 6) + (h >> 2);
    return static_cast<size_t>(h);
  }
};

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
    if (corners_mapped_ > 0) build_corner_wedges();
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
    int indices = -1, texnumber = -1, texcoords = -1;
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
      if (is_face && p.is_list() && p.name == "texcoord" && texcoords < 0) {
        texcoords = static_cast<int>(k);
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
      face_texcoords_ = texcoords >= 0;
      if (face_texcoords_) corner_uv_.reserve(6 * static_cast<size_t>(e.count));
    }

    for (int64_t row = 0; row < e.count; ++row) {
      double x[3] = {0, 0, 0};
      double texture = 0;
      row_indices_.clear();
      row_uv_.clear();
      int64_t index_count = -1, uv_count = -1;  // this row's lists, once read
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
        const bool corners = static_cast<int>(k) == indices, uv = static_cast<int>(k) == texcoords;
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
        if (corners) index_count = n;
        if (uv) uv_count = n;
        // Checked at the second of the two lists, whichever comes first: an empty list is a face without.
        if (index_count >= 0 && uv_count > 0 && uv_count != 2 * index_count) {
          fail_body(Kind::kParse, e, row,
                    "texcoord list has " + std::to_string(uv_count) + " values for its " +
                        std::to_string(index_count) + " corners (u v per corner)");
        }
        for (int64_t i = 0; i < n; ++i) {
          if (uv) {
            const double v = format_ == Format::kAscii ? ascii_number(e, row) : binary_value(p.type);
            // Attributes are floats: a value beyond a float's range is as unusable as a NaN.
            const float f = static_cast<float>(v);
            if (!std::isfinite(f)) {
              fail_body(Kind::kBadCoordinates, e, row, "texcoord is NaN, infinite or beyond a float's range");
            }
            row_uv_.push_back(f);
          } else if (!corners) {
            if (format_ == Format::kAscii) {
              (void)ascii_number(e, row);
            } else {
              pos_ += static_cast<size_t>(size_of(p.type));
            }
          } else {
            const int64_t index = format_ == Format::kAscii ? ascii_integer(e, row, "a vertex index")
                                                            : static_cast<int64_t>(binary_value(p.type));
            if (index < 0 || index >= vertex_count_) {
              fail_body(Kind::kBadIndex, e, row,
                        "uses vertex index " + std::to_string(index) + " but the file has " +
                            std::to_string(vertex_count_) + " vertices");
            }
            row_indices_.push_back(static_cast<int32_t>(index));
          }
        }
      }
      const bool kept = is_face && add_face();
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

  // The face of this row's lists: its corners, a repeat of an earlier one removed, each with its texcoord
  // pair (NaN for none); false when it is dropped (fewer than 3 distinct corners).
  bool add_face() {
    const size_t start = out_.corners.size();
    ++out_.faces_read;
    const bool mapped = !row_uv_.empty();
    for (size_t i = 0; i < row_indices_.size(); ++i) {
      add_polygon_corner(out_, start, row_indices_[i]);
      if (!face_texcoords_ || out_.corners.size() * 2 == corner_uv_.size()) continue;  // none, or a repeat
      const float nan = std::numeric_limits<float>::quiet_NaN();
      corner_uv_.push_back(mapped ? row_uv_[2 * i] : nan);
      corner_uv_.push_back(mapped ? row_uv_[2 * i + 1] : nan);
    }
    const bool kept = end_polygon(out_, start, path_);
    if (face_texcoords_) corner_uv_.resize(2 * out_.corners.size());
    if (kept && mapped) corners_mapped_ += out_.corners.size() - start;
    return kept;
  }

  // With a face's texcoord lists, a wedge per distinct (vertex, texcoord pair) of the corners: the vertex's
  // row of attributes (its normal, colour) with the corner's texture coordinates, v flipped as a vertex's is.
  // A corner whose face has an empty list takes its vertex's u v where the vertex element has them, else 0 0.
  void build_corner_wedges() {
    const CornerAttributes& per_vertex = out_.attributes;  // one row per vertex, TEXCOORD_0 flipped already
    CornerAttributes a;
    a.channels = per_vertex.channels;
    a.stride = per_vertex.stride;
    const AttributeChannel* own = per_vertex.channel("TEXCOORD_0");
    if (!own) a.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
    const size_t stride = static_cast<size_t>(a.stride), from = static_cast<size_t>(per_vertex.stride);
    const size_t uv = static_cast<size_t>(a.channel("TEXCOORD_0")->offset);
    std::unordered_map<WedgeKey, int32_t, WedgeKeyHash> wedge;
    std::vector<uint8_t> own_used(own ? static_cast<size_t>(vertex_count_) : 0, 0);
    size_t defaulted = 0;
    a.corners.reserve(out_.corners.size());
    for (size_t c = 0; c < out_.corners.size(); ++c) {
      const int32_t vertex = out_.corners[c];
      const bool mapped = !std::isnan(corner_uv_[2 * c]);
      // + 0.0f: -0 and 0 are one wedge, not a seam.
      const float u = mapped ? corner_uv_[2 * c] + 0.0f : 0.0f,
                  v = mapped ? 1.0f - corner_uv_[2 * c + 1] : 0.0f;
      const bool from_vertex = !mapped && own;
      defaulted += !mapped && !own;
      if (from_vertex) own_used[static_cast<size_t>(vertex)] = 1;
      WedgeKey key{vertex, from_vertex, 0, 0};
      if (!from_vertex) std::memcpy(&key.u, &u, 4), std::memcpy(&key.v, &v, 4);
      const auto it = wedge.emplace(key, static_cast<int32_t>(a.wedge_count()));
      if (it.second) {
        const float* row = per_vertex.values.data() + static_cast<size_t>(vertex) * from;
        a.values.insert(a.values.end(), row, row + from);
        a.values.resize(a.values.size() - from + stride);
        if (!from_vertex) {
          float* t = a.values.data() + a.values.size() - stride + uv;
          t[0] = u, t[1] = v;
        }
      }
      a.corners.push_back(it.first->second);
    }
    if (own) {
      std::vector<uint8_t> used(own_used.size(), 0);
      for (const int32_t vertex : out_.corners) used[static_cast<size_t>(vertex)] = 1;
      size_t replaced = 0;
      for (size_t k = 0; k < used.size(); ++k) replaced += used[k] && !own_used[k];
      if (replaced) {
        const char* what =
            "PLY vertex texture coordinates (u v) replaced by their corners' (the face texcoord lists)";
        out_.not_carried[what] += replaced;
      }
    }
    if (defaulted) {
      const char* what =
          "PLY face corners without texture coordinates (an empty texcoord list), which others have: given "
          "(0, 0)";
      out_.defaults_given[what] += defaulted;
    }
    out_.attributes = std::move(a);
  }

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
  std::vector<int32_t> row_indices_;  ///< this face's vertex_indices, as written
  std::vector<float> row_uv_;         ///< this face's texcoord list, as written
  bool face_texcoords_ = false;       ///< whether the face element has a texcoord list
  std::vector<float> corner_uv_;      ///< with it, per corner kept: its face's u v as written (NaN: none)
  size_t corners_mapped_ = 0;         ///< corners kept whose face has a texcoord list
  RawPolygons out_;
};

}  // namespace

RawPolygons read_ply(const std::string& path) { return PlyParser(path).run(); }

}  // namespace basin::detail
