// OFF reader (Geomview's Object File Format): the whole file mapped, then one pass with std::from_chars.
//
// ASCII: an optional header keyword [ST][C][N][4][n]OFF, the counts (vertices, faces, an optional edge count),
// one vertex per line (x y z, or x y z w with the 4 prefix; normals, colours and texture coordinates after them
// are read as numbers and not kept), then one face per line (a corner count, the 0-based indices, an optional
// colour). '#' starts a comment. Binary ("OFF BINARY"): three int32 counts, 3 float32 per vertex, then per face
// an int32 corner count and the int32 indices; in little-endian order as OpenMesh writes it, or big-endian with
// a colour count after every face as Geomview writes it (the counts decide which).
//
// Every count is checked against what is left of the file before anything is reserved or read, so a header
// declaring billions of elements costs nothing; errors name the line (ASCII) or byte offset (binary). A corner
// repeating an earlier one of the same face is removed, and a face left with fewer than 3 corners is dropped and
// counted, as the OBJ reader does.
#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string_view>

#include "basin/error.hpp"
#include "file_bytes.hpp"
#include "io_internal.hpp"
#include "basin/internal/byte_order.hpp"

namespace basin::detail {

namespace {

using Kind = IoError::Kind;

bool is_blank(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

class OffParser {
 public:
  explicit OffParser(const std::string& path) : path_(path), file_(path) {}

  RawPolygons run() {
    p_ = file_.data();
    end_ = p_ + file_.size();
    // A UTF-8 byte-order mark (a Windows editor's) is no part of the OFF keyword.
    if (end_ - p_ >= 3 && std::memcmp(p_, "\xEF\xBB\xBF", 3) == 0) p_ += 3;
    out_.polygon_start.push_back(0);
    if (!next_line()) fail(Kind::kParse, "no OFF header (the file holds only blanks and comments)");
    parse_header();
    if (binary_) {
      read_binary();
    } else {
      read_ascii();
    }
    return std::move(out_);
  }

 private:
  [[noreturn]] void fail(Kind kind, const std::string& problem) const {
    throw IoError(kind, path_, (binary_ ? "" : "line " + std::to_string(line_no_) + ": ") + problem);
  }
  [[noreturn]] void fail_at(Kind kind, size_t offset, const std::string& problem) const {
    throw IoError(kind, path_, "byte " + std::to_string(offset) + ": " + problem);
  }

  // The tokens of the next line that holds any (comments stripped) into words_; false at the end of the file.
  bool next_line() {
    while (p_ < end_) {
      const char* eol = static_cast<const char*>(std::memchr(p_, '\n', static_cast<size_t>(end_ - p_)));
      if (!eol) eol = end_;
      const char* e = static_cast<const char*>(std::memchr(p_, '#', static_cast<size_t>(eol - p_)));
      if (!e) e = eol;
      ++line_no_;
      words_.clear();
      for (const char* s = p_; s < e;) {
        while (s < e && is_blank(*s)) ++s;
        const char* t = s;
        while (t < e && !is_blank(*t)) ++t;
        if (t > s) words_.emplace_back(s, static_cast<size_t>(t - s));
        s = t;
      }
      line_end_ = eol;
      p_ = eol < end_ ? eol + 1 : end_;
      if (!words_.empty()) return true;
    }
    return false;
  }

  int64_t count_token(std::string_view tok, const char* what) const {
    int64_t v = 0;
    const auto r = parse_token(tok, v);
    if (r.ec == std::errc::result_out_of_range) fail(Kind::kParse, std::string(what) + " '" + shown_token(tok) + "' is out of range");
    if (r.ec != std::errc()) fail(Kind::kParse, "'" + shown_token(tok) + "' is not " + what);
    return v;
  }

  void parse_header() {
    size_t next = 0;  // the first word of the current line not yet used
    const std::string_view magic = words_[0];
    double number;
    if (parse_token(magic, number).ec == std::errc()) {
      // No keyword: the file starts with the counts, which the keyword is optional before.
    } else {
      // [ST][C][N][4][n]OFF
      size_t k = 0;
      if (magic.substr(0, 2) == "ST") k = 2;
      if (k < magic.size() && magic[k] == 'C') ++k;
      if (k < magic.size() && magic[k] == 'N') ++k;
      if (k < magic.size() && magic[k] == '4') homogeneous_ = true, ++k;
      if (k < magic.size() && magic[k] == 'n') n_dimensional_ = true, ++k;
      if (magic.substr(k) != "OFF") {
        if (magic.find("OFF") != std::string_view::npos) {
          fail(Kind::kParse, "OFF keyword '" + shown_token(magic) + "' is not one of [ST][C][N][4][n]OFF");
        }
        fail(Kind::kParse, "not an OFF file (starts with '" + shown_token(magic) + "', no OFF keyword)");
      }
      next = 1;
      if (next < words_.size() && words_[next] == "BINARY") {
        binary_ = true;
        if (magic != "OFF" || words_.size() > 2) {
          fail(Kind::kParse, "binary OFF variant '" + shown_token(magic) +
                                 "' is not supported (only plain 'OFF BINARY': no normals, colours, texture "
                                 "coordinates or extra dimensions)");
        }
        return;
      }
      for (size_t i = next; i < words_.size(); ++i) {
        if (words_[i] == "BINARY") fail(Kind::kParse, "BINARY must come right after the OFF keyword");
      }
    }
    // The rest of the header: the dimension (nOFF), then the counts, on this line or the next ones.
    auto take = [&](const char* what) {
      while (next >= words_.size()) {
        if (!next_line()) fail(Kind::kParse, std::string("truncated: the header ends before the ") + what);
        next = 0;
      }
      return count_token(words_[next++], what);
    };
    if (n_dimensional_) {
      const int64_t dim = take("dimension");
      if (dim != 3) {
        fail(Kind::kParse, "an nOFF file of dimension " + std::to_string(dim) + " (only 3-dimensional vertices are meshes)");
      }
    }
    vertices_ = take("vertex count");
    faces_ = take("face count");
    // The edge count is optional and unused; if present on the counts line it must be a number.
    if (next < words_.size()) (void)count_token(words_[next++], "an edge count");
    if (next < words_.size()) fail(Kind::kParse, "'" + shown_token(words_[next]) + "' after the counts");
    if (vertices_ < 0 || faces_ < 0) fail(Kind::kParse, "negative vertex or face count in the header");
    if (vertices_ > std::numeric_limits<int32_t>::max() || faces_ > std::numeric_limits<int32_t>::max()) {
      fail(Kind::kParse, "header declares more than 2^31 vertices or faces");
    }
  }

  [[noreturn]] void truncated_ascii(int64_t vertices_read, int64_t faces_read) const {
    std::string got = faces_read < 0 ? std::to_string(vertices_read) + " vertices"
                                     : std::to_string(faces_read) + " faces";
    throw IoError(Kind::kParse, path_,
                  "truncated: header declares " + std::to_string(vertices_) + " vertices and " +
                      std::to_string(faces_) + " faces, file ends after " + got);
  }

  void reserve(size_t bytes_left, size_t min_vertex_bytes, size_t min_face_bytes) {
    // No more than the rest of the file could hold: a huge count in a small file reserves nothing large.
    const size_t nv = std::min(static_cast<size_t>(vertices_), bytes_left / min_vertex_bytes + 1);
    const size_t nf = std::min(static_cast<size_t>(faces_), bytes_left / min_face_bytes + 1);
    out_.positions.reserve(3 * nv);
    out_.corners.reserve(3 * nf);
    out_.polygon_start.reserve(nf + 1);
  }

  void read_ascii() {
    reserve(static_cast<size_t>(end_ - p_), 6, 8);
    const size_t dims = homogeneous_ ? 4 : 3;
    for (int64_t v = 0; v < vertices_; ++v) {
      if (!next_line()) truncated_ascii(v, -1);
      if (words_.size() < dims) {
        fail(Kind::kParse, "vertex has " + std::to_string(words_.size()) + " coordinates, " +
                               std::to_string(dims) + " needed");
      }
      double x[4] = {0, 0, 0, 1};
      for (size_t k = 0; k < words_.size(); ++k) {
        double value = 0;
        const auto r = parse_token(words_[k], value);
        if (r.ec == std::errc::result_out_of_range && k < dims) {
          fail(Kind::kBadCoordinates, "vertex coordinate '" + shown_token(words_[k]) + "' is out of the range of a double");
        }
        if (r.ec != std::errc() && r.ec != std::errc::result_out_of_range) {
          fail(Kind::kParse, "'" + shown_token(words_[k]) + "' is not a number");
        }
        if (k < dims) {
          if (!std::isfinite(value)) fail(Kind::kBadCoordinates, "vertex has a NaN or infinite coordinate");
          x[k] = value;
        }
      }
      if (words_.size() > dims && !extras_counted_) {
        out_.not_carried["OFF vertex normals, colours or texture coordinates"] = static_cast<size_t>(vertices_);
        extras_counted_ = true;
      }
      add_vertex(x);
    }
    for (int64_t f = 0; f < faces_; ++f) {
      if (!next_line()) truncated_ascii(vertices_, f);
      const int64_t n = count_token(words_[0], "a corner count");
      if (n < 3) fail(Kind::kParse, "a face of " + std::to_string(n) + " corners (3 or more needed)");
      if (static_cast<uint64_t>(n) >= words_.size()) {
        fail(Kind::kParse, "face lists " + std::to_string(words_.size() - 1) + " of its " + std::to_string(n) +
                               " corners (truncated?)");
      }
      begin_face();
      for (int64_t k = 1; k <= n; ++k) {
        int64_t index = 0;
        const auto r = parse_token(words_[static_cast<size_t>(k)], index);
        if (r.ec == std::errc::invalid_argument) {
          fail(Kind::kParse, "'" + shown_token(words_[static_cast<size_t>(k)]) + "' is not a vertex index");
        }
        if (r.ec != std::errc() || index < 0 || index >= vertices_) {
          fail(Kind::kBadIndex, "face uses vertex index " + shown_token(words_[static_cast<size_t>(k)]) +
                                    " but the file has " + std::to_string(vertices_) + " vertices");
        }
        add_corner(static_cast<int32_t>(index));
      }
      // A colour (an index into a colour map, or 3 or 4 components) may follow; it must be numbers.
      for (size_t k = static_cast<size_t>(n) + 1; k < words_.size(); ++k) {
        double value = 0;
        const auto r = parse_token(words_[k], value);
        if (r.ec != std::errc() && r.ec != std::errc::result_out_of_range) {
          fail(Kind::kParse, "'" + shown_token(words_[k]) + "' is not a number");
        }
      }
      if (words_.size() > static_cast<size_t>(n) + 1) ++out_.not_carried["OFF face colours"];
      end_face();
    }
  }

  void read_binary() {
    // The binary data starts right after the header line's '\n'.
    if (line_end_ >= end_) fail(Kind::kParse, "truncated binary OFF: nothing after the header line");
    const char* const base = file_.data();
    const size_t size = file_.size();
    size_t pos = static_cast<size_t>(line_end_ - base) + 1;
    if (size - pos < 12) fail_at(Kind::kParse, pos, "truncated binary OFF: no vertex, face and edge counts");
    // Little-endian (OpenMesh) unless only the big-endian reading of the counts fits in the file (Geomview).
    auto plausible = [&](bool big) {
      const int64_t nv = read_i32(pos, big), nf = read_i32(pos + 4, big);
      return nv >= 0 && nf >= 0 && static_cast<uint64_t>(nv) * 12 + static_cast<uint64_t>(nf) * 16 <= size - pos - 12;
    };
    big_endian_ = !plausible(false) && plausible(true);
    vertices_ = read_i32(pos, big_endian_);
    faces_ = read_i32(pos + 4, big_endian_);
    if (vertices_ < 0 || faces_ < 0) fail_at(Kind::kParse, pos, "negative vertex or face count in the binary OFF header");
    pos += 12;
    if (static_cast<uint64_t>(vertices_) * 12 > size - pos) {
      fail_at(Kind::kParse, pos,
              "truncated binary OFF: header declares " + std::to_string(vertices_) + " vertices (" +
                  std::to_string(vertices_ * 12) + " bytes), " + std::to_string(size - pos) + " bytes follow");
    }
    reserve(size - pos, 12, 16);
    for (int64_t v = 0; v < vertices_; ++v) {
      double x[4] = {0, 0, 0, 1};
      for (int k = 0; k < 3; ++k) {
        x[k] = read_f32(pos, big_endian_);
        if (!std::isfinite(x[k])) {
          fail_at(Kind::kBadCoordinates, pos, "vertex " + std::to_string(v) + " has a NaN or infinite coordinate");
        }
        pos += 4;
      }
      add_vertex(x);
    }
    for (int64_t f = 0; f < faces_; ++f) {
      if (size - pos < 4) {
        fail_at(Kind::kParse, pos,
                "truncated binary OFF: header declares " + std::to_string(faces_) + " faces, file ends after " +
                    std::to_string(f));
      }
      const int64_t n = read_i32(pos, big_endian_);
      if (n < 3 || static_cast<uint64_t>(n) * 4 > size - pos - 4) {
        fail_at(Kind::kParse, pos,
                "binary OFF face " + std::to_string(f) + " declares " + std::to_string(n) + " corners (3 to " +
                    std::to_string((size - pos - 4) / 4) + ", the indices left in the file, allowed)");
      }
      pos += 4;
      begin_face();
      for (int64_t k = 0; k < n; ++k, pos += 4) {
        const int64_t index = read_i32(pos, big_endian_);
        if (index < 0 || index >= vertices_) {
          fail_at(Kind::kBadIndex, pos,
                  "face " + std::to_string(f) + " uses vertex index " + std::to_string(index) +
                      " but the file has " + std::to_string(vertices_) + " vertices");
        }
        add_corner(static_cast<int32_t>(index));
      }
      end_face();
      if (big_endian_) {
        // Geomview: a colour count (0 to 4), then that many float32 components.
        if (size - pos < 4) fail_at(Kind::kParse, pos, "truncated binary OFF: face " + std::to_string(f) + " has no colour count");
        const int64_t colours = read_i32(pos, true);
        pos += 4;
        if (colours < 0 || colours > 4 || static_cast<uint64_t>(colours) * 4 > size - pos) {
          fail_at(Kind::kParse, pos - 4, "binary OFF face " + std::to_string(f) + " declares " + std::to_string(colours) +
                                           " colour components (0 to 4 allowed)");
        }
        if (colours > 0) ++out_.not_carried["OFF face colours"];
        pos += static_cast<size_t>(colours) * 4;
      }
    }
  }

  int64_t read_i32(size_t pos, bool big) const {
    uint32_t u;
    std::memcpy(&u, file_.data() + pos, 4);
    if (big == host_little_endian()) u = swap(u);
    return static_cast<int32_t>(u);
  }
  double read_f32(size_t pos, bool big) const {
    uint32_t u;
    std::memcpy(&u, file_.data() + pos, 4);
    if (big == host_little_endian()) u = swap(u);
    float x;
    std::memcpy(&x, &u, 4);
    return x;
  }
  static uint32_t swap(uint32_t u) {
    return (u >> 24) | ((u >> 8) & 0xff00u) | ((u << 8) & 0xff0000u) | (u << 24);
  }

  void add_vertex(const double* x) {
    if (homogeneous_) {
      if (x[3] == 0) fail(Kind::kBadCoordinates, "vertex has homogeneous coordinate w = 0 (a point at infinity)");
      for (int k = 0; k < 3; ++k) {
        const double y = x[k] / x[3];
        if (!std::isfinite(y)) fail(Kind::kBadCoordinates, "vertex x/w, y/w or z/w is not finite");
        out_.positions.push_back(y);
      }
      return;
    }
    out_.positions.insert(out_.positions.end(), {x[0], x[1], x[2]});
  }

  void begin_face() {
    face_start_ = out_.corners.size();
    ++out_.faces_read;
  }
  void add_corner(int32_t c) { add_polygon_corner(out_, face_start_, c); }
  void end_face() { end_polygon(out_, face_start_, path_); }

  const std::string& path_;
  const FileBytes file_;
  const char* p_ = nullptr;
  const char* end_ = nullptr;
  const char* line_end_ = nullptr;
  int64_t line_no_ = 0;
  std::vector<std::string_view> words_;
  bool binary_ = false, big_endian_ = false, homogeneous_ = false, n_dimensional_ = false, extras_counted_ = false;
  int64_t vertices_ = 0, faces_ = 0;
  size_t face_start_ = 0;
  RawPolygons out_;
};

}  // namespace

RawPolygons read_off(const std::string& path) { return OffParser(path).run(); }

}  // namespace basin::detail
