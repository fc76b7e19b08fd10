// Regression tests for what the fuzzers (fuzz/) found: every input here once crashed, hung or allocated without
// bound. Each must now end quickly with a result or a basin::Error naming the file.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "../fuzz/mesh_input.hpp"
#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "basin/volume.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::TempDir;
using test::write_text;

std::string bytes_of(std::initializer_list<int32_t> ints) {
  std::string s;
  for (int32_t v : ints) s.append(reinterpret_cast<const char*>(&v), 4);
  return s;
}

std::string floats_of(std::initializer_list<float> fs) {
  std::string s;
  for (float v : fs) s.append(reinterpret_cast<const char*>(&v), 4);
  return s;
}

// load_mesh must refuse the file with a parse error naming it.
void expect_parse_error(const std::string& path) {
  try {
    (void)load_mesh(path);
    FAIL() << path << " loaded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.kind(), IoError::Kind::kParse) << e.what();
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
  }
}

// ---- Loaders ------------------------------------------------------------------------------------------------

// Found by fuzz_load_off: a binary OFF face declaring 0x049a0003 corners made OpenMesh's reader loop on the
// stream's end for minutes.
TEST(FuzzRegression, BinaryOffFaceWithHugeCornerCountIsRefused) {
  TempDir d;
  const std::string p = d.file("huge-face.off");
  write_text(p, "OFF BINARY\n" + bytes_of({3, 1, 0}) + floats_of({0, 0, 0, 1, 0, 0, 0, 1, 0}) +
                    bytes_of({0x049a0003, 0, 1, 2}));
  expect_parse_error(p);
}

TEST(FuzzRegression, BinaryOffWithMoreVerticesThanBytesIsRefused) {
  TempDir d;
  const std::string p = d.file("short.off");
  write_text(p, "OFF BINARY\n" + bytes_of({0x7fffffff, 1, 0}) + floats_of({0, 0, 0}));
  expect_parse_error(p);
}

TEST(FuzzRegression, PrefixedBinaryOffIsRefusedWithAMessage) {
  TempDir d;
  const std::string p = d.file("coff.off");
  write_text(p, "COFF BINARY\n" + bytes_of({3, 1, 0}) + floats_of({0, 0, 0, 1, 0, 0, 0, 1, 0}) +
                    bytes_of({3, 0, 1, 2}));
  try {
    (void)load_mesh(p);
    FAIL() << "loaded";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("COFF"), std::string::npos) << e.what();
  }
}

// Found by fuzz_load_off: OpenMesh's OFF reader loops on NUL and other control bytes in an ASCII file (a
// damaged file, or binary data after a header that does not say BINARY where the reader looks for it).
TEST(FuzzRegression, OffWithControlBytesOrMisplacedBinaryIsRefused) {
  TempDir d;
  const char nul[] = "OFF\0\0\0\0\0\0\0\x08\0\0\0\0\0\0" "07!1\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  write_text(d.file("nul.off"), std::string(nul, sizeof nul - 1));
  expect_parse_error(d.file("nul.off"));
  write_text(d.file("del.off"), "OFF\n3 1 0\n0 0 0\n1 0\x7f 0\n0 1 0\n3 0 1 2\n");
  expect_parse_error(d.file("del.off"));
  write_text(d.file("late-binary.off"), "OFF 3 1 0 BINARY\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  expect_parse_error(d.file("late-binary.off"));
  // A token that is not a number where the reader expects one (found with a byte 0xb1 in a vertex line).
  write_text(d.file("token.off"), "OFF 4 1\n1 -1 -1\n1 1 -1\n3 4 \xb1\n0 0 0\n3 0 1 2\n");
  expect_parse_error(d.file("token.off"));
  write_text(d.file("letter.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 x 2\n");
  expect_parse_error(d.file("letter.off"));
  // A face of no corners followed by values (found in a generated cylinder: two "0 0 1" face lines).
  write_text(d.file("empty-face.off"), "OFF\n3 2 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n0 0 1\n");
  expect_parse_error(d.file("empty-face.off"));
  // CRLF line ends and the C prefix stay readable.
  write_text(d.file("ok.off"), "COFF\r\n3 1 0\r\n0 0 0 1 0 0 1\r\n1 0 0 0 1 0 1\r\n0 1 0 0 0 1 1\r\n3 0 1 2\r\n");
  EXPECT_EQ(load_mesh(d.file("ok.off")).mesh.n_faces(), 1u);
}

// The checks must not refuse what the writers produce: plain binary OFF and PLY round trips.
TEST(FuzzRegression, BinaryOffAndPlyStillLoad) {
  TempDir d;
  const Shape cube = make_cube(ShapeOptions{2});
  for (const char* ext : {"off", "ply"}) {
    for (bool binary : {false, true}) {
      const std::string p = d.file(std::string("cube") + (binary ? "-bin." : ".") + ext);
      SaveOptions o;
      o.binary = binary;
      save_mesh(cube.mesh, p, o);
      const LoadedMesh m = load_mesh(p);
      EXPECT_EQ(m.mesh.n_faces(), cube.mesh.n_faces()) << p;
      EXPECT_EQ(m.mesh.n_vertices(), cube.mesh.n_vertices()) << p;
    }
  }
}

// Found by fuzz_load_ply: header lines OpenMesh's reader cannot parse (an element line with NUL bytes in it, a
// format version that is not a number) made its header check loop forever.
TEST(FuzzRegression, PlyHeaderWithControlCharactersIsRefused) {
  TempDir d;
  const std::string p = d.file("nul.ply");
  const char header[] =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
      "element fac\x15\0\0\0property list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  write_text(p, std::string(header, sizeof header - 1));
  expect_parse_error(p);
}

TEST(FuzzRegression, PlyFormatVersionMustBeANumber) {
  TempDir d;
  const std::string p = d.file("version.ply");
  write_text(p, "ply\nformat binary_little_endian Q1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n" +
                    floats_of({0, 0, 0, 1, 0, 0, 0, 1, 0}) + std::string("\x03", 1) + bytes_of({0, 1, 2}));
  expect_parse_error(p);
}

TEST(FuzzRegression, PlyUnknownKeywordAndTypeAreRefused) {
  TempDir d;
  const std::string body = "end_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\n";
  const std::string face = "element face 1\nproperty list uchar int vertex_indices\n";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  write_text(d.file("keyword.ply"), head + xyz + "propertee float w\n" + face + body);
  expect_parse_error(d.file("keyword.ply"));
  write_text(d.file("type.ply"), head + xyz + "property quad w\n" + face + body);
  expect_parse_error(d.file("type.ply"));
  write_text(d.file("count.ply"), "ply\nformat ascii 1.0\nelement vertex 99999999999\n" + xyz + face + body);
  expect_parse_error(d.file("count.ply"));
}

// The load fuzzer once found a colour of 1e90 (a uchar property, written as text): finite as a double, infinite
// as the float an attribute holds. It is refused, naming the vertex.
TEST(FuzzRegression, PlyAttributeBeyondAFloatIsRefused) {
  TempDir d;
  write_text(d.file("huge.ply"),
             "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
             "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 1\n"
             "property list uchar int vertex_indices\nend_header\n0 0 0 1 2 3\n1 0 0 4 5 6\n"
             "0 1 0 7 8 1e90\n3 0 1 2\n");
  try {
    (void)load_mesh(d.file("huge.ply"));
    ADD_FAILURE() << "loaded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.kind(), IoError::Kind::kBadCoordinates);
    EXPECT_NE(std::string(e.what()).find("vertex 2"), std::string::npos) << e.what();
  }
}

TEST(FuzzRegression, PlyListCountBeyondTheFileIsRefused) {
  TempDir d;
  const std::string head = "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
                           "property float y\nproperty float z\nelement face 1\n"
                           "property list int int vertex_indices\nend_header\n";
  write_text(d.file("list.ply"), head + floats_of({0, 0, 0, 1, 0, 0, 0, 1, 0}) + bytes_of({0x7fffffff, 0, 1, 2}));
  expect_parse_error(d.file("list.ply"));
  const std::string ascii = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                            "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                            "0 0 0\n1 0 0\n0 1 0\n2000000000 0 1 2\n";
  write_text(d.file("list-ascii.ply"), ascii);
  expect_parse_error(d.file("list-ascii.ply"));
  // A million vertices declared over a few bytes.
  write_text(d.file("count.ply"), "ply\nformat ascii 1.0\nelement vertex 1000000\nproperty float x\n"
                                  "property float y\nproperty float z\nend_header\n0 0 0\n");
  expect_parse_error(d.file("count.ply"));
}

// ---- Volumes ------------------------------------------------------------------------------------------------

// A header claiming 2^31 samples over a few bytes was refused only after the 8 GB grid was allocated.
TEST(FuzzRegression, NrrdSizesBeyondTheDataAreRefusedBeforeAllocating) {
  TempDir d;
  write_text(d.file("big.nrrd"),
             "NRRD0004\ntype: float\ndimension: 3\nsizes: 1290 1290 1290\nendian: little\nencoding: raw\n\n12345678");
  EXPECT_THROW(read_nrrd(d.file("big.nrrd")), IoError);
  write_text(d.file("big-ascii.nrrd"),
             "NRRD0004\ntype: float\ndimension: 3\nsizes: 1290 1290 1290\nencoding: ascii\n\n1 2 3 4\n");
  EXPECT_THROW(read_nrrd(d.file("big-ascii.nrrd")), IoError);
  write_text(d.file("layout.raw"), "12345678");
  RawLayout layout;
  layout.dims = {1290, 1290, 1290};
  EXPECT_THROW(read_raw(d.file("layout.raw"), layout), IoError);
}

// A detached header may name any path; a device never ends.
TEST(FuzzRegression, NrrdDataFileThatIsADeviceIsRefused) {
  TempDir d;
  write_text(d.file("zero.nhdr"),
             "NRRD0004\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\ndata file: /dev/zero\n");
  try {
    (void)read_nrrd(d.file("zero.nhdr"));
    FAIL() << "read";
  } catch (const IoError& e) {
    EXPECT_EQ(e.kind(), IoError::Kind::kUnreadable) << e.what();
    EXPECT_NE(std::string(e.what()).find("/dev/zero"), std::string::npos) << e.what();
  }
}

// The segment-then-decimate fuzz target's own decoder, replayed on a seed: the format the regressions below
// use when that target finds something.
TEST(FuzzRegression, SegmentDecimateInputDecodes) {
  const MeshArrays cube = to_arrays(make_sparse_cube().mesh);
  const std::vector<uint8_t> bytes = fuzz::encode_mesh_input(cube, 0x49, 0x41, 0x3f, 0x13);
  fuzz::MeshInput in;
  ASSERT_TRUE(fuzz::decode_mesh_input(bytes.data(), bytes.size(), in));
  EXPECT_EQ(in.arrays.positions, cube.positions);
  EXPECT_EQ(in.arrays.triangles, cube.triangles);
  EXPECT_EQ(in.segment.height, HeightKind::kTotal);
  EXPECT_EQ(in.segment.graph, GraphKind::kEdge);
  EXPECT_EQ(in.decimate.policy, BoundaryPolicy::kPreserve);
  EXPECT_EQ(in.decimate.placement, Placement::kEndpoint);
  EXPECT_EQ(in.segment.regions, 3);
}

}  // namespace
}  // namespace basin
