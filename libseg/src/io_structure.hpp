#pragma once
// Private to libseg: structural checks of OFF and PLY files, run before OpenMesh's readers see them.
// Those readers trust the counts a file declares: a PLY header line they cannot parse, or a count larger than
// the file (a face of two billion corners, a million vertices in a 100-byte file), makes them loop on a
// failed stream for minutes or allocate gigabytes (found by fuzz/). These walks read every count the way the
// reader will and throw IoError(kParse) naming the file and the problem instead.
#include <cstdint>
#include <cstring>
#include <string>

namespace basin::detail {

/// Whether this machine stores multi-byte numbers least significant byte first.
inline bool host_little_endian() {
  const uint16_t one = 1;
  uint8_t b;
  std::memcpy(&b, &one, 1);
  return b == 1;
}

/// OFF: the magic word must be OFF with the format's ST, C and N prefixes (4 and n, homogeneous and n-D, are
/// refused). ASCII OFF must be text (no control characters), every value a number and every face of 3 corners
/// or more (scan_off in io.cpp then checks the counts). Binary OFF ("OFF BINARY") must be the plain variant:
/// three int32 counts, 3 float32 per vertex, then per face an int32 corner count and that many int32 indices,
/// in host byte order (as OpenMesh reads and writes it); every count must be >= 0 and fit in what is left of
/// the file.
void check_off(const std::string& path);

/// PLY: the header must consist of the lines the format defines ("ply", one "format", "comment"/"obj_info",
/// "element NAME COUNT", "property TYPE NAME", "property list COUNT_TYPE ITEM_TYPE NAME", "end_header"), with
/// known types and counts in 0..2^31-1; then the body is walked element by element, property by property
/// (ascii: whitespace-separated tokens; binary: the declared sizes and byte order), and a list whose count is
/// negative or larger than the rest of the file, or a body shorter than the header declares, is refused.
void check_ply(const std::string& path);

}  // namespace basin::detail
