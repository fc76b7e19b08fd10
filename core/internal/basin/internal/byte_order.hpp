#pragma once
// Private to the libraries: byte order of the host, for the binary readers and writers (io, volume).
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

}  // namespace basin::detail
