// PNG files through libpng's simplified API (png_image), which reports errors in the struct rather than by
// longjmp, so no C++ object is ever skipped over.
#include <png.h>

#include <cstdio>
#include <cstring>
#include <fstream>
#include <iterator>
#include <filesystem>
#include <random>

#include "basin/error.hpp"
#include "basin/render.hpp"

namespace basin {

namespace fs = std::filesystem;

void write_png(const std::string& path, const Image& image) {
  if (image.width < 1 || image.height < 1 ||
      image.rgb.size() != 3 * static_cast<size_t>(image.width) * image.height) {
    throw IoError(IoError::Kind::kWrite, path, "cannot write an empty or inconsistent image");
  }
  // A hidden temporary beside the target, renamed over it: readers never see half a file.
  std::random_device rd;
  char tag[32];
  std::snprintf(tag, sizeof tag, ".tmp%08x", static_cast<unsigned>(rd()));
  const fs::path p(path);
  const std::string tmp = (p.parent_path() / ("." + p.stem().string() + tag + ".png")).string();
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = PNG_FORMAT_RGB;
  const int ok = png_image_write_to_file(&png, tmp.c_str(), 0, image.rgb.data(), 3 * image.width, nullptr);
  std::error_code ec;
  if (!ok) {
    const std::string why = png.message;
    png_image_free(&png);
    fs::remove(tmp, ec);
    throw IoError(IoError::Kind::kWrite, path, "cannot write PNG (" + why + ")");
  }
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw IoError(IoError::Kind::kWrite, path, "cannot be written (rename failed)");
  }
}

Image read_png(const std::string& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) throw IoError(IoError::Kind::kNotFound, path, "no such file");
  std::ifstream in(path, std::ios::binary);
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.size() < 8 || std::memcmp(bytes.data(), "\x89PNG", 4) != 0) {
    throw IoError(IoError::Kind::kParse, path, "not a readable PNG (no PNG signature)");
  }
  return decode_image(bytes, path);
}

}  // namespace basin
