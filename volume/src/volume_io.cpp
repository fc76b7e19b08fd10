// Volume files: NRRD (attached .nrrd and detached .nhdr, raw and ascii encodings) and headerless raw dumps.
// Format facts from the NRRD definition (teem.sourceforge.net/nrrd/format.html).
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/volume.hpp"
#include "basin/internal/byte_order.hpp"

namespace basin {

namespace fs = std::filesystem;

namespace {

using Kind = IoError::Kind;

std::string read_bytes(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(Kind::kNotFound, path, "no such file");
  if (fs::is_directory(path, ec)) throw IoError(Kind::kUnreadable, path, "is a directory, not a file");
  // A header may name any path as its data file; a device or pipe (/dev/zero, a FIFO) would never end.
  if (!fs::is_regular_file(path, ec)) throw IoError(Kind::kUnreadable, path, "is not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw IoError(Kind::kUnreadable, path, "cannot be opened for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw IoError(Kind::kUnreadable, path, "read failed");
  return std::move(s).str();
}

using detail::host_little_endian;

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string trim(const std::string& s) {
  const size_t b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const size_t e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

template <typename T>
double decode_one(const char* p, bool swap) {
  unsigned char buf[sizeof(T)];
  std::memcpy(buf, p, sizeof(T));
  if (swap) std::reverse(buf, buf + sizeof(T));
  T x;
  std::memcpy(&x, buf, sizeof(T));
  return static_cast<double>(x);
}

// Calls f with a value of the C++ type of `t`, so each conversion loop is written once for all eight types.
template <typename F>
void with_type(ScalarType t, F&& f) {
  switch (t) {
    case ScalarType::kUInt8: f(uint8_t{}); break;
    case ScalarType::kInt8: f(int8_t{}); break;
    case ScalarType::kInt16: f(int16_t{}); break;
    case ScalarType::kUInt16: f(uint16_t{}); break;
    case ScalarType::kInt32: f(int32_t{}); break;
    case ScalarType::kUInt32: f(uint32_t{}); break;
    case ScalarType::kFloat: f(float{}); break;
    case ScalarType::kDouble: f(double{}); break;
  }
}

// Converts `count` raw samples at `p` to floats.
void decode_raw(const char* p, size_t count, ScalarType type, Endian endian, std::vector<float>& out) {
  const bool swap = (endian == Endian::kLittle) != host_little_endian();
  out.resize(count);
  with_type(type, [&](auto tag) {
    using T = decltype(tag);
    for (size_t n = 0; n < count; ++n) out[n] = static_cast<float>(decode_one<T>(p + n * sizeof(T), swap));
  });
}

template <typename T>
void encode_one(double x, bool swap, std::string& out) {
  T v;
  if constexpr (std::is_integral_v<T>) {
    const double lo = static_cast<double>(std::numeric_limits<T>::min());
    const double hi = static_cast<double>(std::numeric_limits<T>::max());
    v = static_cast<T>(std::isnan(x) ? 0.0 : std::clamp(std::round(x), lo, hi));
  } else {
    v = static_cast<T>(x);
  }
  unsigned char buf[sizeof(T)];
  std::memcpy(buf, &v, sizeof(T));
  if (swap) std::reverse(buf, buf + sizeof(T));
  out.append(reinterpret_cast<const char*>(buf), sizeof(T));
}

std::string encode_raw(const std::vector<float>& values, ScalarType type, Endian endian) {
  const bool swap = (endian == Endian::kLittle) != host_little_endian();
  std::string out;
  out.reserve(values.size() * static_cast<size_t>(scalar_size(type)));
  with_type(type, [&](auto tag) {
    for (float f : values) encode_one<decltype(tag)>(f, swap, out);
  });
  return out;
}

// The parsed header of a NRRD file, in the file's own terms.
struct NrrdHeader {
  std::map<std::string, std::string> fields;  // lower-case field name -> description
  size_t data_offset = 0;                     // where attached data begins (after the blank line)
  bool ended_by_blank_line = false;
};

NrrdHeader parse_header(const std::string& path, const std::string& bytes) {
  NrrdHeader h;
  if (bytes.size() < 8 || bytes.compare(0, 4, "NRRD") != 0 ||
      !std::isdigit(static_cast<unsigned char>(bytes[4])) ||
      !std::isdigit(static_cast<unsigned char>(bytes[7]))) {
    throw IoError(Kind::kParse, path, "not a NRRD file (it must start with the magic NRRD000X)");
  }
  if (bytes[7] < '1' || bytes[7] > '5' || bytes.compare(4, 3, "000") != 0) {
    throw IoError(Kind::kParse, path,
                  "unsupported NRRD version '" + bytes.substr(0, 8) + "' (NRRD0001-NRRD0005)");
  }
  size_t pos = bytes.find('\n');
  if (pos == std::string::npos) throw IoError(Kind::kParse, path, "header ends after the magic");
  ++pos;
  int line_no = 1;
  while (pos < bytes.size()) {
    size_t end = bytes.find('\n', pos);
    const bool last = end == std::string::npos;
    if (last) end = bytes.size();
    std::string line = bytes.substr(pos, end - pos);
    pos = last ? end : end + 1;
    ++line_no;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) {
      h.ended_by_blank_line = true;
      break;
    }
    if (line[0] == '#') continue;
    if (line.find(":=") != std::string::npos) continue;  // key/value pairs carry nothing we use
    const size_t colon = line.find(": ");
    if (colon == std::string::npos) {
      throw IoError(
          Kind::kParse, path,
          "header line " + std::to_string(line_no) + " is not 'field: value': '" + line.substr(0, 60) + "'");
    }
    std::string name = lower(trim(line.substr(0, colon)));
    if (name == "datafile") name = "data file";
    if (!h.fields.emplace(name, trim(line.substr(colon + 2))).second) {
      throw IoError(Kind::kParse, path, "header field '" + name + "' is given twice");
    }
  }
  h.data_offset = pos;
  return h;
}

const std::string* field(const NrrdHeader& h, const char* name) {
  auto it = h.fields.find(name);
  return it == h.fields.end() ? nullptr : &it->second;
}

const std::string& required(const std::string& path, const NrrdHeader& h, const char* name) {
  const std::string* v = field(h, name);
  if (!v) throw IoError(Kind::kParse, path, std::string("header has no '") + name + "' field");
  return *v;
}

std::vector<std::string> split_words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> w;
  for (std::string x; in >> x;) w.push_back(x);
  return w;
}

double parse_number(const std::string& path, const std::string& what, const std::string& s) {
  char* end = nullptr;
  const double x = std::strtod(s.c_str(), &end);
  if (end == s.c_str() || *end != '\0')
    throw IoError(Kind::kParse, path, what + ": '" + s + "' is not a number");
  return x;
}

long long parse_integer(const std::string& path, const std::string& what, const std::string& s) {
  char* end = nullptr;
  errno = 0;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (end == s.c_str() || *end != '\0' || errno == ERANGE) {
    throw IoError(Kind::kParse, path, what + ": '" + s + "' is not an integer");
  }
  return x;
}

// "(a,b,c)" vectors separated by spaces; "none" gives an empty vector.
std::vector<std::vector<double>> parse_vectors(const std::string& path, const std::string& what,
                                               const std::string& s) {
  std::vector<std::vector<double>> out;
  size_t p = 0;
  while (true) {
    p = s.find_first_not_of(" \t", p);
    if (p == std::string::npos) break;
    if (s.compare(p, 4, "none") == 0) {
      out.emplace_back();
      p += 4;
      continue;
    }
    if (s[p] != '(') throw IoError(Kind::kParse, path, what + ": expected '(' in '" + s + "'");
    const size_t close = s.find(')', p);
    if (close == std::string::npos) throw IoError(Kind::kParse, path, what + ": missing ')' in '" + s + "'");
    std::vector<double> v;
    std::string inner = s.substr(p + 1, close - p - 1);
    std::replace(inner.begin(), inner.end(), ',', ' ');
    for (const std::string& w : split_words(inner)) v.push_back(parse_number(path, what, w));
    out.push_back(std::move(v));
    p = close + 1;
  }
  return out;
}

// Samples of a grid with these dimensions, or 0 when make_volume refuses them (it then says why).
uint64_t sample_count(const std::array<int, 3>& dims) {
  uint64_t n = 1;
  for (int d : dims) {
    if (d < 2) return 0;
    n *= static_cast<uint64_t>(d);
    if (n > (uint64_t{1} << 31)) return 0;
  }
  return n;
}

size_t skip_lines(const std::string& bytes, size_t pos, long long lines) {
  for (long long n = 0; n < lines && pos < bytes.size(); ++n) {
    const size_t nl = bytes.find('\n', pos);
    pos = nl == std::string::npos ? bytes.size() : nl + 1;
  }
  return pos;
}

}  // namespace

int scalar_size(ScalarType t) {
  switch (t) {
    case ScalarType::kUInt8:
    case ScalarType::kInt8:
      return 1;
    case ScalarType::kInt16:
    case ScalarType::kUInt16:
      return 2;
    case ScalarType::kInt32:
    case ScalarType::kUInt32:
    case ScalarType::kFloat:
      return 4;
    case ScalarType::kDouble:
      return 8;
  }
  return 1;
}

const char* to_string(ScalarType t) {
  switch (t) {
    case ScalarType::kUInt8:
      return "uchar";
    case ScalarType::kInt8:
      return "char";
    case ScalarType::kInt16:
      return "short";
    case ScalarType::kUInt16:
      return "ushort";
    case ScalarType::kInt32:
      return "int";
    case ScalarType::kUInt32:
      return "uint";
    case ScalarType::kFloat:
      return "float";
    case ScalarType::kDouble:
      return "double";
  }
  return "?";
}

ScalarType parse_scalar_type(const std::string& name) {
  static const std::map<std::string, ScalarType> kNames = {{"uchar", ScalarType::kUInt8},
                                                           {"unsigned char", ScalarType::kUInt8},
                                                           {"uint8", ScalarType::kUInt8},
                                                           {"uint8_t", ScalarType::kUInt8},
                                                           {"char", ScalarType::kInt8},
                                                           {"signed char", ScalarType::kInt8},
                                                           {"int8", ScalarType::kInt8},
                                                           {"int8_t", ScalarType::kInt8},
                                                           {"short", ScalarType::kInt16},
                                                           {"short int", ScalarType::kInt16},
                                                           {"signed short", ScalarType::kInt16},
                                                           {"signed short int", ScalarType::kInt16},
                                                           {"int16", ScalarType::kInt16},
                                                           {"int16_t", ScalarType::kInt16},
                                                           {"ushort", ScalarType::kUInt16},
                                                           {"unsigned short", ScalarType::kUInt16},
                                                           {"unsigned short int", ScalarType::kUInt16},
                                                           {"uint16", ScalarType::kUInt16},
                                                           {"uint16_t", ScalarType::kUInt16},
                                                           {"int", ScalarType::kInt32},
                                                           {"signed int", ScalarType::kInt32},
                                                           {"int32", ScalarType::kInt32},
                                                           {"int32_t", ScalarType::kInt32},
                                                           {"uint", ScalarType::kUInt32},
                                                           {"unsigned int", ScalarType::kUInt32},
                                                           {"uint32", ScalarType::kUInt32},
                                                           {"uint32_t", ScalarType::kUInt32},
                                                           {"float", ScalarType::kFloat},
                                                           {"double", ScalarType::kDouble}};
  auto it = kNames.find(lower(trim(name)));
  if (it == kNames.end()) {
    throw OptionError("unsupported sample type '" + name +
                      "' (uchar, char, short, ushort, int, uint, float, double, or their NRRD aliases)");
  }
  return it->second;
}

Volume read_nrrd(const std::string& path) {
  const std::string bytes = read_bytes(path);
  const NrrdHeader h = parse_header(path, bytes);

  ScalarType type;
  try {
    type = parse_scalar_type(required(path, h, "type"));
  } catch (const OptionError& e) {
    throw IoError(Kind::kParse, path, e.what());
  }
  const std::string& dim_text = required(path, h, "dimension");
  const long long dimension = parse_integer(path, "dimension", dim_text);
  if (dimension != 3) {
    throw IoError(Kind::kParse, path, "dimension " + dim_text + ": only 3-dimensional volumes are supported");
  }
  const std::vector<std::string> sizes = split_words(required(path, h, "sizes"));
  if (sizes.size() != 3) {
    throw IoError(Kind::kParse, path,
                  "'sizes' has " + std::to_string(sizes.size()) + " values for dimension 3");
  }
  std::array<int, 3> dims{};
  for (int a = 0; a < 3; ++a) {
    const long long n = parse_integer(path, "sizes", sizes[a]);
    if (n < 2 || n > (1 << 24)) {
      throw IoError(Kind::kParse, path,
                    "'sizes' value " + sizes[a] + " out of range (2 or more samples per axis)");
    }
    dims[a] = static_cast<int>(n);
  }

  std::array<double, 3> spacing{1, 1, 1}, origin{0, 0, 0};
  const std::string* spacings = field(h, "spacings");
  const std::string* directions = field(h, "space directions");
  if (spacings && directions) {
    throw IoError(Kind::kParse, path, "header gives both 'spacings' and 'space directions'");
  }
  if (spacings) {
    const std::vector<std::string> w = split_words(*spacings);
    if (w.size() != 3) throw IoError(Kind::kParse, path, "'spacings' needs 3 values");
    for (int a = 0; a < 3; ++a) {
      const double s = lower(w[a]) == "nan" ? 1.0 : parse_number(path, "spacings", w[a]);
      if (!(s > 0) || !std::isfinite(s)) throw IoError(Kind::kParse, path, "'spacings' must be > 0");
      spacing[a] = s;
    }
  }
  if (directions) {
    const auto v = parse_vectors(path, "space directions", *directions);
    if (v.size() != 3) throw IoError(Kind::kParse, path, "'space directions' needs 3 vectors");
    for (int a = 0; a < 3; ++a) {
      double len2 = 0;
      for (double x : v[a]) len2 += x * x;
      if (v[a].empty() || !(len2 > 0) || !std::isfinite(len2)) {
        throw IoError(Kind::kParse, path,
                      "'space directions' vector " + std::to_string(a + 1) + " has no length");
      }
      spacing[a] = std::sqrt(len2);
    }
  }
  if (const std::string* o = field(h, "space origin")) {
    const auto v = parse_vectors(path, "space origin", *o);
    if (v.size() != 1 || v[0].size() != 3)
      throw IoError(Kind::kParse, path, "'space origin' needs one (x,y,z)");
    for (int a = 0; a < 3; ++a) origin[a] = v[0][a];
  }

  const std::string encoding = lower(required(path, h, "encoding"));
  const bool ascii = encoding == "ascii" || encoding == "text" || encoding == "txt";
  if (!ascii && encoding != "raw") {
    throw IoError(Kind::kParse, path, "encoding '" + encoding + "' is not supported (raw, ascii)");
  }
  Endian endian = host_little_endian() ? Endian::kLittle : Endian::kBig;
  if (const std::string* e = field(h, "endian")) {
    const std::string el = lower(*e);
    if (el == "little") {
      endian = Endian::kLittle;
    } else if (el == "big") {
      endian = Endian::kBig;
    } else {
      throw IoError(Kind::kParse, path, "endian '" + *e + "' is neither little nor big");
    }
  } else if (!ascii && scalar_size(type) > 1) {
    throw IoError(Kind::kParse, path,
                  "header has no 'endian' field, needed for raw " + std::string(to_string(type)) + " data");
  }
  const long long line_skip =
      field(h, "line skip") ? parse_integer(path, "line skip", *field(h, "line skip")) : 0;
  const long long byte_skip =
      field(h, "byte skip") ? parse_integer(path, "byte skip", *field(h, "byte skip")) : 0;
  if (line_skip < 0) throw IoError(Kind::kParse, path, "'line skip' must be >= 0");
  if (byte_skip < -1) throw IoError(Kind::kParse, path, "'byte skip' must be >= 0, or -1");
  if (byte_skip == -1 && ascii) throw IoError(Kind::kParse, path, "'byte skip: -1' needs raw encoding");

  // The data: after the header's blank line, or in the file "data file" names (relative to the header).
  std::string data_path = path;
  std::string detached;
  const std::string* data_file = field(h, "data file");
  if (data_file) {
    const std::vector<std::string> w = split_words(*data_file);
    if (w.size() != 1 || w[0] == "LIST") {
      throw IoError(Kind::kParse, path,
                    "'data file: " + *data_file + "': only a single data file is supported");
    }
    fs::path p(w[0]);
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    data_path = p.string();
    detached = read_bytes(data_path);
  } else if (!h.ended_by_blank_line) {
    throw IoError(Kind::kParse, path, "header has no 'data file' and no blank line before attached data");
  }
  const std::string& data = data_file ? detached : bytes;
  size_t start = data_file ? 0 : h.data_offset;

  // The data must be there before the grid is allocated: a header may claim 2^31 samples over a few bytes.
  const uint64_t count = sample_count(dims);  // 0 when make_volume will refuse the sizes
  start = skip_lines(data, start, line_skip);
  const size_t need = static_cast<size_t>(count) * static_cast<size_t>(scalar_size(type));
  if (ascii) {
    start = std::min(data.size(), start + static_cast<size_t>(byte_skip));
  } else {
    if (byte_skip == -1) {
      if (data.size() < need)
        start = data.size() + 1;  // reported as truncated below
      else
        start = data.size() - need;
    } else {
      start += static_cast<size_t>(byte_skip);
    }
    const size_t have = start <= data.size() ? data.size() - start : 0;
    if (count > 0 && have < need) {
      throw IoError(Kind::kParse, data_path,
                    "data is truncated: " + std::to_string(have) + " bytes where sizes " + sizes[0] + " x " +
                        sizes[1] + " x " + sizes[2] + " of " + to_string(type) + " need " + std::to_string(need));
    }
  }
  // ASCII samples are parsed before the grid exists, so what they take grows with the data actually there.
  std::vector<float> parsed;
  if (ascii) {
    parsed.reserve(static_cast<size_t>(std::min<uint64_t>(count, (data.size() - start) / 2 + 1)));
    std::istringstream in(data.substr(start));
    for (size_t n = 0; n < count; ++n) {
      double x;
      if (!(in >> x)) {
        throw IoError(Kind::kParse, data_path,
                      "ascii data ends after " + std::to_string(n) + " of the " + std::to_string(count) +
                          " samples 'sizes' needs");
      }
      parsed.push_back(static_cast<float>(x));
    }
  }
  Volume v;
  try {
    v = make_volume(dims, spacing, origin);
  } catch (const OptionError& e) {
    throw IoError(Kind::kParse, path, e.what());
  }
  if (ascii) {
    v.values = std::move(parsed);
    return v;
  }
  decode_raw(data.data() + start, count, type, endian, v.values);
  return v;
}

void write_nrrd(const Volume& v, const std::string& path, const NrrdWriteOptions& o) {
  if (v.values.size() != v.size()) throw OptionError("volume holds the wrong number of samples");
  const bool detached = o.detached || lower(fs::path(path).extension().string()) == ".nhdr";
  char buf[512];
  std::string header = "NRRD0004\n# written by basin\n";
  header += std::string("type: ") + to_string(o.type) + "\n";
  header += "dimension: 3\nspace dimension: 3\n";
  std::snprintf(buf, sizeof buf, "sizes: %d %d %d\n", v.dims[0], v.dims[1], v.dims[2]);
  header += buf;
  std::snprintf(buf, sizeof buf, "space directions: (%.17g,0,0) (0,%.17g,0) (0,0,%.17g)\n", v.spacing[0],
                v.spacing[1], v.spacing[2]);
  header += buf;
  std::snprintf(buf, sizeof buf, "space origin: (%.17g,%.17g,%.17g)\n", v.origin[0], v.origin[1],
                v.origin[2]);
  header += buf;
  header += "kinds: domain domain domain\n";
  header += std::string("endian: ") + (o.endian == Endian::kLittle ? "little" : "big") + "\n";
  header += "encoding: raw\n";
  const std::string data = encode_raw(v.values, o.type, o.endian);
  if (detached) {
    const fs::path data_path = fs::path(path).replace_extension(".raw");
    header += "data file: " + data_path.filename().string() + "\n";
    write_file_atomic(data_path.string(), data);
    write_file_atomic(path, header);
  } else {
    write_file_atomic(path, header + "\n" + data);
  }
}

Volume read_raw(const std::string& path, const RawLayout& layout) {
  const uint64_t count = sample_count(layout.dims);
  if (count == 0) (void)make_volume(layout.dims, layout.spacing, layout.origin);  // throws, saying why
  // The file's size is checked before the grid is allocated, so a wrong layout cannot ask for gigabytes.
  const std::string bytes = read_bytes(path);
  const uint64_t need = count * static_cast<uint64_t>(scalar_size(layout.type));
  if (bytes.size() != layout.header_bytes + need) {
    throw IoError(Kind::kParse, path,
                  "file has " + std::to_string(bytes.size()) + " bytes, but " +
                      std::to_string(layout.dims[0]) + " x " + std::to_string(layout.dims[1]) + " x " +
                      std::to_string(layout.dims[2]) + " " + to_string(layout.type) + " samples after " +
                      std::to_string(layout.header_bytes) + " header bytes need " +
                      std::to_string(layout.header_bytes + need));
  }
  Volume v = make_volume(layout.dims, layout.spacing, layout.origin);
  decode_raw(bytes.data() + layout.header_bytes, v.size(), layout.type, layout.endian, v.values);
  return v;
}

Volume load_volume(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext == ".nrrd" || ext == ".nhdr") return read_nrrd(path);
  throw IoError(Kind::kUnknownFormat, path,
                "unknown volume format '" + ext + "' (.nrrd, .nhdr; raw data needs its dimensions and type)");
}

}  // namespace basin
