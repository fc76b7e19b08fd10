// Our PLY reader: ASCII and both binary byte orders, every scalar type, properties and elements it reads past
// (and reports), errors that name the file and the header line, body line or byte, counts larger than the file
// refused before anything is reserved; written files read back; and the same mesh as OpenMesh's reader gives
// on valid files.
#include <gtest/gtest.h>

#include <filesystem>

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
    body += bin<uint8_t>({3}, big) + bin<int32_t>({0, 1, 2}, big) + bin<int16_t>({2}, big) + bin<float>({0, 1}, big);
    body += bin<uint8_t>({3}, big) + bin<int32_t>({0, 2, 3}, big) + bin<int16_t>({0}, big);
    const LoadedMesh m = load_text(d, head + body);
    EXPECT_EQ(test::faces_of(m.mesh), kQuadFaces) << big;
    EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(2)), Vec3(1, 1, 0)) << big;
    EXPECT_EQ(m.report.not_carried.at("PLY face properties (texcoord)"), 2u);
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

}  // namespace
}  // namespace basin
