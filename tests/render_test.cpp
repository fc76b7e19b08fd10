// The renderer: PNG files that decode at the asked size, a cube seen from a corner showing its three visible
// regions, framing of a mesh far from the origin, hidden lines, and `basin render` on the command line.
#include <gtest/gtest.h>
#include <png.h>

#include <cstdlib>
#include <cstring>
#include <set>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/render.hpp"
#include "basin/shapes.hpp"
#include "process_helpers.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

std::set<Rgb> colours_except(const Image& img, Rgb background) {
  std::set<Rgb> out;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y) != background) out.insert(img.at(x, y));
    }
  }
  return out;
}

struct PixelBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;
};
PixelBox foreground(const Image& img, Rgb background) {
  PixelBox b;
  for (int y = 0; y < img.height; ++y) {
    for (int x = 0; x < img.width; ++x) {
      if (img.at(x, y) == background) continue;
      b.x0 = std::min(b.x0, x), b.y0 = std::min(b.y0, y), b.x1 = std::max(b.x1, x), b.y1 = std::max(b.y1, y);
    }
  }
  return b;
}

std::vector<Rgb> patch_colours(const Shape& s) {
  const Rgb palette[6] = {{230, 40, 40},  {40, 200, 40},  {40, 40, 230},
                          {220, 220, 40}, {40, 220, 220}, {220, 40, 220}};
  std::vector<Rgb> c(s.face_patch.size());
  for (size_t f = 0; f < c.size(); ++f) c[f] = palette[s.face_patch[f]];
  return c;
}

// Written through write_png, decoded by libpng directly: the asked size, the same pixels.
TEST(Render, PngDecodesAtTheAskedSize) {
  test::TempDir dir;
  RenderOptions o;
  o.width = 123;
  o.height = 77;
  const Image img = render(make_cube().mesh, o);
  ASSERT_EQ(img.width, 123);
  ASSERT_EQ(img.height, 77);
  const std::string path = dir.file("cube.png");
  write_png(path, img);
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  ASSERT_TRUE(png_image_begin_read_from_file(&png, path.c_str())) << png.message;
  EXPECT_EQ(png.width, 123u);
  EXPECT_EQ(png.height, 77u);
  png.format = PNG_FORMAT_RGB;
  std::vector<uint8_t> pixels(PNG_IMAGE_SIZE(png));
  ASSERT_TRUE(png_image_finish_read(&png, nullptr, pixels.data(), 0, nullptr)) << png.message;
  EXPECT_EQ(pixels, img.rgb);
  EXPECT_EQ(read_png(path).rgb, img.rgb);
  // No temporary left beside it.
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.path)) files += e.is_regular_file();
  EXPECT_EQ(files, 1u);
  EXPECT_THROW(write_png(dir.file("no-such-dir/x.png"), img), IoError);
  EXPECT_THROW(read_png(dir.file("missing.png")), IoError);
  test::write_text(dir.file("bad.png"), "not a png");
  EXPECT_THROW(read_png(dir.file("bad.png")), IoError);
}

// From a corner a cube shows three sides: three region colours, exactly the colours of three sides.
TEST(Render, CubeFromACornerShowsThreeRegions) {
  const Shape cube = make_cube();
  const std::vector<Rgb> colours = patch_colours(cube);
  RenderOptions o;
  o.width = o.height = 200;
  o.shading = Shading::kUnlit;
  o.face_colours = &colours;
  const std::set<Rgb> seen = colours_except(render(cube.mesh, o), o.background);
  EXPECT_EQ(seen.size(), 3u);
  for (const Rgb& c : seen) EXPECT_NE(std::find(colours.begin(), colours.end(), c), colours.end());
  // Lit flat shading of one colour: still three (one shade per side); seen from the front, one.
  RenderOptions lit;
  lit.width = lit.height = 200;
  EXPECT_EQ(colours_except(render(cube.mesh, lit), lit.background).size(), 3u);
  lit.view = View::kFront;
  EXPECT_EQ(colours_except(render(cube.mesh, lit), lit.background).size(), 1u);
  // Smooth shading on a sphere: a gradient of many shades.
  lit.shading = Shading::kSmooth;
  EXPECT_GT(colours_except(render(make_sphere().mesh, lit), lit.background).size(), 50u);
}

// A quad facing the front view with u = x, v = 1 - z over a 2 x 2 texture: each quarter of the picture takes
// its texel's colour (v runs down the image, as glTF has it), through PNG and JPEG alike.
TEST(Render, TexturesAreSampledAtTheCornersCoordinates) {
  MeshArrays a;
  a.positions = {0, 0, 0, 1, 0, 0, 1, 0, 1, 0, 0, 1};
  a.triangles = {0, 1, 2, 0, 2, 3};
  const Mesh quad = from_arrays(a);
  CornerAttributes uv;
  uv.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  for (auto v : quad.vertices()) {
    const Vec3 p = quad.point(v);
    uv.values.push_back(static_cast<float>(p[0]));
    uv.values.push_back(static_cast<float>(1 - p[2]));
  }
  for (auto f : quad.faces()) {
    for (auto v : quad.fv_range(f)) uv.corners.push_back(v.idx());
  }
  test::TempDir d;
  Image texture(2, 2, {0, 0, 0});
  texture.set(0, 0, {255, 0, 0});    // top left: red
  texture.set(1, 0, {0, 255, 0});    // top right: green
  texture.set(0, 1, {0, 0, 255});    // bottom left: blue
  texture.set(1, 1, {255, 255, 0});  // bottom right: yellow
  write_png(d.file("t.png"), texture);
  std::ifstream file(d.file("t.png"), std::ios::binary);
  const std::vector<unsigned char> png((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
  const std::vector<Image> textures = {decode_image(png, "t.png")};
  ASSERT_EQ(textures[0].width, 2);
  const std::vector<int32_t> face_texture = {0, 0};
  RenderOptions o;
  o.width = o.height = 100;
  o.view = View::kFront;
  o.shading = Shading::kUnlit;
  o.attributes = &uv;
  o.textures = &textures;
  o.face_texture = &face_texture;
  const Image img = render(quad, o);
  EXPECT_EQ(img.at(30, 30), (Rgb{255, 0, 0}));
  EXPECT_EQ(img.at(70, 30), (Rgb{0, 255, 0}));
  EXPECT_EQ(img.at(30, 70), (Rgb{0, 0, 255}));
  EXPECT_EQ(img.at(70, 70), (Rgb{255, 255, 0}));
  // A face without a texture keeps its colour; bytes that are no image are an error naming them.
  const std::vector<int32_t> none = {-1, -1};
  o.face_texture = &none;
  EXPECT_EQ(render(quad, o).at(30, 30), o.colour);
  EXPECT_THROW(decode_image({1, 2, 3, 4}, "junk.bin"), IoError);
  EXPECT_THROW(decode_image({0xFF, 0xD8, 0xFF, 0, 0}, "broken.jpg"), IoError);
}

// A small mesh far from the origin fills the default view, centred.
TEST(Render, DefaultViewFramesAnOffCentreMesh) {
  Mesh m = make_cube().mesh;
  for (auto v : m.vertices()) m.set_point(v, m.point(v) * 0.01 + Vec3(1000, -500, 300));
  for (View view : {View::kIso, View::kFront, View::kTop}) {
    RenderOptions o;
    o.width = 300;
    o.height = 200;
    o.view = view;
    const PixelBox b = foreground(render(m, o), o.background);
    ASSERT_GE(b.x1, 0) << "nothing drawn";
    EXPECT_GE(b.y1 - b.y0 + 1, 0.85 * o.height);  // the height limits: 90% of it inside the margins
    EXPECT_NEAR(0.5 * (b.x0 + b.x1 + 1), 150, 2);
    EXPECT_NEAR(0.5 * (b.y0 + b.y1 + 1), 100, 2);
    EXPECT_GT(b.x0, 0);
    EXPECT_GT(b.y0, 0);
  }
}

// glTF's frame (y_up): up +y, front +z. A wall standing in the xy plane (a glTF asset's front face) is seen
// face-on from the front and edge-on from the top; in the z-up frame the same wall lies flat, the other way.
TEST(Render, YUpTurnsTheViewsWithTheScene) {
  MeshArrays a;
  a.positions = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  a.triangles = {0, 1, 2, 0, 2, 3};
  const Mesh wall = from_arrays(a);
  auto drawn = [&](View view, bool y_up) {
    RenderOptions o;
    o.width = o.height = 100;
    o.view = view;
    o.y_up = y_up;
    const Image img = render(wall, o);
    size_t n = 0;
    for (int y = 0; y < img.height; ++y)
      for (int x = 0; x < img.width; ++x) n += img.at(x, y) != o.background;
    return n;
  };
  EXPECT_GT(drawn(View::kFront, true), 5000u);
  EXPECT_LT(drawn(View::kTop, true), 500u);
  EXPECT_GT(drawn(View::kTop, false), 5000u);
  EXPECT_LT(drawn(View::kFront, false), 500u);
}

// Lines on the visible side show, lines on the hidden side do not; the wireframe draws edges.
TEST(Render, LinesAreDepthTested) {
  const Mesh cube = make_cube().mesh;
  RenderOptions o;
  o.width = o.height = 100;
  o.view = View::kFront;  // looks along +y: the y = -1 side is in front
  o.shading = Shading::kUnlit;
  const Rgb red{255, 0, 0}, blue{0, 0, 255};
  o.lines.push_back({{{Vec3(-0.5, -1, -0.5), Vec3(0.5, -1, 0.5)}}, red, 1});
  o.lines.push_back({{{Vec3(-0.5, 1, 0.5), Vec3(0.5, 1, -0.5)}}, blue, 1});
  const std::set<Rgb> seen = colours_except(render(cube, o), o.background);
  EXPECT_TRUE(seen.count(red));
  EXPECT_FALSE(seen.count(blue));
  RenderOptions w;
  w.width = w.height = 100;
  const Image plain = render(cube, w);
  w.wireframe = true;
  const Image wired = render(cube, w);
  size_t darker = 0;
  for (size_t i = 0; i < plain.rgb.size(); ++i) darker += wired.rgb[i] < plain.rgb[i];
  EXPECT_GT(darker, 300u);  // 16 x 16 grid lines on each of three sides
  std::vector<Rgb> wrong(3);
  w.face_colours = &wrong;
  EXPECT_THROW(render(cube, w), MeshError);
  EXPECT_THROW(render(Mesh()), MeshError);
  RenderOptions big;
  big.width = 0;
  EXPECT_THROW(render(cube, big), OptionError);
}

TEST(Render, SideBySide) {
  const Image a(10, 20, {1, 2, 3}), b(30, 5, {4, 5, 6});
  const Image s = side_by_side({a, b}, 4, {0, 0, 0});
  EXPECT_EQ(s.width, 4 + 10 + 4 + 30 + 4);
  EXPECT_EQ(s.height, 20 + 8);
  EXPECT_EQ(s.at(4, 4), (Rgb{1, 2, 3}));
  EXPECT_EQ(s.at(18, 4), (Rgb{4, 5, 6}));
  EXPECT_EQ(s.at(18, 20), (Rgb{0, 0, 0}));
}

// Captions: a capital I of the 5 x 7 font is 11 pixels (3 + 5 + 3), twice as large 44; lower case is the
// same; characters the font lacks and text off the image draw nothing.
TEST(Render, DrawText) {
  const Rgb white{255, 255, 255}, black{0, 0, 0};
  auto count = [&](const Image& img) {
    size_t n = 0;
    for (int y = 0; y < img.height; ++y) {
      for (int x = 0; x < img.width; ++x) n += img.at(x, y) == black;
    }
    return n;
  };
  Image a(40, 20, white);
  draw_text(a, 1, 1, "I", black, 1);
  EXPECT_EQ(count(a), 11u);
  Image b(40, 20, white);
  draw_text(b, 1, 1, "i", black, 2);
  EXPECT_EQ(count(b), 44u);
  Image c(40, 20, white);
  draw_text(c, 1, 1, "~ ", black, 1);
  draw_text(c, -100, 50, "SEGMENTATION", black, 3);
  EXPECT_EQ(count(c), 0u);
}

// `basin render`: each flag changes the pixels as it says. Unlit, a face shows its colour exactly: the
// default grey alone, or with --face-labels one colour per region, three sides of the cube from the iso
// corner and one from --view top; --boundaries draws black over region boundaries, --wireframe darkens the
// edges.
TEST(RenderCli, EachFlagChangesThePicture) {
  test::TempDir dir;
  const Shape cube = make_cube();
  save_mesh(cube.mesh, dir.file("cube.ply"));
  write_labels(dir.file("labels.txt"), cube.face_patch);
  const std::string in = dir.file("cube.ply"), out = dir.file("cube.png");
  const std::string labels = " --face-labels " + dir.file("labels.txt");
  auto picture = [&](const std::string& flags) {
    EXPECT_EQ(test::run_cli("render " + in + " " + out + " --quiet --size 64x48 " + flags), 0) << flags;
    return read_png(out);
  };
  const Rgb white{255, 255, 255}, black{0, 0, 0}, grey{200, 200, 200};
  const Image plain = picture("--shading unlit");
  EXPECT_EQ(plain.width, 64);
  EXPECT_EQ(plain.height, 48);
  EXPECT_EQ(colours_except(plain, white), std::set<Rgb>{grey});
  const Image regions = picture("--shading unlit" + labels);
  const std::set<Rgb> sides = colours_except(regions, white);
  EXPECT_EQ(sides.size(), 3u);
  EXPECT_EQ(sides.count(grey), 0u);
  const Image top = picture("--shading unlit --view top" + labels);
  const std::set<Rgb> top_sides = colours_except(top, white);
  EXPECT_EQ(top_sides.size(), 1u);
  for (const Rgb& c : top_sides)
    EXPECT_EQ(sides.count(c), 1u) << "the top, one of the sides seen from the iso corner";

  const Image bounded = picture("--shading unlit --boundaries" + labels);
  const Image wired = picture("--shading unlit --wireframe" + labels);
  size_t boundary_pixels = 0, other = 0, darker = 0, lighter = 0;
  for (int y = 0; y < regions.height; ++y) {
    for (int x = 0; x < regions.width; ++x) {
      const Rgb r = regions.at(x, y), b = bounded.at(x, y), w = wired.at(x, y);
      boundary_pixels += b == black;
      other += b != black && b != r;
      darker += w[0] + w[1] + w[2] < r[0] + r[1] + r[2];
      lighter += w[0] + w[1] + w[2] > r[0] + r[1] + r[2];
    }
  }
  // Three boundaries from the centre to the silhouette, each some 20 pixels long and 2 wide.
  EXPECT_GT(boundary_pixels, 60u);
  EXPECT_EQ(other, 0u) << "--boundaries changes only the pixels it paints black";
  EXPECT_GT(darker, 200u) << "16 x 16 grid lines on each of three sides";
  EXPECT_EQ(lighter, 0u);
  EXPECT_EQ(test::run_cli("render " + in + " " + out + " --boundaries"), 2)
      << "--boundaries needs --face-labels";
}

// Flat shading gives each face one shade (three for the cube's visible sides, each lit otherwise); smooth
// shading interpolates normals across a sphere's faces: far more shades than faces.
TEST(RenderCli, ShadingFlagLightsTheFaces) {
  test::TempDir dir;
  save_mesh(make_cube().mesh, dir.file("cube.ply"));
  ShapeOptions coarse;
  coarse.density = 3;
  const Mesh sphere = make_sphere(coarse).mesh;
  save_mesh(sphere, dir.file("sphere.ply"));
  const Rgb white{255, 255, 255};
  auto shades = [&](const std::string& mesh, const std::string& flags) {
    const std::string out = dir.file("out.png");
    EXPECT_EQ(test::run_cli("render " + dir.file(mesh) + " " + out + " --quiet --size 160x120 " + flags), 0)
        << flags;
    return colours_except(read_png(out), white).size();
  };
  EXPECT_EQ(shades("cube.ply", "--shading unlit"), 1u);
  EXPECT_EQ(shades("cube.ply", ""), 3u) << "flat by default";
  const size_t flat = shades("sphere.ply", "--shading flat"),
               smooth = shades("sphere.ply", "--shading smooth");
  EXPECT_LE(flat, sphere.n_faces() / 2 + 10) << "one shade per visible face";
  EXPECT_GT(smooth, 2 * flat);
}

TEST(RenderCli, RefusesBadFlagsAndInputs) {
  test::TempDir dir;
  const Shape cube = make_cube();
  save_mesh(cube.mesh, dir.file("cube.ply"));
  const std::string in = dir.file("cube.ply"), out = dir.file("cube.png");
  EXPECT_EQ(test::run_cli("render " + in + " " + out + " --size 64by48"), 2);
  EXPECT_EQ(test::run_cli("render " + in + " " + out + " --view sideways"), 2);
  EXPECT_EQ(test::run_cli("render " + in + " " + in), 2);
  EXPECT_EQ(test::run_cli("render " + in + " " + dir.file("cube.jpg")), 2);  // it writes PNG only
  EXPECT_FALSE(std::filesystem::exists(dir.file("cube.jpg")));
  write_labels(dir.file("short.txt"), {1, 2, 3});
  EXPECT_EQ(test::run_cli("render " + in + " " + out + " --face-labels " + dir.file("short.txt")), 1);
  EXPECT_EQ(test::run_cli("render " + dir.file("missing.ply") + " " + out), 1);
}

}  // namespace
}  // namespace basin
