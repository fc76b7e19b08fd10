// Our PLY reader: ASCII and both binary byte orders, every scalar type, properties and elements it reads past
// (and reports), errors that name the file and the header line, body line or byte, counts larger than the file
// refused before anything is reserved; written files read back; and the same mesh as OpenMesh's reader gives
// on valid files.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <map>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "io_test_helpers.hpp"
#include "process_helpers.hpp"

namespace basin {
namespace {

using Faces = std::vector<std::array<int, 3>>;
const Faces kQuadFaces = {{0, 1, 2}, {0, 2, 3}};

LoadedMesh load_text(const test::TempDir& d, const std::string& text) { return test::load_text(d, "mesh.ply", text); }

std::string error_of(const test::TempDir& d, const std::string& text, IoError::Kind expected) {
  return test::error_of(d, "bad.ply", text, expected);
}

using test::has;

const std::string kHeader =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
    "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
const std::string kQuadBody = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";

template <typename T>
std::string bin(std::initializer_list<T> values, bool big) {
  return test::bytes_of(values, big);  // this host is little-endian (x86-64): reversed is big-endian
}

TEST(Ply, AsciiWithExtrasAndOtherElements) {
  test::TempDir d;
  EXPECT_EQ(test::faces_of(load_text(d, kHeader + kQuadBody).mesh), kQuadFaces);
  // Properties in any order and of any type, normals and colours, a face colour, an edge element, comments,
  // CRLF line ends, values split over lines as the format allows.
  const LoadedMesh m = load_text(
      d,
      "ply\r\nformat ascii 1.0\r\ncomment made by hand\r\nelement vertex 4\r\nproperty uchar red\r\n"
      "property double z\r\nproperty float nx\r\nproperty short x\r\nproperty int y\r\nelement edge 2\r\n"
      "property int vertex1\r\nproperty int vertex2\r\nelement face 1\r\nproperty list ushort uint vertex_index\r\n"
      "property uchar green\r\nend_header\r\n"
      "9 0 0 0 0\r\n9 0 0 1 0\r\n9 0 0 1 1\r\n9 0 0 0\r\n1\r\n0 1\r\n1 2\r\n4 0 1 2 3 200\r\n");
  EXPECT_EQ(test::faces_of(m.mesh), kQuadFaces);
  EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(2)), Vec3(1, 1, 0));
  EXPECT_EQ(m.report.not_carried.at("PLY vertex properties (red, nx)"), 4u);
  EXPECT_EQ(m.report.not_carried.at("PLY face properties (green)"), 1u);
  EXPECT_EQ(m.report.not_carried.at("PLY 'edge' elements"), 2u);
  // The face element may come first.
  const LoadedMesh first = load_text(
      d, "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\nelement vertex 4\n"
         "property float x\nproperty float y\nproperty float z\nend_header\n4 0 1 2 3\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n");
  EXPECT_EQ(test::faces_of(first.mesh), kQuadFaces);
}

TEST(Ply, VertexNormalsTextureCoordinatesAndColoursAreAttributes) {
  test::TempDir d;
  const LoadedMesh m = load_text(
      d,
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\nproperty float s\nproperty float t\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0 2 0 0 255 0 0\n1 0 0 0 0 1 1 0 0 255 0\n1 1 0 0 0 1 1 1 0 0 255\n0 1 0 0 0 1 0 1 255 255 255\n"
      "4 0 1 2 3\n");
  EXPECT_TRUE(m.report.not_carried.empty());
  ASSERT_NE(m.attributes.channel("NORMAL"), nullptr);
  ASSERT_NE(m.attributes.channel("TEXCOORD_0"), nullptr);
  ASSERT_NE(m.attributes.channel("COLOR_0"), nullptr);
  const CornerAttributes& a = m.attributes;
  // Vertex 2: its normal made unit, (s, t) = (1, 1) with t flipped to glTF's v = 0, blue.
  for (auto f : m.mesh.faces()) {
    int k = 0;
    for (auto v : m.mesh.fv_range(f)) {
      const float* x = a.wedge(a.corners[3 * static_cast<size_t>(f.idx()) + static_cast<size_t>(k++)]);
      if (v.idx() != 2) continue;
      EXPECT_FLOAT_EQ(x[a.channel("NORMAL")->offset + 2], 1.0f);
      EXPECT_FLOAT_EQ(x[a.channel("TEXCOORD_0")->offset], 1.0f);
      EXPECT_FLOAT_EQ(x[a.channel("TEXCOORD_0")->offset + 1], 0.0f);
      EXPECT_FLOAT_EQ(x[a.channel("COLOR_0")->offset + 2], 1.0f);
    }
  }
  // Written and read back, ASCII and binary: the same attributes at every corner.
  for (bool binary : {false, true}) {
    SaveOptions so;
    so.binary = binary;
    so.attributes = &m.attributes;
    const std::string out = d.file(binary ? "b.ply" : "a.ply");
    save_mesh(m.mesh, out, so);
    const LoadedMesh back = load_mesh(out);
    ASSERT_EQ(back.attributes.stride, a.stride);
    ASSERT_EQ(back.mesh.n_faces(), m.mesh.n_faces());
    for (size_t c = 0; c < a.corners.size(); ++c) {
      const float* x = a.wedge(a.corners[c]);
      const float* y = back.attributes.wedge(back.attributes.corners[c]);
      for (int i = 0; i < a.stride; ++i) EXPECT_NEAR(x[i], y[i], 1e-6) << "corner " << c << " value " << i;
    }
  }
  // A NaN attribute names the vertex.
  EXPECT_THROW(load_text(d, "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nproperty float u\nproperty float v\nelement face 1\n"
                            "property list uchar int vertex_indices\nend_header\n0 0 0 nan 0\n1 0 0 0 0\n"
                            "0 1 0 0 0\n3 0 1 2\n"),
               IoError);
}

TEST(Ply, BinaryInBothByteOrdersAndEveryType) {
  test::TempDir d;
  for (bool big : {false, true}) {
    const std::string head = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                             " 1.0\nelement vertex 4\nproperty double x\nproperty float y\nproperty int16 z\n"
                             "property uint8 alpha\nelement face 2\nproperty list uint8 int32 vertex_indices\n"
                             "property list int16 float texcoord\nend_header\n";
    std::string body;
    const double xs[4] = {0, 1, 1, 0};
    const float ys[4] = {0, 0, 1, 1};
    for (int v = 0; v < 4; ++v) {
      body += bin<double>({xs[v]}, big) + bin<float>({ys[v]}, big) + bin<int16_t>({0}, big) + bin<uint8_t>({255}, big);
    }
    body += bin<uint8_t>({3}, big) + bin<int32_t>({0, 1, 2}, big) + bin<int16_t>({6}, big) +
            bin<float>({0, 1, 0, 0, 1, 0}, big);
    body += bin<uint8_t>({3}, big) + bin<int32_t>({0, 2, 3}, big) + bin<int16_t>({0}, big);
    const LoadedMesh m = load_text(d, head + body);
    EXPECT_EQ(test::faces_of(m.mesh), kQuadFaces) << big;
    EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(2)), Vec3(1, 1, 0)) << big;
    EXPECT_EQ(m.report.not_carried.at("PLY vertex properties (alpha)"), 4u);
    // The first face's texture coordinates are its corners'; the second's empty list gives (0, 0), said.
    EXPECT_EQ(m.report.not_carried.size(), 1u);
    EXPECT_EQ(m.report.defaults_given.begin()->second, 3u);
    ASSERT_NE(m.attributes.channel("TEXCOORD_0"), nullptr);
    // Cut anywhere in the body: an error, never a partial mesh.
    for (size_t cut : {size_t{1}, size_t{20}, body.size() - 5, body.size() - 1}) {
      EXPECT_TRUE(has(error_of(d, head + body.substr(0, body.size() - cut), IoError::Kind::kParse), "truncated"))
          << big << " " << cut;
    }
  }
}

TEST(Ply, RepeatedCornersAreRemovedAndDegenerateFacesDropped) {
  test::TempDir d;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n";
  const LoadedMesh m = load_text(d, head + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 1 2\n3 0 0 2\n0\n3 0 2 3\n");
  EXPECT_EQ(test::faces_of(m.mesh), kQuadFaces);
  EXPECT_EQ(m.report.degenerate_faces, 2u);
}

TEST(Ply, ErrorsNameTheLineAndTheProblem) {
  test::TempDir d;
  using K = IoError::Kind;
  EXPECT_TRUE(has(error_of(d, "PLY\n", K::kParse), "not a PLY file"));
  EXPECT_TRUE(has(error_of(d, "ply\nformat ascii 1.0\nelement vertex 1\n", K::kParse), "no end_header"));
  EXPECT_TRUE(has(error_of(d, "ply\nelement vertex 0\nend_header\n", K::kParse), "no format line"));
  EXPECT_TRUE(has(error_of(d, "ply\nformat ascii x1\nend_header\n", K::kParse), "header line 2: format version 'x1'"));
  EXPECT_TRUE(has(error_of(d, "ply\nformat ebcdic 1.0\nend_header\n", K::kParse), "unknown format 'ebcdic'"));
  EXPECT_TRUE(has(error_of(d, "ply\nformat ascii 1.0\nelement vertex -1\nend_header\n", K::kParse),
                  "header line 3: element count '-1'"));
  EXPECT_TRUE(has(error_of(d, "ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n", K::kParse),
                  "header line 4: unknown property type 'quad'"));
  EXPECT_TRUE(has(error_of(d, "ply\nformat ascii 1.0\nproperty float x\nend_header\n", K::kParse),
                  "a property before any element"));
  EXPECT_TRUE(has(error_of(d, "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n", K::kParse),
                  "no x, y and z"));
  EXPECT_TRUE(has(error_of(d, kHeader + "0 0 0\n1 0 0\n1 1 0\n", K::kParse),
                  "truncated PLY: the header declares 4 vertex elements"));
  EXPECT_TRUE(has(error_of(d, kHeader + "0 0 0\n1 x 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", K::kParse),
                  "line 11: vertex 1: 'x' is not a number"));
  EXPECT_TRUE(has(error_of(d, kHeader + "0 0 0\n1 nan 0\n1 1 0\n0 1 0\n4 0 1 2 3\n", K::kBadCoordinates),
                  "line 11: vertex 1: a coordinate is NaN or infinite"));
  EXPECT_TRUE(has(error_of(d, kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 4\n", K::kBadIndex),
                  "line 14: face 0: uses vertex index 4 but the file has 4 vertices"));
  // Found by fuzz_load_ply: a character where an index belongs made OpenMesh's reader grow an array to 2 GB.
  EXPECT_TRUE(has(error_of(d, kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 ? 2 3\n", K::kParse),
                  "'?' is not a vertex index"));
  EXPECT_TRUE(has(error_of(d, kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\xe4\n", K::kParse), "is not a vertex index"));
}

TEST(Ply, CountsLargerThanTheFileAreRefusedAtOnce) {
  test::TempDir d;
  using K = IoError::Kind;
  const std::string huge =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\nproperty float y\n"
      "property float z\nend_header\n";
  EXPECT_TRUE(has(error_of(d, huge + std::string(24, '\0'), K::kParse), "2000000000 vertex elements (at least"));
  const std::string list =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uint int vertex_indices\nend_header\n";
  EXPECT_TRUE(has(error_of(d, list + bin<float>({0, 0, 0, 1, 0, 0, 0, 1, 0}, false) + bin<uint32_t>({4000000000u}, false) +
                                  bin<int32_t>({0, 1, 2}, false),
                           K::kParse),
                  "list count 4000000000 is more than the data left"));
  EXPECT_TRUE(has(error_of(d, kHeader + "0 0 0\n1 0 0\n1 1 0\n0 1 0\n200 0 1 2 3\n", K::kParse),
                  "list count 200 is more than the items left"));
}

TEST(Ply, WrittenFilesReadBack) {
  test::TempDir d;
  for (const char* name : {"cube", "torus", "cad-part"}) {
    const Shape s = make_shape(name, test::irregular(8, 3));
    std::vector<Rgb> colours(s.mesh.n_faces(), Rgb{10, 20, 30});
    for (bool binary : {false, true}) {
      const std::string p = d.file(std::string(name) + (binary ? "-bin.ply" : ".ply"));
      SaveOptions o;
      o.binary = binary;
      o.face_colors = &colours;
      o.exact_coordinates = true;
      save_mesh(s.mesh, p, o);
      const LoadedMesh m = load_mesh(p);
      EXPECT_EQ(test::faces_of(m.mesh), test::faces_of(s.mesh)) << p;
      ASSERT_EQ(m.mesh.n_vertices(), s.mesh.n_vertices()) << p;
      double worst = 0;
      for (auto v : m.mesh.vertices()) worst = std::max(worst, (m.mesh.point(v) - s.mesh.point(v)).norm());
      // Asked for, coordinates no float holds are written as doubles (OpenMesh's writer rounded them to float).
      EXPECT_EQ(worst, 0.0) << p;
      EXPECT_EQ(m.report.not_carried.size(), 1u) << p;  // the face colours
    }
  }
}

// A mesh whose coordinates are all floats is written as OpenMesh wrote it: float properties, each value in 17
// digits.
TEST(Ply, FloatCoordinatesStayFloat) {
  test::TempDir d;
  MeshArrays a;
  a.positions = {0, 0, 0, 0.5, 0, 0, 0, 0.25, 0, 0, 0, 1};
  a.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  save_mesh(from_arrays(a), d.file("f.ply"));
  const std::string text = test::read_text(d.file("f.ply"));
  EXPECT_NE(text.find("property float x\n"), std::string::npos) << text;
  EXPECT_NE(text.find("\n0.5 0 0\n"), std::string::npos) << text;
  a.positions[3] = 0.1;
  // By default rounded to floats, as OpenMesh wrote them (a decimated mesh's positions are finer than its
  // error); with exact_coordinates (the CLI's, for an input with such coordinates) doubles.
  save_mesh(from_arrays(a), d.file("r.ply"));
  EXPECT_NE(test::read_text(d.file("r.ply")).find("property float x\n"), std::string::npos);
  EXPECT_EQ(load_mesh(d.file("r.ply")).mesh.point(Mesh::VertexHandle(1))[0], static_cast<double>(0.1f));
  SaveOptions exact;
  exact.exact_coordinates = true;
  save_mesh(from_arrays(a), d.file("d.ply"), exact);
  EXPECT_NE(test::read_text(d.file("d.ply")).find("property double x\n"), std::string::npos);
  EXPECT_EQ(load_mesh(d.file("d.ply")).mesh.point(Mesh::VertexHandle(1))[0], 0.1);
}

// The CLI keeps an input's precision where a float would round it visibly (LoadReport::beyond_float): a
// part in a plant's frame, half a kilometre from the origin, with millimetre detail. Decimal coordinates near
// the origin are seldom floats exactly, but a float holds them to far below a millionth of the size.
TEST(Ply, AnInputFarFromTheOriginKeepsItsPrecision) {
  test::TempDir d;
  const std::string tet = "f 1 2 3\nf 1 3 4\nf 1 4 2\nf 2 4 3\n";
  test::write_text(d.file("near.obj"), "v 0.1 0.2 0.3\nv 1.1 0.2 0.3\nv 0.1 1.2 0.3\nv 0.1 0.2 1.3\n" + tet);
  test::write_text(d.file("far.obj"),
                   "v 500000.001 0.2 0.3\nv 500001.1 0.2 0.3\nv 500000.001 1.2 0.3\nv 500000.001 0.2 1.3\n" + tet);
  EXPECT_FALSE(load_mesh(d.file("near.obj")).report.beyond_float);
  EXPECT_TRUE(load_mesh(d.file("far.obj")).report.beyond_float);
  for (const char* name : {"near", "far"}) {
    const std::string in = d.file(std::string(name) + ".obj"), out = d.file(std::string(name) + ".ply");
    const std::string cmd = std::string(BASIN_CLI) + " segment '" + in + "' '" + out + "' -q";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
    const bool far = std::string(name) == "far";
    EXPECT_NE(test::read_text(out).find(far ? "property double x\n" : "property float x\n"), std::string::npos);
    EXPECT_EQ(load_mesh(out).mesh.point(Mesh::VertexHandle(0))[0], far ? 500000.001 : static_cast<double>(0.1f));
  }
}

using test::expect_same_as_openmesh;

TEST(Ply, SameMeshAsOpenMeshOnGeneratedAndSharedMeshes) {
  test::TempDir d;
  for (bool binary : {false, true}) {
    const std::string p = d.file(binary ? "part-bin.ply" : "part.ply");
    SaveOptions o;
    o.binary = binary;
    save_mesh(make_shape("cad-part", test::irregular(8, 3)).mesh, p, o);
    expect_same_as_openmesh(p);
  }
  BASIN_REQUIRE_SHARED_MESH(igea, "igea-triangulated.ply");
  expect_same_as_openmesh(igea);
}

// A colour's alpha below 1 is not written to PLY (red, green and blue bytes): said, not dropped silently.
TEST(Ply, AnAlphaAPlyOutputCannotHoldIsNamed) {
  test::TempDir d;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const LoadedMesh opaque = load_text(d, head + "0 0 0 9 9 9 255\n1 0 0 9 9 9 255\n0 1 0 9 9 9 255\n3 0 1 2\n");
  EXPECT_TRUE(not_written(opaque, d.file("x.ply")).empty());
  const LoadedMesh clear = load_text(d, head + "0 0 0 9 9 9 64\n1 0 0 9 9 9 255\n0 1 0 9 9 9 255\n3 0 1 2\n");
  EXPECT_EQ(not_written(clear, d.file("x.ply")),
            std::vector<std::string>{"COLOR_0 alpha not written: PLY output holds red, green and blue"});
  EXPECT_TRUE(not_written(clear, d.file("x.glb")).empty());
}

// `comment TextureFile NAME` (MeshLab's convention, and others') names the texture of a PLY's texture
// coordinates, beside the file: the mesh gets a material with that base colour texture, as an OBJ's map_Kd gives
// one, and keeps it in a glTF, OBJ or PLY output; a PLY output names its texture so, written beside it. A file
// that is not there is said as a missing map_Kd is, and the mesh loads untextured.
TEST(Ply, ATextureFileCommentGivesTheMeshItsTexture) {
  test::TempDir d;
  std::filesystem::create_directories(d.file("scan"));
  std::filesystem::create_directories(d.file("out"));
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "the pixels";
  test::write_text(d.file("scan/tex map.png"), png);
  auto header = [](const std::string& comments, const std::string& face_properties) {
    return "ply\nformat ascii 1.0\n" + comments +
           "element vertex 4\nproperty float x\nproperty float y\nproperty float z\nproperty float u\n"
           "property float v\nelement face 2\nproperty list uchar int vertex_indices\n" +
           face_properties + "end_header\n0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n";
  };
  const std::string path = d.file("scan/mesh.ply");
  const LoadedMesh m = test::load_text(d, "scan/mesh.ply", header("comment TextureFile tex map.png\n", "") +
                                                               "3 0 1 2\n3 0 2 3\n");
  ASSERT_EQ(m.materials.size(), 1u);
  EXPECT_EQ(m.materials[0].name, "tex map");
  EXPECT_EQ(m.materials[0].texture_file, d.file("scan/tex map.png"));
  EXPECT_EQ(m.face_materials, (std::vector<int32_t>{0, 0}));
  EXPECT_TRUE(m.report.warnings().empty());
  EXPECT_EQ(m.report.files_read, std::vector<std::string>{d.file("scan/tex map.png")});
  const std::vector<EncodedImage> t = base_color_textures(m);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(std::string(t[0].bytes.begin(), t[0].bytes.end()), png);
  EXPECT_EQ(t[0].mime, "image/png");
  EXPECT_TRUE(not_written(m, d.file("x.glb")).empty());
  EXPECT_TRUE(not_written(m, d.file("x.obj")).empty());
  EXPECT_TRUE(not_written(m, d.file("x.ply")).empty());

  // glTF: embedded as the material's base colour texture.
  test::save_converted(m, d.file("out/x.glb"));
  const LoadedMesh glb = load_mesh(d.file("out/x.glb"));
  ASSERT_EQ(base_color_textures(glb).size(), 1u);
  EXPECT_EQ(base_color_textures(glb)[0].bytes, t[0].bytes);
  // OBJ: a library of the output's own names it, written beside the output.
  test::save_converted(m, d.file("out/x.obj"));
  EXPECT_EQ(test::read_text(d.file("out/x.mtl")), "# materials of x.obj\nnewmtl tex map\nKd 1 1 1\nmap_Kd x_material0.png\n");
  EXPECT_EQ(test::read_bytes(d.file("out/x_material0.png")), png);
  // PLY, ASCII and binary: the comment after the format line, the texture beside the output.
  for (const char* name : {"y", "y-bin"}) {
    const bool binary = std::string(name) == "y-bin";
    test::save_converted(m, d.file(std::string("out/") + name + ".ply"), binary);
    const std::string written = test::read_bytes(d.file(std::string("out/") + name + ".ply"));
    EXPECT_EQ(written.rfind(std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                                " 1.0\ncomment TextureFile " + name + "_material0.png\n",
                            0),
              0u)
        << written.substr(0, 80);
    const LoadedMesh back = load_mesh(d.file(std::string("out/") + name + ".ply"));
    EXPECT_TRUE(back.report.missing_files.empty()) << name;
    EXPECT_EQ(test::faces_of(back.mesh), test::faces_of(m.mesh)) << name;
    ASSERT_EQ(base_color_textures(back).size(), 1u) << name;
    EXPECT_EQ(base_color_textures(back)[0].bytes, t[0].bytes) << name;
  }
  // Where the output cannot be renamed into place (a folder in the way), the texture and library it would
  // have written beside itself are not left there either.
  for (const char* name : {"z.ply", "z.obj"}) {
    std::filesystem::create_directories(d.file(std::string("out/") + name));
    EXPECT_THROW(test::save_converted(m, d.file(std::string("out/") + name)), IoError) << name;
    EXPECT_FALSE(std::filesystem::exists(d.file("out/z_material0.png"))) << name;
    EXPECT_FALSE(std::filesystem::exists(d.file("out/z.mtl"))) << name;
  }
  EXPECT_EQ(not_written(m, d.file("x.stl")),
            (std::vector<std::string>{"attributes TEXCOORD_0 not written: STL output holds positions alone",
                                      "materials (1) and their textures not written: STL output holds none (obj, "
                                      "gltf and glb do)"}));

  // Through `basin decimate`, PLY to glTF: the texture is embedded.
  std::string err;
  ASSERT_EQ(test::run_cli("decimate " + path + " " + d.file("out/low.glb") + " --ratio 1", &err), 0) << err;
  EXPECT_EQ(base_color_textures(load_mesh(d.file("out/low.glb")))[0].bytes, t[0].bytes);

  // Several textures, each face's by its texnumber (MeshLab's); a PLY output names one texture for all faces.
  const LoadedMesh two = test::load_text(
      d, "scan/two.ply",
      header("comment TextureFile tex map.png\ncomment TextureFile tex map.png\n", "property int texnumber\n") +
          "3 0 1 2 1\n3 0 2 3 0\n");
  ASSERT_EQ(two.materials.size(), 2u);
  EXPECT_EQ(two.face_materials, (std::vector<int32_t>{1, 0}));
  EXPECT_TRUE(two.report.not_carried.empty());
  EXPECT_EQ(not_written(two, d.file("x.ply")),
            std::vector<std::string>{"materials (2) and their textures not written: PLY output holds one texture "
                                     "for all faces (comment TextureFile) and no material, and the faces have 2 "
                                     "textured materials"});

  // A texture that is not there: said, naming the PLY and where it was looked for; the mesh loads.
  const LoadedMesh gone = test::load_text(d, "scan/gone.ply", header("comment TextureFile maps\\gone.png\n", "") +
                                                                  "3 0 1 2\n3 0 2 3\n");
  ASSERT_EQ(gone.materials.size(), 1u);
  EXPECT_EQ(gone.report.missing_files,
            std::vector<std::string>{d.file("scan/gone.ply") + ": TextureFile maps\\gone.png not found at " +
                                     d.file("scan/maps/gone.png") + " (the mesh loads untextured)"});
  EXPECT_TRUE(base_color_textures(gone)[0].bytes.empty());
  test::save_converted(gone, d.file("out/gone.ply"));
  EXPECT_EQ(test::read_bytes(d.file("out/gone.ply")).find("comment"), std::string::npos);
}

// A textured mesh as MeshLab (and scanning and photogrammetry tools) write it: texture coordinates per face
// corner, the face's texcoord list holding u v for each of its vertex_indices, v up the image.
std::string printed(const char* format, double x) {
  char b[64];
  std::snprintf(b, sizeof b, format, x);
  return b;
}

struct TexturedFace {
  std::vector<int32_t> corners;
  std::vector<float> uv;  // 2 per corner (or as many as a malformed file has)
};

std::string meshlab_ply(bool binary, const std::vector<std::array<float, 3>>& points,
                        const std::vector<TexturedFace>& faces, const std::string& texture = "tex.png") {
  std::string s = std::string("ply\nformat ") + (binary ? "binary_little_endian" : "ascii") +
                  " 1.0\ncomment VCGLIB generated\ncomment TextureFile " + texture + "\nelement vertex " +
                  std::to_string(points.size()) + "\nproperty float x\nproperty float y\nproperty float z\n" +
                  "element face " + std::to_string(faces.size()) +
                  "\nproperty list uchar int vertex_indices\nproperty list uchar float texcoord\n"
                  "property int texnumber\nend_header\n";
  for (const auto& p : points) {
    if (binary) {
      s += bin<float>({p[0], p[1], p[2]}, false);
    } else {
      s += printed("%g ", p[0]) + printed("%g ", p[1]) + printed("%g\n", p[2]);
    }
  }
  for (const TexturedFace& f : faces) {
    if (binary) {
      s += bin<uint8_t>({static_cast<uint8_t>(f.corners.size())}, false);
      for (int32_t c : f.corners) s += bin<int32_t>({c}, false);
      s += bin<uint8_t>({static_cast<uint8_t>(f.uv.size())}, false);
      for (float x : f.uv) s += bin<float>({x}, false);
      s += bin<int32_t>({0}, false);
      continue;
    }
    s += std::to_string(f.corners.size());
    for (int32_t c : f.corners) s += " " + std::to_string(c);
    s += " " + std::to_string(f.uv.size());
    for (float x : f.uv) s += printed(" %.9g", x);
    s += " 0\n";
  }
  return s;
}

// The wedge of face `face`'s corner at vertex `vertex`, and its TEXCOORD_0.
int32_t corner_wedge(const LoadedMesh& m, int face, int vertex) {
  int k = 0;
  for (auto v : m.mesh.fv_range(Mesh::FaceHandle(face))) {
    if (v.idx() == vertex)
      return m.attributes.corners[3 * static_cast<size_t>(face) + static_cast<size_t>(k)];
    ++k;
  }
  ADD_FAILURE() << "face " << face << " has no corner at vertex " << vertex;
  return 0;
}
std::array<float, 2> corner_uv(const LoadedMesh& m, int face, int vertex) {
  const float* x =
      m.attributes.wedge(corner_wedge(m, face, vertex)) + m.attributes.channel("TEXCOORD_0")->offset;
  return {x[0], x[1]};
}
using Uv = std::array<float, 2>;

const std::vector<std::array<float, 3>> kQuadPoints = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
// Vertex 2 is mapped to two places (a seam along the diagonal 0-2), vertex 0 to one.
const std::vector<TexturedFace> kSeamFaces = {{{0, 1, 2}, {0, 0, 0.5f, 0, 0.5f, 1}},
                                              {{0, 2, 3}, {0, 0, 0.75f, 1, 0, 1}}};

TEST(Ply, FaceTexcoordListsAreTextureCoordinatesPerCorner) {
  test::TempDir d;
  test::write_text(d.file("tex.png"), std::string("\x89PNG\r\n\x1a\n", 8) + "pixels");
  for (bool binary : {false, true}) {
    const LoadedMesh m = load_text(d, meshlab_ply(binary, kQuadPoints, kSeamFaces));
    ASSERT_EQ(test::faces_of(m.mesh), kQuadFaces) << binary;
    ASSERT_NE(m.attributes.channel("TEXCOORD_0"), nullptr) << binary;
    EXPECT_TRUE(m.report.not_carried.empty()) << binary;
    EXPECT_TRUE(m.report.warnings().empty()) << binary;
    EXPECT_EQ(m.face_materials, (std::vector<int32_t>{0, 0}));
    // v flipped to glTF's convention, as an OBJ's vt is.
    EXPECT_EQ(corner_uv(m, 0, 1), (Uv{0.5f, 1.0f})) << binary;
    EXPECT_EQ(corner_uv(m, 0, 2), (Uv{0.5f, 0.0f})) << binary;
    EXPECT_EQ(corner_uv(m, 1, 2), (Uv{0.75f, 0.0f})) << binary;
    EXPECT_EQ(corner_uv(m, 1, 3), (Uv{0.0f, 0.0f})) << binary;
    // A seam at vertex 2, none at vertex 0: one vertex each (the edge 0-2 inside the surface), 4 wedges.
    EXPECT_NE(corner_wedge(m, 0, 2), corner_wedge(m, 1, 2)) << binary;
    EXPECT_EQ(corner_wedge(m, 0, 0), corner_wedge(m, 1, 0)) << binary;
    EXPECT_EQ(m.mesh.n_vertices(), 4u) << binary;
    EXPECT_EQ(m.attributes.wedge_count(), 5u) << binary;
    EXPECT_TRUE(not_written(m, d.file("x.glb")).empty());
  }
}

// A polygon's list holds u v for each of its corners, and the fan that triangulates it takes each corner's
// own; a repeated corner goes with its pair.
TEST(Ply, APolygonsTexcoordsFollowItsCornersThroughTheFan) {
  test::TempDir d;
  const std::vector<TexturedFace> quad = {
      {{0, 1, 1, 2, 3}, {0.1f, 0.2f, 0.3f, 0.4f, 9, 9, 0.5f, 0.6f, 0.7f, 0.8f}}};
  for (bool binary : {false, true}) {
    const LoadedMesh m = load_text(d, meshlab_ply(binary, kQuadPoints, quad));
    ASSERT_EQ(test::faces_of(m.mesh), kQuadFaces) << binary;
    EXPECT_EQ(m.report.polygons_triangulated, 1u);
    const Uv want[4] = {{0.1f, 1 - 0.2f}, {0.3f, 1 - 0.4f}, {0.5f, 1 - 0.6f}, {0.7f, 1 - 0.8f}};
    for (int f = 0; f < 2; ++f) {
      for (const auto v : m.mesh.fv_range(Mesh::FaceHandle(f))) {
        EXPECT_EQ(corner_uv(m, f, v.idx()), want[v.idx()])
            << binary << " face " << f << " vertex " << v.idx();
      }
    }
    EXPECT_EQ(corner_wedge(m, 0, 0), corner_wedge(m, 1, 0)) << binary;
  }
}

// With u v on the vertices too, a corner's own texcoord wins (only it can hold a seam); a face with an empty
// list takes its vertices' u v, and a vertex no corner takes its u v from is reported. Without vertex u v,
// an empty list gives (0, 0), said as an OBJ corner without vt is.
TEST(Ply, ACornersTexcoordWinsOverItsVertexs) {
  test::TempDir d;
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
      "property float texture_u\nproperty float texture_v\nelement face 2\n"
      "property list uchar float texcoord\nproperty list uchar int vertex_indices\nend_header\n"
      "0 0 0 0 0\n1 0 0 1 0\n1 1 0 1 1\n0 1 0 0 1\n";
  const LoadedMesh m = load_text(d, head + "6 0.5 0.5 0.25 0.5 0.5 0.75 3 0 1 2\n0 3 0 2 3\n");
  ASSERT_EQ(test::faces_of(m.mesh), kQuadFaces);
  EXPECT_EQ(corner_uv(m, 0, 0), (Uv{0.5f, 0.5f}));
  EXPECT_EQ(corner_uv(m, 0, 1), (Uv{0.25f, 0.5f}));
  EXPECT_EQ(corner_uv(m, 0, 2), (Uv{0.5f, 0.25f}));
  EXPECT_EQ(corner_uv(m, 1, 0), (Uv{0.0f, 1.0f}));
  EXPECT_EQ(corner_uv(m, 1, 2), (Uv{1.0f, 0.0f}));
  EXPECT_EQ(corner_uv(m, 1, 3), (Uv{0.0f, 0.0f}));
  EXPECT_EQ(
      m.report.not_carried,
      (std::map<std::string, size_t>{
          {"PLY vertex texture coordinates (u v) replaced by their corners' (the face texcoord lists)", 1}}));
  EXPECT_TRUE(m.report.defaults_given.empty());

  const LoadedMesh bare =
      load_text(d, meshlab_ply(false, kQuadPoints,
                               {{{0, 1, 2}, {0.5f, 0.5f, 0.25f, 0.5f, 0.5f, 0.75f}}, {{0, 2, 3}, {}}}));
  EXPECT_EQ(corner_uv(bare, 0, 1), (Uv{0.25f, 0.5f}));
  EXPECT_EQ(corner_uv(bare, 1, 3), (Uv{0.0f, 0.0f}));
  EXPECT_EQ(bare.report.defaults_given,
            (std::map<std::string, size_t>{
                {"PLY face corners without texture coordinates (an empty texcoord list), "
                 "which others have: given (0, 0)",
                 3}}));
}

// A texcoord list that is not u v per corner, and a NaN in one, are errors naming the face, as a vertex index
// out of range or a NaN vertex attribute are.
TEST(Ply, AMalformedTexcoordListIsAnErrorNamingTheFace) {
  test::TempDir d;
  using K = IoError::Kind;
  const std::vector<TexturedFace> short_list = {{{0, 1, 2}, {0, 0, 1, 0, 1, 1}}, {{0, 2, 3}, {0, 0, 1, 1}}};
  EXPECT_TRUE(has(error_of(d, meshlab_ply(false, kQuadPoints, short_list), K::kParse),
                  "line 19: face 1: texcoord list has 4 values for its 3 corners (u v per corner)"));
  EXPECT_TRUE(has(error_of(d, meshlab_ply(true, kQuadPoints, short_list), K::kParse),
                  "face 1: texcoord list has 4 values for its 3 corners (u v per corner)"));
  // The list before the corners: found at the corners' count.
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element face 1\nproperty list uchar float texcoord\nproperty list uchar int "
      "vertex_indices\nend_header\n"
      "0 0 0\n1 0 0\n0 1 0\n";
  EXPECT_TRUE(has(error_of(d, head + "8 0 0 1 0 0 1 1 1 3 0 1 2\n", K::kParse),
                  "line 14: face 0: texcoord list has 8 values for its 3 corners"));
  EXPECT_TRUE(has(error_of(d, head + "6 0 0 1 nan 0 1 3 0 1 2\n", K::kBadCoordinates),
                  "line 14: face 0: texcoord is NaN, infinite or beyond a float's range"));
  EXPECT_TRUE(
      has(error_of(d, head + "6 0 0 1 1e39 0 1 3 0 1 2\n", K::kBadCoordinates), "face 0: texcoord is NaN"));
}

// A PLY output holds texture coordinates per vertex: a seam's vertex is written once per side, with its u v
// (v up again), and reads back with the same texture coordinates at every corner.
TEST(Ply, ASeamIsWrittenAsAVertexPerSide) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, meshlab_ply(false, kQuadPoints, kSeamFaces));
  SaveOptions so;
  so.attributes = &m.attributes;
  save_mesh(m.mesh, d.file("out.ply"), so);
  const std::string text = test::read_text(d.file("out.ply"));
  EXPECT_TRUE(has(text,
                  "element vertex 5\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float u\nproperty float v\n"))
      << text;
  EXPECT_TRUE(has(text, "\n1 1 0 0.5 1\n")) << text;
  EXPECT_TRUE(has(text, "\n1 1 0 0.75 1\n")) << text;
  const LoadedMesh back = load_mesh(d.file("out.ply"));
  ASSERT_EQ(test::faces_of(back.mesh), kQuadFaces);
  for (int f = 0; f < 2; ++f) {
    for (const auto v : m.mesh.fv_range(Mesh::FaceHandle(f))) {
      EXPECT_EQ(corner_uv(back, f, v.idx()), corner_uv(m, f, v.idx()))
          << "face " << f << " vertex " << v.idx();
    }
  }
}

// A MeshLab-textured scan through `basin decimate` to glTF: its texture coordinates and its texture go with
// it.
TEST(Ply, AMeshLabTexturedScanDecimatesToAGlbWithItsTexture) {
  test::TempDir d;
  const std::string png = std::string("\x89PNG\r\n\x1a\n", 8) + "the scan's pixels";
  test::write_text(d.file("scan.png"), png);
  // A 6 x 6 grid of vertices, gently curved; the texture maps its squares left of x = 3 to u in 0..0.375, the
  // others to 0.75..1, so that the column x = 3 is a seam.
  constexpr int kN = 6;
  std::vector<std::array<float, 3>> points;
  for (int y = 0; y < kN; ++y) {
    for (int x = 0; x < kN; ++x)
      points.push_back({float(x), float(y), 0.05f * float((x - 2) * (x - 2) + y * y)});
  }
  std::vector<TexturedFace> faces;
  auto u_of = [](double x, bool right) {
    return static_cast<float>(right ? 0.75 + 0.125 * (x - 3) : 0.125 * x);
  };
  for (int y = 0; y + 1 < kN; ++y) {
    for (int x = 0; x + 1 < kN; ++x) {
      const bool right = x >= 3;
      const int c[4][2] = {{x, y}, {x + 1, y}, {x + 1, y + 1}, {x, y + 1}};
      for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
        TexturedFace f;
        for (int k : tri) {
          f.corners.push_back(c[k][1] * kN + c[k][0]);
          f.uv.insert(f.uv.end(), {u_of(c[k][0], right), float(c[k][1]) / 5});
        }
        faces.push_back(f);
      }
    }
  }
  test::write_text(d.file("scan.ply"), meshlab_ply(true, points, faces, "scan.png"));
  std::string err;
  ASSERT_EQ(test::run_cli("decimate " + d.file("scan.ply") + " " + d.file("low.glb") + " --ratio 0.5", &err),
            0)
      << err;
  const LoadedMesh glb = load_mesh(d.file("low.glb"));
  EXPECT_LE(glb.mesh.n_faces(), faces.size() / 2 + 2);
  ASSERT_NE(glb.attributes.channel("TEXCOORD_0"), nullptr);
  ASSERT_EQ(base_color_textures(glb).size(), 1u);
  EXPECT_EQ(base_color_textures(glb)[0].bytes, std::vector<unsigned char>(png.begin(), png.end()));
  // Every corner keeps its side's mapping (v down the image, glTF's; to the decimator's placement, which
  // trades a little texture stretch for shape), and the seam is still there.
  size_t left = 0, right = 0;
  for (auto f : glb.mesh.faces()) {
    for (auto v : glb.mesh.fv_range(f)) {
      const Vec3& p = glb.mesh.point(v);
      const Uv t = corner_uv(glb, f.idx(), v.idx());
      const bool is_right = t[0] >= 0.5f;
      EXPECT_NEAR(t[0], u_of(p[0], is_right), 0.02) << p[0] << " " << p[1];
      EXPECT_NEAR(t[1], 1 - p[1] / 5, 0.02) << p[0] << " " << p[1];
      (is_right ? right : left) += 1;
    }
  }
  EXPECT_GT(left, 0u);
  EXPECT_GT(right, 0u);
}

}  // namespace
}  // namespace basin
