#pragma once
// Shared by the fuzz targets: a per-process scratch file in memory (/dev/shm when it exists) that each input
// is written to, since the loaders read files by path and pick the format by extension.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

namespace basin::fuzz {

/// A scratch path ending in `.ext`, unique to this process (libFuzzer's -jobs/-fork run several), removed
/// at exit.
inline const std::string& scratch_path(const char* ext) {
  static const std::string path = [ext] {
    std::error_code ec;
    const std::filesystem::path dir =
        std::filesystem::is_directory("/dev/shm", ec) ? "/dev/shm" : std::filesystem::temp_directory_path();
    return (dir / ("basin-fuzz-" + std::to_string(::getpid()) + "." + ext)).string();
  }();
  static const bool registered = [] {
    std::atexit([] { std::remove(path.c_str()); });
    return true;
  }();
  (void)registered;
  return path;
}

/// Writes the input to the scratch file; false if that failed (then the input is skipped, not a finding).
inline bool write_scratch(const std::string& path, const uint8_t* data, size_t size) {
  FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) return false;
  const bool ok = std::fwrite(data, 1, size, f) == size;
  return std::fclose(f) == 0 && ok;
}

/// A broken invariant: abort so libFuzzer records the input as a crash.
[[noreturn]] inline void invariant_failed(const char* what) {
  std::fprintf(stderr, "fuzz invariant failed: %s\n", what);
  std::abort();
}

}  // namespace basin::fuzz
