#include "io_structure.hpp"

#include <algorithm>
#include <charconv>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <string_view>
#include <vector>

#include "basin/error.hpp"

namespace basin::detail {

namespace {

using Kind = IoError::Kind;

[[noreturn]] void fail(const std::string& path, const std::string& problem) {
  throw IoError(Kind::kParse, path, problem);
}

std::string read_all(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return std::move(s).str();
}

// ---- OFF -------------------------------------------------------------------------------------------------

int32_t read_i32(const std::string& bytes, size_t pos) {
  int32_t v;
  std::memcpy(&v, bytes.data() + pos, 4);
  return v;
}

// A whole token is a number (an integer if asked); a leading '+' is allowed, as C++ streams allow it.
bool is_number(std::string_view tok, bool integer) {
  if (!tok.empty() && tok[0] == '+') tok.remove_prefix(1);
  if (tok.empty()) return false;
  const char* end = tok.data() + tok.size();
  if (integer) {
    long long v;
    return std::from_chars(tok.data(), end, v).ptr == end;
  }
  double v;
  return std::from_chars(tok.data(), end, v).ptr == end;
}

// ASCII OFF after the magic word: the counts, then every token of the vertex and face lines must be a number
// (face sizes and indices integers, a face of 3 corners or more). OpenMesh's reader loops on a token it cannot
// parse. Truncation, missing coordinates and NaN are left to scan_off in io.cpp, which reports them with their
// own messages.
void check_ascii_off_tokens(const std::string& path, const std::string& bytes, size_t pos) {
  const std::string_view all(bytes);
  size_t line_no = static_cast<size_t>(std::count(bytes.begin(), bytes.begin() + static_cast<long>(pos), '\n')) + 1;
  bool first = true;
  std::vector<std::string_view> w;
  // The tokens of the next line holding any, comments stripped (the first call reads the rest of the magic
  // word's line); false at the end of the file.
  auto next_line = [&]() {
    while (pos < all.size()) {
      if (!first) {
        ++pos;  // past the '\n'
        ++line_no;
      }
      first = false;
      size_t end = all.find('\n', pos);
      if (end == std::string_view::npos) end = all.size();
      std::string_view line = all.substr(pos, end - pos);
      pos = end;
      line = line.substr(0, line.find('#'));
      w.clear();
      size_t k = 0;
      while (k < line.size()) {
        while (k < line.size() && std::isspace(static_cast<unsigned char>(line[k]))) ++k;
        const size_t b = k;
        while (k < line.size() && !std::isspace(static_cast<unsigned char>(line[k]))) ++k;
        if (k > b) w.push_back(line.substr(b, k - b));
      }
      if (!w.empty()) return true;
    }
    return false;
  };
  auto bad = [&](std::string_view tok, const char* what) {
    fail(path, "line " + std::to_string(line_no) + ": '" + std::string(tok.substr(0, 40)) + "' is not " + what);
  };
  if (!next_line()) return;
  for (std::string_view t : w) {
    if (!is_number(t, true)) bad(t, "a count");
  }
  long long nv = 0, nf = 0;
  std::from_chars(w[0].data() + (w[0][0] == '+'), w[0].data() + w[0].size(), nv);
  if (w.size() > 1) std::from_chars(w[1].data() + (w[1][0] == '+'), w[1].data() + w[1].size(), nf);
  for (long long v = 0; v < nv; ++v) {
    if (!next_line()) return;
    for (std::string_view t : w) {
      if (!is_number(t, false)) bad(t, "a number");
    }
  }
  for (long long f = 0; f < nf; ++f) {
    if (!next_line()) return;
    if (!is_number(w[0], true)) bad(w[0], "a corner count");
    long long n = 0;
    std::from_chars(w[0].data() + (w[0][0] == '+'), w[0].data() + w[0].size(), n);
    // A face of fewer than 3 corners is no polygon; followed by more values (found: "0 0 1") it made OpenMesh's
    // reader loop.
    if (n < 3) {
      fail(path, "line " + std::to_string(line_no) + ": a face of " + std::to_string(n) +
                     " corners (3 or more needed)");
    }
    for (size_t k = 1; k < w.size(); ++k) {
      const bool index = static_cast<long long>(k) <= n;
      if (!is_number(w[k], index)) bad(w[k], index ? "a vertex index" : "a number");
    }
  }
}

}  // namespace

void check_off(const std::string& path) {
  const std::string bytes = read_all(path);
  // The header: blank and comment lines may come first, then the magic word, then BINARY or the counts.
  size_t pos = 0, line_end = 0;
  std::string first;
  while (pos < bytes.size()) {
    line_end = std::min(bytes.find('\n', pos), bytes.size());
    first = bytes.substr(pos, line_end - pos);
    const size_t hash = first.find('#');
    const std::string data = first.substr(0, hash);
    if (data.find_first_not_of(" \t\r") != std::string::npos) break;
    pos = line_end + 1;
  }
  std::istringstream hs(first);
  std::string magic, second;
  hs >> magic >> second;
  // [ST][C][N][4][n]OFF, the format's prefixes: texture coordinates, colours, normals, homogeneous or n-D.
  size_t k = 0;
  if (magic.compare(0, 2, "ST") == 0) k = 2;
  if (k < magic.size() && magic[k] == 'C') ++k;
  if (k < magic.size() && magic[k] == 'N') ++k;
  if (magic.compare(k, std::string::npos, "OFF") != 0) {
    if (magic.find("OFF") != std::string::npos) {
      fail(path, "OFF variant '" + magic.substr(0, 16) + "' is not supported (OFF with ST, C, N prefixes only)");
    }
    fail(path, "not an OFF file (no OFF magic word)");
  }
  if (second != "BINARY" && first.find("BINARY") != std::string::npos) {
    fail(path, "OFF header line names BINARY, but not right after the magic word");
  }
  if (second != "BINARY") {
    // ASCII OFF is text: a control character means a damaged or binary file, which OpenMesh's reader does not
    // detect (it loops on it).
    for (size_t i = 0; i < bytes.size(); ++i) {
      const unsigned char c = static_cast<unsigned char>(bytes[i]);
      if ((c < 0x20 && c != '\t' && c != '\n' && c != '\r' && c != '\f' && c != '\v') || c == 0x7f) {
        fail(path, "ASCII OFF holds a control character (byte " + std::to_string(c) + " at offset " +
                       std::to_string(i) + "): damaged, or binary without BINARY in its header");
      }
    }
    check_ascii_off_tokens(path, bytes, pos + first.find(magic) + magic.size());
    return;
  }
  if (magic != "OFF") {
    fail(path, "binary OFF variant '" + magic.substr(0, 16) +
                   "' is not supported (only plain 'OFF BINARY': no normals, colours or texture coordinates)");
  }
  if (line_end >= bytes.size()) fail(path, "truncated binary OFF: nothing after the header line");
  pos = line_end + 1;
  const size_t size = bytes.size();
  if (size - pos < 12) fail(path, "truncated binary OFF: no vertex, face and edge counts");
  if (!host_little_endian()) return;  // counts would need swapping; OpenMesh's reader decides
  const int64_t nv = read_i32(bytes, pos), nf = read_i32(bytes, pos + 4);
  pos += 12;
  if (nv < 0 || nf < 0) fail(path, "negative vertex or face count in the binary OFF header");
  if (static_cast<uint64_t>(nv) * 12 > size - pos) {
    fail(path, "truncated binary OFF: header declares " + std::to_string(nv) + " vertices (" +
                   std::to_string(nv * 12) + " bytes), " + std::to_string(size - pos) + " bytes follow");
  }
  pos += static_cast<size_t>(nv) * 12;
  for (int64_t f = 0; f < nf; ++f) {
    if (size - pos < 4) {
      fail(path, "truncated binary OFF: header declares " + std::to_string(nf) + " faces, file ends after " +
                     std::to_string(f));
    }
    const int64_t n = read_i32(bytes, pos);
    pos += 4;
    if (n < 0 || static_cast<uint64_t>(n) * 4 > size - pos) {
      fail(path, "binary OFF face " + std::to_string(f) + " declares " + std::to_string(n) +
                     " corners, more than the " + std::to_string((size - pos) / 4) + " indices left in the file");
    }
    pos += static_cast<size_t>(n) * 4;
  }
}

// ---- PLY -------------------------------------------------------------------------------------------------

namespace {

struct PlyProperty {
  int size = 0;        // bytes of a scalar, or of a list's items
  int count_size = 0;  // > 0 for a list: bytes of its count
  bool count_signed = false;
  bool is_float = false;
};

struct PlyElement {
  std::string name;
  int64_t count = 0;
  std::vector<PlyProperty> properties;
};

// Bytes of a PLY scalar type (both naming schemes), 0 if unknown; `is_float` and `is_signed` describe it.
int ply_type_size(const std::string& t, bool& is_float, bool& is_signed) {
  struct T {
    const char* name;
    int size;
    bool is_float, is_signed;
  };
  static const T kTypes[] = {{"char", 1, false, true},    {"int8", 1, false, true},    {"uchar", 1, false, false},
                             {"uint8", 1, false, false},  {"short", 2, false, true},   {"int16", 2, false, true},
                             {"ushort", 2, false, false}, {"uint16", 2, false, false}, {"int", 4, false, true},
                             {"int32", 4, false, true},   {"uint", 4, false, false},   {"uint32", 4, false, false},
                             {"float", 4, true, true},    {"float32", 4, true, true},  {"double", 8, true, true},
                             {"float64", 8, true, true}};
  for (const T& x : kTypes) {
    if (t == x.name) {
      is_float = x.is_float;
      is_signed = x.is_signed;
      return x.size;
    }
  }
  return 0;
}

enum class PlyFormat { kAscii, kLittle, kBig };

// A list count in binary, of `size` bytes in the file's byte order.
int64_t read_count(const std::string& bytes, size_t pos, int size, bool is_signed, bool swap) {
  unsigned char b[4] = {0, 0, 0, 0};
  std::memcpy(b, bytes.data() + pos, static_cast<size_t>(size));
  if (swap) std::reverse(b, b + size);
  switch (size) {
    case 1: return is_signed ? static_cast<int64_t>(static_cast<int8_t>(b[0])) : b[0];
    case 2: {
      uint16_t u;
      std::memcpy(&u, b, 2);
      return is_signed ? static_cast<int64_t>(static_cast<int16_t>(u)) : u;
    }
    default: {
      uint32_t u;
      std::memcpy(&u, b, 4);
      return is_signed ? static_cast<int64_t>(static_cast<int32_t>(u)) : u;
    }
  }
}

}  // namespace

void check_ply(const std::string& path) {
  const std::string bytes = read_all(path);
  const size_t size = bytes.size();
  size_t pos = 0;
  int line_no = 0;
  bool have_format = false, ended = false;
  PlyFormat format = PlyFormat::kAscii;
  std::vector<PlyElement> elements;
  while (pos < size && !ended) {
    size_t end = bytes.find('\n', pos);
    if (end == std::string::npos) end = size;
    std::string line = bytes.substr(pos, end - pos);
    pos = end < size ? end + 1 : size;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    const std::string where = "PLY header line " + std::to_string(line_no);
    for (char c : line) {
      const unsigned char u = static_cast<unsigned char>(c);
      if (u < 0x20 && c != '\t') fail(path, where + " holds a control character (not a PLY header?)");
    }
    std::istringstream ls(line);
    std::vector<std::string> w;
    for (std::string x; ls >> x;) w.push_back(x);
    if (line_no == 1) {
      if (w.size() != 1 || w[0] != "ply") fail(path, "not a PLY file (the first line must be 'ply')");
      continue;
    }
    if (w.empty()) continue;
    const std::string& key = w[0];
    if (key == "comment" || key == "obj_info") continue;
    if (key == "format") {
      if (have_format || w.size() != 3) fail(path, where + ": expected one 'format TYPE VERSION' line");
      // The version is a decimal number (OpenMesh's reader loops on one it cannot parse).
      const std::string& ver = w[2];
      const size_t dot = ver.find('.');
      auto digit_or_dot = [](char c) { return std::isdigit(static_cast<unsigned char>(c)) || c == '.'; };
      const bool digits = !ver.empty() && ver[0] != '.' && ver.back() != '.' &&
                          std::all_of(ver.begin(), ver.end(), digit_or_dot) &&
                          (dot == std::string::npos || ver.find('.', dot + 1) == std::string::npos);
      if (!digits) fail(path, where + ": format version '" + ver.substr(0, 40) + "' is not a number");
      if (w[1] == "ascii") {
        format = PlyFormat::kAscii;
      } else if (w[1] == "binary_little_endian") {
        format = PlyFormat::kLittle;
      } else if (w[1] == "binary_big_endian") {
        format = PlyFormat::kBig;
      } else {
        fail(path, where + ": unknown format '" + w[1].substr(0, 40) + "'");
      }
      have_format = true;
    } else if (key == "element") {
      if (w.size() != 3) fail(path, where + ": expected 'element NAME COUNT'");
      char* stop = nullptr;
      const long long n = std::strtoll(w[2].c_str(), &stop, 10);
      if (*stop != '\0' || w[2].empty() || n < 0 || n > std::numeric_limits<int32_t>::max()) {
        fail(path, where + ": element count '" + w[2].substr(0, 40) + "' is not an integer in 0..2^31-1");
      }
      elements.push_back({w[1], n, {}});
    } else if (key == "property") {
      if (elements.empty()) fail(path, where + ": a property before any element");
      PlyProperty p;
      bool is_float = false, is_signed = false;
      if (w.size() == 5 && w[1] == "list") {
        p.count_size = ply_type_size(w[2], is_float, p.count_signed);
        if (p.count_size == 0 || is_float) fail(path, where + ": list count type '" + w[2].substr(0, 40) + "'");
        p.size = ply_type_size(w[3], p.is_float, is_signed);
        if (p.size == 0) fail(path, where + ": unknown list item type '" + w[3].substr(0, 40) + "'");
      } else if (w.size() == 3) {
        p.size = ply_type_size(w[1], p.is_float, is_signed);
        if (p.size == 0) fail(path, where + ": unknown property type '" + w[1].substr(0, 40) + "'");
      } else {
        fail(path, where + ": expected 'property TYPE NAME' or 'property list COUNT_TYPE ITEM_TYPE NAME'");
      }
      elements.back().properties.push_back(p);
    } else if (key == "end_header") {
      if (w.size() != 1) fail(path, where + ": 'end_header' followed by more words");
      ended = true;
    } else {
      fail(path, where + ": unknown keyword '" + key.substr(0, 40) + "'");
    }
  }
  if (!ended) fail(path, "PLY header has no end_header line");
  if (!have_format) fail(path, "PLY header has no format line");

  // The body, element by element.
  const bool swap = format != PlyFormat::kAscii && (format == PlyFormat::kLittle) != host_little_endian();
  for (const PlyElement& e : elements) {
    for (int64_t i = 0; i < e.count; ++i) {
      for (const PlyProperty& p : e.properties) {
        auto where = [&] { return "element '" + e.name.substr(0, 40) + "' " + std::to_string(i); };
        auto truncated = [&] {
          fail(path, "truncated PLY: the header declares " + std::to_string(e.count) + " of element '" +
                         e.name.substr(0, 40) + "', the data ends in number " + std::to_string(i));
        };
        if (format == PlyFormat::kAscii) {
          // Tokens: skip whitespace, take the next word.
          auto next_token = [&](std::string* out) {
            while (pos < size && std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
            if (pos >= size) truncated();
            const size_t b = pos;
            while (pos < size && !std::isspace(static_cast<unsigned char>(bytes[pos]))) ++pos;
            if (out) *out = bytes.substr(b, pos - b);
          };
          if (p.count_size == 0) {
            next_token(nullptr);
            continue;
          }
          std::string tok;
          next_token(&tok);
          char* stop = nullptr;
          const long long n = std::strtoll(tok.c_str(), &stop, 10);
          // Every item needs at least two bytes (a digit and a separator).
          if (*stop != '\0' || n < 0 || static_cast<uint64_t>(n) > (size - pos + 1) / 2) {
            fail(path, where() + ": list count '" + tok.substr(0, 40) + "' is not a count of the items left");
          }
          for (long long k = 0; k < n; ++k) next_token(nullptr);
          continue;
        }
        if (p.count_size == 0) {
          if (size - pos < static_cast<size_t>(p.size)) truncated();
          pos += static_cast<size_t>(p.size);
          continue;
        }
        if (size - pos < static_cast<size_t>(p.count_size)) truncated();
        const int64_t n = read_count(bytes, pos, p.count_size, p.count_signed, swap);
        pos += static_cast<size_t>(p.count_size);
        if (n < 0 || static_cast<uint64_t>(n) * static_cast<uint64_t>(p.size) > size - pos) {
          fail(path, where() + ": list count " + std::to_string(n) + " is more than the data left in the file");
        }
        pos += static_cast<size_t>(n) * static_cast<size_t>(p.size);
      }
    }
  }
}

}  // namespace basin::detail
