#pragma once
// A software renderer: a z-buffer rasteriser with orthographic views, flat or smooth shading, per-face
// colours and lines drawn over the surface with hidden parts removed (wireframes, region boundaries). Images
// go to PNG through libpng. No display or GPU needed, and the same mesh and options give the same pixels.
#include <string>
#include <utility>
#include <vector>

#include "basin/io.hpp"
#include "basin/mesh.hpp"
#include "basin/metrics.hpp"

namespace basin {

/// An 8-bit RGB image, rows top to bottom.
struct Image {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;  ///< 3 bytes per pixel, row-major
  Image() = default;
  Image(int w, int h, Rgb fill);
  Rgb at(int x, int y) const {
    const uint8_t* p = &rgb[3 * (static_cast<size_t>(y) * width + x)];
    return {p[0], p[1], p[2]};
  }
  void set(int x, int y, Rgb c) {
    uint8_t* p = &rgb[3 * (static_cast<size_t>(y) * width + x)];
    p[0] = c[0], p[1] = c[1], p[2] = c[2];
  }
};

/// Where the camera looks from. The scene's up is +z (the generated shapes stand on z = 0), its front -y;
/// `kIso` looks from the front-right-top corner (+x, -y, +z), so a cube shows three sides. With
/// RenderOptions::y_up (glTF's frame: up +y, front +z) the same views turn with the scene.
enum class View { kIso, kFront, kBack, kLeft, kRight, kTop, kBottom };
/// How faces are lit: `kFlat` one shade per face; `kSmooth` normals averaged over faces meeting at less than
/// the crease angle, interpolated across the face; `kUnlit` the face colours as given (for exact colour
/// checks).
enum class Shading { kFlat, kSmooth, kUnlit };

/// View names: iso, front, back, left, right, top, bottom.
std::vector<std::string> view_names();
/// Throws OptionError naming the choices for an unknown name.
View parse_view(const std::string& name);
/// flat, smooth, unlit; throws OptionError otherwise.
Shading parse_shading(const std::string& name);

/// "WxH" (for example 800x600) with each side in 16..8192; throws OptionError otherwise.
std::pair<int, int> parse_image_size(const std::string& text);

/// Curves drawn over the surface: `width` pixels wide, hidden where the surface is in front of them.
struct LineSet {
  std::vector<Segment3> segments;
  Rgb colour{20, 20, 20};
  int width = 1;  ///< 1..16
};

struct RenderOptions {
  int width = 800, height = 600;  ///< pixels, 1..16384 each
  View view = View::kIso;
  bool y_up = false;  ///< the scene's up is +y and its front +z, as glTF has them (else up +z, front -y)
  Shading shading = Shading::kFlat;
  double crease_angle_deg = 40;  ///< smooth shading: faces meeting at more than this keep their own normals
  /// One colour per face, indexed by face handle index (size n_faces()); all faces `colour` when null.
  const std::vector<Rgb>* face_colours = nullptr;
  Rgb colour{200, 200, 200};
  Rgb background{255, 255, 255};
  bool wireframe = false;  ///< draw every mesh edge in `wire_colour`, blended by `wire_opacity` (0..1)
  Rgb wire_colour{20, 20, 20};
  double wire_opacity = 0.55;
  std::vector<LineSet> lines;  ///< drawn after the wireframe
  /// Texture mapping: where `attributes` has TEXCOORD_0 and a face's entry of `face_texture` (indexed by face
  /// handle) names one of `textures`, the face's colour at each pixel is that image's texel at the
  /// interpolated (u, v) (v down the image, as glTF has it; wrapped; nearest texel), shaded like any colour.
  const CornerAttributes* attributes = nullptr;
  const std::vector<Image>* textures = nullptr;
  const std::vector<int32_t>* face_texture = nullptr;
  /// Points the view frames (with a 5% margin); when empty, the mesh's own vertices (a tight fit). Pass the
  /// same points (say, the input's vertices) to render several meshes at the same scale and place.
  std::vector<Vec3> frame_points;
};

/// Renders the non-deleted faces of `mesh`. Throws MeshError for a mesh with no face or face_colours of the
/// wrong size, OptionError for a size or line width out of range.
Image render(const Mesh& mesh, const RenderOptions& options = {});

/// Images placed left to right (tops aligned), `gap` pixels of `background` between them and around them.
Image side_by_side(const std::vector<Image>& images, int gap = 8, Rgb background = {255, 255, 255});

/// Images placed top to bottom (left edges aligned), the rest filled with `background`.
Image stack_rows(const std::vector<Image>& images, Rgb background = {255, 255, 255});

/// Draws `text` with its top-left corner at (x, y) in a 5 x 7 bitmap font, each font pixel `scale` pixels
/// square (6 x scale pixels a character). Letters come out as capitals; characters the font lacks are left
/// blank; whatever falls outside the image is clipped.
void draw_text(Image& image, int x, int y, const std::string& text, Rgb colour, int scale = 2);

/// Writes an 8-bit RGB PNG atomically (temporary file beside `path`, then renamed). Throws IoError(kWrite).
void write_png(const std::string& path, const Image& image);
/// Reads a PNG of any colour type as 8-bit RGB (alpha dropped). Throws IoError.
Image read_png(const std::string& path);
/// Decodes a PNG or JPEG from its bytes as 8-bit RGB; `what` names it in the IoError a bad image throws.
Image decode_image(const std::vector<unsigned char>& bytes, const std::string& what);

/// The base colour textures of a loaded mesh, decoded (base_color_textures), and each face's texture (its
/// material's; -1 for none): what RenderOptions::textures and face_texture take. A texture that cannot be
/// decoded is left out (its faces untextured) and named in `warnings`.
struct FaceTextures {
  std::vector<Image> textures;
  std::vector<int32_t> face_texture;
  std::vector<std::string> warnings;
  bool any() const {
    for (const Image& t : textures) {
      if (t.width > 0) return true;
    }
    return false;
  }
};
/// `face_materials` per face of the mesh drawn (the loaded mesh's own, or those of a decimated one).
FaceTextures face_textures(const LoadedMesh& in, const std::vector<int32_t>& face_materials);

}  // namespace basin
