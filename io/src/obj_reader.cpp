// Wavefront OBJ reader: the whole file mapped, then one pass over the bytes with std::from_chars.
// It gives what OpenMesh's reader gives on a valid file (vertex order, faces with their corners' repeats
// removed, faces of fewer than 3 distinct corners dropped, forward references allowed), but in double precision
// (OpenMesh parses floats), at several times the speed, with line numbers in its errors and lines continued
// with a backslash joined.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <string_view>
#include <unordered_map>

#include "basin/error.hpp"
#include "file_bytes.hpp"
#include "io_internal.hpp"

namespace basin::detail {

namespace {

using Kind = IoError::Kind;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

class ObjParser {
 public:
  explicit ObjParser(const std::string& path) : path_(path) {}

  RawPolygons run() {
    const FileBytes file(path_);
    // Capacity for the most a file of this size can hold ("v 0 0 0" is 8 bytes, a corner 2): untouched
    // reserved memory costs nothing, and no array is copied as it grows. Capped (2^27 elements each), so that
    // a huge file never asks for more address space than the machine could back; past that, arrays grow.
    const auto at_most = [](size_t n) { return std::min(n, size_t{1} << 27); };
    out_.positions.reserve(at_most(file.size() * 3 / 8 + 3));
    out_.corners.reserve(at_most(file.size() / 2 + 1));
    out_.polygon_start.reserve(at_most(file.size() / 6 + 2));
    out_.polygon_start.push_back(0);
    const char* p = file.data();
    const char* const end = p + file.size();
    // A UTF-8 byte-order mark (a Windows editor's) is no part of the first line.
    if (end - p >= 3 && std::memcmp(p, "\xEF\xBB\xBF", 3) == 0) p += 3;
    std::string joined;
    auto line_end = [end](const char* from) {
      const char* eol = static_cast<const char*>(std::memchr(from, '\n', static_cast<size_t>(end - from)));
      return eol ? eol : end;
    };
    while (p < end) {
      ++line_no_;
      const char* eol = line_end(p);
      const char* e = eol;
      while (e > p && e[-1] == '\r') --e;
      if (e > p && e[-1] == '\\') {
        // A continued line: join it with the lines that follow (rare, so a copy is fine). Errors name the
        // first physical line.
        const int64_t first = line_no_;
        joined.assign(p, e - 1);
        p = eol + 1;
        while (p < end) {
          ++line_no_;
          eol = line_end(p);
          e = eol;
          while (e > p && e[-1] == '\r') --e;
          const bool more = e > p && e[-1] == '\\';
          joined.push_back(' ');
          joined.append(p, more ? e - 1 : e);
          p = eol + 1;
          if (!more) break;
        }
        const int64_t last = line_no_;
        line_no_ = first;
        parse_line(joined.data(), joined.data() + joined.size());
        line_no_ = last;
        continue;
      }
      parse_line(p, e);
      p = eol + 1;
    }
    check_forward_references();
    if (!has_material_) out_.polygon_material.clear();
    if (out_.names.empty()) out_.polygon_name.clear();
    build_attributes();
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(Kind kind, const std::string& problem) const {
    throw IoError(kind, path_, "line " + std::to_string(line_no_) + ": " + problem);
  }

  static const char* skip_blanks(const char* s, const char* e) {
    while (s < e && is_blank(*s)) ++s;
    return s;
  }
  // End of a token: a blank, the end of the line, or the start of a comment.
  static bool at_token_end(const char* s, const char* e) { return s == e || is_blank(*s) || *s == '#'; }

  static std::string token_at(const char* s, const char* e) {
    const char* t = s;
    while (t < e && !is_blank(*t)) ++t;
    return std::string(s, t);
  }

  void parse_line(const char* s, const char* e) {
    s = skip_blanks(s, e);
    if (s == e || *s == '#') return;
    const char* k = s;
    while (s < e && !is_blank(*s) && *s != '#') ++s;
    const std::string_view kw(k, static_cast<size_t>(s - k));
    if (kw == "v") {
      parse_vertex(s, e);
    } else if (kw == "f") {
      parse_face(s, e);
    } else if (kw == "vt") {
      parse_floats(s, e, 2, 3, "texture coordinate", vt_);
    } else if (kw == "vn") {
      parse_floats(s, e, 3, 3, "normal", vn_);
    } else if (kw == "vp") {
      ++out_.not_carried["OBJ parameter-space vertices (vp lines)"];
    } else if (kw == "l") {
      ++out_.not_carried["OBJ line elements (l lines)"];
    } else if (kw == "p") {
      ++out_.not_carried["OBJ point elements (p lines)"];
    } else if (kw == "usemtl") {
      use_material(s, e);
    } else if (kw == "mtllib") {
      // The library's materials are carried by name (usemtl); the file itself, and the textures it names, go
      // beside an OBJ output.
      const std::string name = rest_of_line(s, e);
      if (!name.empty()) out_.material_libraries.push_back(name);
    } else if (kw == "o" || kw == "g") {
      // A new object starts with no group; `g default` is the spec's name for no group. (A `g` of several
      // names is one name here, as it is to Blender and assimp.)
      const std::string name = rest_of_line(s, e);
      if (kw == "o") {
        part_ = {name, ""};
      } else {
        part_.group = name == "default" ? "" : name;
      }
      name_known_ = false;  // numbered at its first face: an `o` before a `g` names no face
    } else if (kw == "s") {
      // Smoothing groups name the same triangles.
    } else {
      ++out_.not_carried["unrecognised OBJ statements (curves, surfaces, ...)"];
    }
  }

  double parse_coordinate(const char*& s, const char* e, int k) {
    s = skip_blanks(s, e);
    if (s == e || *s == '#') {
      fail(Kind::kParse, "vertex has " + std::to_string(k) + " coordinates, 3 needed");
    }
    const char* t = s;
    if (*t == '+') ++t;  // from_chars takes no leading '+'; strtod (and OBJ writers) do
    double x = 0;
    const auto r = std::from_chars(t, e, x);
    if (r.ec == std::errc::result_out_of_range) {
      fail(Kind::kBadCoordinates, "vertex coordinate '" + token_at(s, e) + "' is out of the range of a double");
    }
    if (r.ec != std::errc() || !at_token_end(r.ptr, e)) {
      fail(Kind::kParse, "vertex coordinates cannot be read ('" + token_at(s, e) + "')");
    }
    if (!std::isfinite(x)) fail(Kind::kBadCoordinates, "vertex has a NaN or infinite coordinate");
    s = r.ptr;
    return x;
  }

  // The rest of a line without its comment and its surrounding blanks.
  static std::string rest_of_line(const char* s, const char* e) {
    s = skip_blanks(s, e);
    const char* t = e;
    for (const char* h = s; h < e; ++h) {
      if (*h == '#') {
        t = h;
        break;
      }
    }
    while (t > s && is_blank(t[-1])) --t;
    return std::string(s, t);
  }

  // `min` to `max` numbers of a vt or vn line; the first `keep` (min) are stored.
  void parse_floats(const char* s, const char* e, int min, int max, const char* what, std::vector<float>& out) {
    for (int k = 0; k < max; ++k) {
      s = skip_blanks(s, e);
      if (s == e || *s == '#') {
        if (k < min) fail(Kind::kParse, std::string(what) + " has " + std::to_string(k) + " values, " + std::to_string(min) + " needed");
        break;
      }
      const char* t = s;
      if (*t == '+') ++t;
      double x = 0;
      const auto r = std::from_chars(t, e, x);
      if (r.ec != std::errc() || !at_token_end(r.ptr, e)) {
        fail(Kind::kParse, std::string(what) + " cannot be read ('" + token_at(s, e) + "')");
      }
      // Attributes are floats: a value beyond a float's range is as unusable as a NaN.
      if (!std::isfinite(static_cast<float>(x))) {
        fail(Kind::kBadCoordinates, std::string(what) + " has a NaN or infinite value, or one beyond a float's range");
      }
      if (k < min) out.push_back(static_cast<float>(x));
      s = r.ptr;
    }
  }

  void parse_vertex(const char* s, const char* e) {
    // After x y z: a w (for rational curves; nothing to a polygon), or the r g b (a) that some writers
    // (MeshLab, ZBrush, scanners) put there, which a mesh does not carry: counted, not read.
    for (int k = 0; k < 3; ++k) out_.positions.push_back(parse_coordinate(s, e, k));
    ++vertices_;
    int extra = 0;
    for (const char* t = skip_blanks(s, e); t < e && *t != '#'; t = skip_blanks(t, e)) {
      ++extra;
      while (t < e && !is_blank(*t) && *t != '#') ++t;
    }
    if (extra >= 3) ++out_.not_carried["OBJ vertex colours (r g b after x y z on v lines)"];
  }

  // One index of a corner ("v", "v/t", "v//n", "v/t/n"); false when there is none at `s`.
  bool parse_index(const char*& s, const char* e, int64_t& value) {
    const char* t = s;
    if (t < e && *t == '+') ++t;
    const auto r = std::from_chars(t, e, value);
    if (r.ec == std::errc::invalid_argument) return false;
    if (r.ec != std::errc()) fail(Kind::kBadIndex, "face index '" + token_at(s, e) + "' is out of range");
    s = r.ptr;
    return true;
  }

  void parse_face(const char* s, const char* e) {
    const size_t start = out_.corners.size();
    ++out_.faces_read;
    while (true) {
      s = skip_blanks(s, e);
      if (s == e || *s == '#') break;
      const char* corner = s;
      int64_t v = 0, vt = 0, vn = 0;
      if (!parse_index(s, e, v)) fail(Kind::kParse, "face corner '" + token_at(corner, e) + "' is not a vertex index");
      if (s < e && *s == '/') {
        ++s;
        parse_index(s, e, vt);
        if (s < e && *s == '/') {
          ++s;
          if (!parse_index(s, e, vn)) fail(Kind::kParse, "face corner '" + token_at(corner, e) + "' has no normal index after '//'");
        }
      }
      if (!at_token_end(s, e)) fail(Kind::kParse, "face corner '" + token_at(corner, e) + "' cannot be read");
      int64_t index = 0;
      if (v > 0) {
        index = v - 1;
        if (index > std::numeric_limits<int32_t>::max()) {
          fail(Kind::kBadIndex, "vertex index " + std::to_string(v) + " is too large");
        }
        // Forward references are legal (OpenMesh reads every vertex first); checked once the file is read.
        max_index_ = std::max(max_index_, index);
        if (index >= vertices_) record_forward(v);
      } else if (v < 0) {
        index = vertices_ + v;  // -1 is the latest vertex
        if (index < 0) {
          fail(Kind::kBadIndex, "relative vertex index " + std::to_string(v) + " reaches before the first vertex (" +
                                    std::to_string(vertices_) + " read so far)");
        }
      } else {
        fail(Kind::kBadIndex, "vertex index 0 (OBJ counts from 1)");
      }
      const size_t before = out_.corners.size();
      add_polygon_corner(out_, start, static_cast<int32_t>(index));
      if (out_.corners.size() > before) {
        corner_vt_.push_back(attribute_index(vt, static_cast<int64_t>(vt_.size() / 2), "texture coordinate"));
        corner_vn_.push_back(attribute_index(vn, static_cast<int64_t>(vn_.size() / 3), "normal"));
      }
    }
    if (end_polygon(out_, start, path_)) {
      out_.polygon_material.push_back(material_);
      if (!name_known_) name_ = name_index(out_.names, part_), name_known_ = true;
      out_.polygon_name.push_back(name_);
    } else {
      corner_vt_.resize(out_.corners.size());
      corner_vn_.resize(out_.corners.size());
    }
  }

  // A corner's vt or vn reference as a 0-based index (-1: none); relative ones count back from the last read.
  int64_t attribute_index(int64_t i, int64_t read_so_far, const char* what) {
    if (i == 0) return -1;
    if (i < 0) {
      const int64_t r = read_so_far + i;
      if (r < 0) fail(Kind::kBadIndex, std::string("relative ") + what + " index " + std::to_string(i) + " reaches before the first");
      return r;
    }
    max_attribute_line_ = std::max(max_attribute_line_, line_no_);
    return i - 1;
  }

  // The corners' (vt, vn) pairs as wedges: NORMAL and TEXCOORD_0 (v flipped: glTF's v runs down the image,
  // OBJ's up), for the corners that name them; the others get defaults, counted.
  void build_attributes() {
    const bool has_vt = std::any_of(corner_vt_.begin(), corner_vt_.end(), [](int64_t i) { return i >= 0; });
    const bool has_vn = std::any_of(corner_vn_.begin(), corner_vn_.end(), [](int64_t i) { return i >= 0; });
    if (!has_vt && !has_vn) {
      if (!vt_.empty()) out_.not_carried["OBJ texture coordinates no face uses (vt lines)"] += vt_.size() / 2;
      if (!vn_.empty()) out_.not_carried["OBJ normals no face uses (vn lines)"] += vn_.size() / 3;
      return;
    }
    CornerAttributes& a = out_.attributes;
    if (has_vn) a.add_channel("NORMAL", AttributeKind::kNormal, 3);
    if (has_vt) a.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
    const int64_t nt = static_cast<int64_t>(vt_.size() / 2), nn = static_cast<int64_t>(vn_.size() / 3);
    std::unordered_map<uint64_t, int32_t> wedge;
    size_t missing_vt = 0, missing_vn = 0;
    a.corners.reserve(corner_vt_.size());
    for (size_t c = 0; c < corner_vt_.size(); ++c) {
      const int64_t t = has_vt ? corner_vt_[c] : -1, n = has_vn ? corner_vn_[c] : -1;
      if (t >= nt || n >= nn) {
        throw IoError(Kind::kBadIndex, path_,
                      "a face uses " + std::string(t >= nt ? "texture coordinate" : "normal") + " index " +
                          std::to_string((t >= nt ? t : n) + 1) + " but the file has " +
                          std::to_string(t >= nt ? nt : nn) + " (last such reference by line " +
                          std::to_string(max_attribute_line_) + ")");
      }
      missing_vt += has_vt && t < 0;
      missing_vn += has_vn && n < 0;
      const uint64_t key = (static_cast<uint64_t>(t + 1) << 32) | static_cast<uint64_t>(n + 1);
      const auto it = wedge.emplace(key, static_cast<int32_t>(a.wedge_count()));
      if (it.second) {
        if (has_vn) {
          if (n >= 0) {
            const double x = vn_[3 * n], y = vn_[3 * n + 1], z = vn_[3 * n + 2];
            const double l = std::sqrt(x * x + y * y + z * z);
            for (double w : {x, y, z}) a.values.push_back(static_cast<float>(l > 0 ? w / l : w));
          } else {
            a.values.insert(a.values.end(), {0.0f, 0.0f, 1.0f});
          }
        }
        if (has_vt) {
          a.values.push_back(t >= 0 ? vt_[2 * t] : 0.0f);
          a.values.push_back(t >= 0 ? 1.0f - vt_[2 * t + 1] : 0.0f);
        }
      }
      a.corners.push_back(it.first->second);
    }
    auto& given = out_.defaults_given;
    if (missing_vt)
      given["OBJ face corners without texture coordinates, which others have: given (0, 0)"] += missing_vt;
    if (missing_vn) given["OBJ face corners without normals, which others have: given +z"] += missing_vn;
  }

  void record_forward(int64_t v) {
    // Only the first line that referenced each too-large index matters for the message; keep the first few.
    if (forward_lines_.size() < 64) forward_lines_.push_back({line_no_, v});
  }

  void check_forward_references() {
    if (max_index_ < vertices_) return;
    for (const auto& [line, v] : forward_lines_) {
      if (v > vertices_) {
        line_no_ = line;
        fail(Kind::kBadIndex, "face uses vertex index " + std::to_string(v) + " but the file has " +
                                  std::to_string(vertices_) + " vertices");
      }
    }
    throw IoError(Kind::kBadIndex, path_,
                  "a face uses vertex index " + std::to_string(max_index_ + 1) + " but the file has " +
                      std::to_string(vertices_) + " vertices");
  }

  void use_material(const char* s, const char* e) {
    const std::string name = rest_of_line(s, e);
    has_material_ = true;
    for (size_t i = 0; i < out_.materials.size(); ++i) {
      if (out_.materials[i].name == name) {
        material_ = static_cast<int32_t>(i);
        return;
      }
    }
    MaterialInfo m;
    m.name = name;
    out_.materials.push_back(m);
    material_ = static_cast<int32_t>(out_.materials.size() - 1);
  }

  const std::string& path_;
  RawPolygons out_;
  int64_t line_no_ = 0;
  int64_t vertices_ = 0;
  int64_t max_index_ = -1;
  std::vector<std::pair<int64_t, int64_t>> forward_lines_;
  int32_t material_ = -1;
  bool has_material_ = false;
  PartName part_;      // the current o and g
  int32_t name_ = -1;  // its index in out_.names
  bool name_known_ = true;
  std::vector<float> vt_, vn_;                // u v per vt line; x y z per vn line
  std::vector<int64_t> corner_vt_, corner_vn_;  // per corner kept: 0-based vt and vn index, -1 for none
  int64_t max_attribute_line_ = 0;
};

}  // namespace

RawPolygons read_obj(const std::string& path) { return ObjParser(path).run(); }

}  // namespace basin::detail
