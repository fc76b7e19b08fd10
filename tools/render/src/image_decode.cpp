// Texture images from their encoded bytes: PNG through libpng's simplified API, JPEG through libjpeg (both
// Debian packages), as 8-bit RGB.
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <jpeglib.h>
#include <png.h>

#include "basin/error.hpp"
#include "basin/render.hpp"

namespace basin {

namespace {

Image decode_png(const std::vector<unsigned char>& bytes, const std::string& what) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size())) {
    const std::string why = png.message;
    png_image_free(&png);
    throw IoError(IoError::Kind::kParse, what, "not a readable PNG (" + why + ")");
  }
  png.format = PNG_FORMAT_RGB;
  Image img;
  img.width = static_cast<int>(png.width);
  img.height = static_cast<int>(png.height);
  img.rgb.resize(PNG_IMAGE_SIZE(png));
  if (!png_image_finish_read(&png, nullptr, img.rgb.data(), 0, nullptr)) {
    const std::string why = png.message;
    png_image_free(&png);
    throw IoError(IoError::Kind::kParse, what, "broken PNG (" + why + ")");
  }
  return img;
}

// libjpeg reports errors through a callback that must not return: it jumps back here with the message.
struct JpegError {
  jpeg_error_mgr mgr;
  std::jmp_buf jump;
  char message[JMSG_LENGTH_MAX];
};

void on_jpeg_error(j_common_ptr c) {
  JpegError* e = reinterpret_cast<JpegError*>(c->err);
  (*c->err->format_message)(c, e->message);
  std::longjmp(e->jump, 1);
}

void ignore_jpeg_message(j_common_ptr) {}

// Kept apart from anything with a destructor: longjmp may leave this frame.
bool decode_jpeg_into(const std::vector<unsigned char>& bytes, Image& img, char* message) {
  jpeg_decompress_struct d;
  JpegError err;
  d.err = jpeg_std_error(&err.mgr);
  err.mgr.error_exit = on_jpeg_error;
  err.mgr.output_message = ignore_jpeg_message;
  if (setjmp(err.jump)) {
    std::memcpy(message, err.message, JMSG_LENGTH_MAX);
    jpeg_destroy_decompress(&d);
    return false;
  }
  jpeg_create_decompress(&d);
  jpeg_mem_src(&d, bytes.data(), static_cast<unsigned long>(bytes.size()));
  jpeg_read_header(&d, TRUE);
  d.out_color_space = JCS_RGB;
  jpeg_start_decompress(&d);
  if (d.output_components != 3 || d.output_width > 16384 || d.output_height > 16384) {
    std::snprintf(message, JMSG_LENGTH_MAX, "%s", "not an RGB image of at most 16384 pixels a side");
    jpeg_destroy_decompress(&d);
    return false;
  }
  img.width = static_cast<int>(d.output_width);
  img.height = static_cast<int>(d.output_height);
  img.rgb.resize(3 * static_cast<size_t>(img.width) * static_cast<size_t>(img.height));
  while (d.output_scanline < d.output_height) {
    JSAMPROW row = img.rgb.data() + 3 * static_cast<size_t>(d.output_scanline) * static_cast<size_t>(img.width);
    jpeg_read_scanlines(&d, &row, 1);
  }
  jpeg_finish_decompress(&d);
  jpeg_destroy_decompress(&d);
  return true;
}

}  // namespace

Image decode_image(const std::vector<unsigned char>& bytes, const std::string& what) {
  if (bytes.size() >= 8 && std::memcmp(bytes.data(), "\x89PNG", 4) == 0) return decode_png(bytes, what);
  if (bytes.size() >= 3 && bytes[0] == 0xFF && bytes[1] == 0xD8 && bytes[2] == 0xFF) {
    Image img;
    char message[JMSG_LENGTH_MAX] = {0};
    if (!decode_jpeg_into(bytes, img, message)) {
      throw IoError(IoError::Kind::kParse, what, std::string("not a readable JPEG (") + message + ")");
    }
    return img;
  }
  throw IoError(IoError::Kind::kParse, what, "neither PNG nor JPEG (the texture formats basin reads)");
}

FaceTextures face_textures(const LoadedMesh& in, const std::vector<int32_t>& face_materials) {
  FaceTextures out;
  const std::vector<EncodedImage> encoded = base_color_textures(in);
  out.textures.resize(encoded.size());
  for (size_t m = 0; m < encoded.size(); ++m) {
    if (encoded[m].bytes.empty()) continue;
    try {
      out.textures[m] = decode_image(encoded[m].bytes, encoded[m].source);
    } catch (const IoError& e) {
      out.warnings.push_back(std::string(e.what()) + " (drawn untextured)");
    }
  }
  out.face_texture.assign(face_materials.size(), -1);
  for (size_t f = 0; f < face_materials.size(); ++f) {
    const int32_t m = face_materials[f];
    if (m >= 0 && static_cast<size_t>(m) < out.textures.size() && out.textures[m].width > 0) out.face_texture[f] = m;
  }
  return out;
}

}  // namespace basin
