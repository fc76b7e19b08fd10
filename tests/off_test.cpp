// Our OFF reader: the header variants ([ST][C][N][4][n]OFF, counts on the keyword line or after it, no keyword),
// comments and line ends, extras that are read and not kept, binary OFF in both byte orders, errors that name
// file and line (or byte), counts larger than the file refused before anything is reserved; and the same mesh
// as OpenMesh's reader gives on valid files.
#include <gtest/gtest.h>

#include <filesystem>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "io_test_helpers.hpp"

namespace basin {
namespace {

using Faces = std::vector<std::array<int, 3>>;

LoadedMesh load_text(const test::TempDir& d, const std::string& text) { return test::load_text(d, "mesh.off", text); }

std::string error_of(const test::TempDir& d, const std::string& text, IoError::Kind expected) {
  return test::error_of(d, "bad.off", text, expected);
}

using test::has;

std::string le32(std::initializer_list<int32_t> ints) { return test::bytes_of(ints); }
std::string le_float(std::initializer_list<float> fs) { return test::bytes_of(fs); }
// The same 4-byte values with each one's bytes reversed.
std::string big_endian(std::string le) {
  for (size_t i = 0; i + 4 <= le.size(); i += 4) std::swap(le[i], le[i + 3]), std::swap(le[i + 1], le[i + 2]);
  return le;
}

const char* kQuad = "0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n";
const Faces kQuadFaces = {{0, 1, 2}, {0, 2, 3}};

TEST(Off, HeaderVariantsGiveTheSameMesh) {
  test::TempDir d;
  for (const std::string head :
       {"OFF\n4 1 0\n", "OFF 4 1 0\n", "OFF\n4 1\n", "OFF\n4\n1 0\n", "4 1 0\n", "# made by hand\n\nOFF # keyword\n4 1 0 # counts\n",
        "COFF\n4 1 0\n", "NOFF\n4 1 0\n", "STOFF\n4 1 0\n", "nOFF\n3\n4 1 0\n", "nOFF 3 4 1 0\n"}) {
    const LoadedMesh m = load_text(d, head + kQuad);
    EXPECT_EQ(test::faces_of(m.mesh), kQuadFaces) << head;
    EXPECT_EQ(m.report.vertices_read, 4u) << head;
    EXPECT_EQ(m.report.polygons_triangulated, 1u) << head;
  }
  // CRLF line ends, tabs, comments after data.
  const LoadedMesh crlf = load_text(d, "OFF\r\n4\t1\t0\r\n0 0 0\r\n1 0 0 # x\r\n1 1 0\r\n0 1 0\r\n4 0 1 2 3\r\n");
  EXPECT_EQ(test::faces_of(crlf.mesh), kQuadFaces);
}

TEST(Off, HomogeneousCoordinatesAreDividedByW) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, "4OFF\n3 1 0\n0 0 0 2\n2 0 0 2\n0 4 0 2\n3 0 1 2\n");
  ASSERT_EQ(m.mesh.n_vertices(), 3u);
  EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(1)), Vec3(1, 0, 0));
  EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(2)), Vec3(0, 2, 0));
  EXPECT_TRUE(has(error_of(d, "4OFF\n3 1 0\n0 0 0 1\n1 0 0 0\n0 1 0 1\n3 0 1 2\n", IoError::Kind::kBadCoordinates),
                  "line 4: vertex has homogeneous coordinate w = 0"));
  EXPECT_TRUE(has(error_of(d, "nOFF\n4\n3 1 0\n0 0 0 0\n1 0 0 0\n0 1 0 0\n3 0 1 2\n", IoError::Kind::kParse),
                  "dimension 4"));
}

TEST(Off, VertexAndFaceExtrasAreReadAndReported) {
  test::TempDir d;
  // Vertex normals and colours (CNOFF columns), face colours as RGB and as a colour-map index.
  const LoadedMesh m = load_text(d,
                                 "CNOFF\n4 2 0\n0 0 0 0 0 1 1 0 0 1\n1 0 0 0 0 1 0 1 0 1\n1 1 0 0 0 1 0 0 1 1\n"
                                 "0 1 0 0 0 1 1 1 1 1\n3 0 1 2 255 0 0\n3 0 2 3 7\n");
  EXPECT_EQ(test::faces_of(m.mesh), kQuadFaces);
  EXPECT_EQ(m.report.not_carried.at("OFF face colours"), 2u);
  EXPECT_EQ(m.report.not_carried.at("OFF vertex normals, colours or texture coordinates"), 4u);
  // But they must be numbers.
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0 red\n1 0 0\n0 1 0\n3 0 1 2\n", IoError::Kind::kParse),
                  "line 3: 'red' is not a number"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2 red\n", IoError::Kind::kParse),
                  "line 6: 'red' is not a number"));
}

TEST(Off, RepeatedCornersAreRemovedAndDegenerateFacesDropped) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, "OFF\n4 3 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 1 2\n3 0 0 2\n3 0 2 3\n");
  EXPECT_EQ(test::faces_of(m.mesh), kQuadFaces);
  EXPECT_EQ(m.report.degenerate_faces, 1u);
}

TEST(Off, ErrorsNameTheLineAndTheProblem) {
  test::TempDir d;
  using K = IoError::Kind;
  EXPECT_TRUE(has(error_of(d, "PLY\n", K::kParse), "not an OFF file"));
  EXPECT_TRUE(has(error_of(d, "# only a comment\n", K::kParse), "no OFF header"));
  EXPECT_TRUE(has(error_of(d, "OFF\n", K::kParse), "the header ends before the vertex count"));
  EXPECT_TRUE(has(error_of(d, "OFF\n4 x 0\n", K::kParse), "line 2: 'x' is not face count"));
  EXPECT_TRUE(has(error_of(d, "OFF\n-4 1 0\n", K::kParse), "negative vertex or face count"));
  EXPECT_TRUE(has(error_of(d, "OFF\n4 1 0 9\n", K::kParse), "line 2: '9' after the counts"));
  EXPECT_TRUE(has(error_of(d, "OFF 4 1 0 BINARY\n", K::kParse), "BINARY must come right after"));
  EXPECT_TRUE(has(error_of(d, "OFFX\n4 1 0\n", K::kParse), "'OFFX' is not one of [ST][C][N][4][n]OFF"));
  EXPECT_TRUE(has(error_of(d, "OFF\n4 1 0\n0 0 0\n1 0 0\n", K::kParse),
                  "truncated: header declares 4 vertices and 1 faces, file ends after 2 vertices"));
  EXPECT_TRUE(has(error_of(d, "OFF\n4 2 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n3 0 1 2\n", K::kParse),
                  "file ends after 1 faces"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0\n0 1 0\n3 0 1 2\n", K::kParse),
                  "line 4: vertex has 2 coordinates, 3 needed"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n", K::kBadCoordinates), "line 4:"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 1e999 0\n0 1 0\n3 0 1 2\n", K::kBadCoordinates),
                  "out of the range of a double"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", K::kBadIndex),
                  "line 6: face uses vertex index 3 but the file has 3 vertices"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n", K::kBadIndex), "index -1"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.5 2\n", K::kParse),
                  "'1.5' is not a vertex index"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n", K::kParse),
                  "face lists 3 of its 4 corners"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2 0 1\n", K::kParse), "a face of 2 corners"));
  EXPECT_TRUE(has(error_of(d, "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n", K::kEmpty), "no faces"));
}

TEST(Off, CountsLargerThanTheFileAreRefusedAtOnce) {
  test::TempDir d;
  // Two billion vertices and faces declared in a 30-byte file: an error, not gigabytes reserved.
  EXPECT_TRUE(has(error_of(d, "OFF\n2000000000 2000000000 0\n0 0 0\n", IoError::Kind::kParse), "truncated"));
  EXPECT_TRUE(has(error_of(d, "OFF\n5000000000 1 0\n", IoError::Kind::kParse), "more than 2^31"));
  EXPECT_TRUE(has(error_of(d, "OFF\n99999999999999999999 1 0\n", IoError::Kind::kParse), "out of range"));
  // A face of two billion corners in a short line.
  EXPECT_TRUE(has(error_of(d, "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n", IoError::Kind::kParse),
                  "face lists 3 of its 2000000000 corners"));
}

TEST(Off, BinaryInBothByteOrders) {
  test::TempDir d;
  const std::string verts = le_float({0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0});
  // Little-endian, OpenMesh's layout: no colour count after a face.
  const LoadedMesh le = load_text(d, "OFF BINARY\n" + le32({4, 1, 0}) + verts + le32({4, 0, 1, 2, 3}));
  EXPECT_EQ(test::faces_of(le.mesh), kQuadFaces);
  EXPECT_EQ(le.mesh.point(Mesh::VertexHandle(2)), Vec3(1, 1, 0));
  // Big-endian, Geomview's layout: a colour count (here 3 components) after every face.
  const LoadedMesh be = load_text(d, "OFF BINARY\n" + big_endian(le32({4, 2, 0}) + verts + le32({3, 0, 1, 2, 3}) +
                                                                  le_float({1, 0, 0}) + le32({3, 0, 2, 3, 0})));
  EXPECT_EQ(test::faces_of(be.mesh), kQuadFaces);
  EXPECT_EQ(be.mesh.point(Mesh::VertexHandle(2)), Vec3(1, 1, 0));
  EXPECT_EQ(be.report.not_carried.at("OFF face colours"), 1u);
  // Errors name the byte offset.
  using K = IoError::Kind;
  EXPECT_TRUE(has(error_of(d, "OFF BINARY\n" + le32({4, 1}), K::kParse), "byte 11: truncated binary OFF"));
  EXPECT_TRUE(has(error_of(d, "OFF BINARY\n" + le32({4, 1, 0}) + verts + le32({3, 0, 1, 9}), K::kBadIndex),
                  "face 0 uses vertex index 9 but the file has 4 vertices"));
  EXPECT_TRUE(has(error_of(d, "OFF BINARY\n" + le32({3, 1, 0}) + le_float({0, 0, 0, 1, NAN, 0, 0, 1, 0}) +
                                  le32({3, 0, 1, 2}),
                           K::kBadCoordinates),
                  "vertex 1 has a NaN"));
  EXPECT_TRUE(has(error_of(d, "OFF BINARY\n" + le32({4, 2, 0}) + verts + le32({3, 0, 1, 2}), K::kParse),
                  "file ends after 1"));
}

TEST(Off, WrittenFilesReadBackExactly) {
  test::TempDir d;
  for (const char* name : {"cube", "torus", "cad-part"}) {
    const Shape s = make_shape(name, test::irregular(8, 3));
    for (bool binary : {false, true}) {
      const std::string p = d.file(std::string(name) + (binary ? "-bin.off" : ".off"));
      SaveOptions o;
      o.binary = binary;
      o.exact_coordinates = true;
      save_mesh(s.mesh, p, o);
      const LoadedMesh m = load_mesh(p);
      EXPECT_EQ(test::faces_of(m.mesh), test::faces_of(s.mesh)) << p;
      ASSERT_EQ(m.mesh.n_vertices(), s.mesh.n_vertices()) << p;
      double worst = 0;
      for (auto v : m.mesh.vertices()) worst = std::max(worst, (m.mesh.point(v) - s.mesh.point(v)).norm());
      // Binary OFF is float32 by definition; ASCII keeps every digit (OpenMesh's writer rounded to float).
      if (binary) {
        EXPECT_LT(worst, 1e-6) << p;
      } else {
        EXPECT_EQ(worst, 0.0) << p;
      }
    }
  }
}

// With face colours (a segmentation's), OpenMesh wrote "COFF BINARY", little-endian colours with no count,
// which no reader takes (basin refused its own output); it is Geomview's layout now, and reads back.
TEST(Off, BinaryWithFaceColoursReadsBack) {
  test::TempDir d;
  const Shape s = make_shape("cube", test::irregular(8, 3));
  std::vector<Rgb> colours(s.mesh.n_faces(), Rgb{10, 20, 30});
  SaveOptions o;
  o.binary = true;
  o.face_colors = &colours;
  save_mesh(s.mesh, d.file("c.off"), o);
  const LoadedMesh m = load_mesh(d.file("c.off"));
  EXPECT_EQ(test::faces_of(m.mesh), test::faces_of(s.mesh));
  EXPECT_EQ(m.mesh.n_vertices(), s.mesh.n_vertices());
}

using test::expect_same_as_openmesh;

TEST(Off, SameMeshAsOpenMeshOnGeneratedAndSharedMeshes) {
  test::TempDir d;
  for (const char* name : {"sphere", "cylinder", "cad-part"}) {
    const std::string p = d.file(std::string(name) + ".off");
    save_mesh(make_shape(name, test::irregular(8, 3)).mesh, p);
    expect_same_as_openmesh(p);
  }
  BASIN_REQUIRE_SHARED_MESH(first, "camelhead.off");
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(first).parent_path())) {
    if (e.path().extension() == ".off") expect_same_as_openmesh(e.path().string());
  }
}

}  // namespace
}  // namespace basin
