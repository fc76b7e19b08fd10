// Loading, validation and atomic saving: every bad file gives a typed IoError naming it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

IoError::Kind load_error(const std::string& path) {
  try {
    load_mesh(path);
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << "message must name the file: " << e.what();
    EXPECT_EQ(e.path(), path);
    return e.kind();
  }
  ADD_FAILURE() << path << " loaded without error";
  return IoError::Kind::kWrite;
}

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

TEST(Io, BadFilesGiveTypedErrors) {
  test::TempDir d;
  using K = IoError::Kind;
  EXPECT_EQ(load_error(d.file("missing.obj")), K::kNotFound);
  EXPECT_EQ(load_error(d.path.string()), K::kUnreadable);  // a directory
  test::write_text(d.file("mesh.xyz"), kTriangleObj);
  EXPECT_EQ(load_error(d.file("mesh.xyz")), K::kUnknownFormat);
  test::write_text(d.file("noext"), kTriangleObj);
  EXPECT_EQ(load_error(d.file("noext")), K::kUnknownFormat);
  test::write_text(d.file("empty.obj"), "");
  EXPECT_EQ(load_error(d.file("empty.obj")), K::kEmpty);
  test::write_text(d.file("nofaces.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\n");
  EXPECT_EQ(load_error(d.file("nofaces.obj")), K::kEmpty);
  test::write_text(d.file("nan.obj"), "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(load_error(d.file("nan.obj")), K::kBadCoordinates);
  test::write_text(d.file("inf.off"), "OFF\n3 1 0\n0 0 0\n1 inf 0\n0 1 0\n3 0 1 2\n");
  EXPECT_EQ(load_error(d.file("inf.off")), K::kBadCoordinates);
  test::write_text(d.file("index.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n");
  EXPECT_EQ(load_error(d.file("index.obj")), K::kBadIndex);
  test::write_text(d.file("index.off"), "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n");
  EXPECT_EQ(load_error(d.file("index.off")), K::kBadIndex);
  test::write_text(d.file("garbage.ply"), "this is not a ply file at all\n\x01\x02\x03");
  EXPECT_EQ(load_error(d.file("garbage.ply")), K::kParse);
  test::write_text(d.file("garbage.off"), "not an off\n");
  EXPECT_EQ(load_error(d.file("garbage.off")), K::kParse);
}

TEST(Io, TruncatedFilesAreRefused) {
  test::TempDir d;
  using K = IoError::Kind;
  const Shape cube = make_cube();
  for (const char* ext : {"off", "ply", "stl", "obj"}) {
    for (bool binary : {false, true}) {
      if (binary && std::string(ext) != "ply" && std::string(ext) != "stl") continue;
      const std::string whole = d.file(std::string("whole") + (binary ? "-bin." : ".") + ext);
      SaveOptions so;
      so.binary = binary;
      save_mesh(cube.mesh, whole, so);
      ASSERT_NO_THROW(load_mesh(whole)) << whole;
      const auto size = std::filesystem::file_size(whole);
      const std::string cut = d.file(std::string("cut") + (binary ? "-bin." : ".") + ext);
      std::filesystem::copy_file(whole, cut, std::filesystem::copy_options::overwrite_existing);
      std::filesystem::resize_file(cut, size * 2 / 3);
      if (std::string(ext) == "obj") {
        // OBJ declares no counts: a cut file loads as fewer faces (or a partial line is reported).
        try {
          const LoadedMesh m = load_mesh(cut);
          EXPECT_LT(m.mesh.n_faces(), cube.mesh.n_faces());
        } catch (const IoError&) {
        }
        continue;
      }
      EXPECT_EQ(load_error(cut), K::kParse) << cut;
    }
  }
}

TEST(Io, ProblemsAreCountedNotHidden) {
  test::TempDir d;
  // Face 3 is a third face on edge 1-2 (non-manifold: kept on copies of its vertices), face 4 repeats a
  // corner, vertex 6 duplicates vertex 1, vertices 6 and 7 are used by no face.
  test::write_text(d.file("messy.obj"),
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 5 5 5\nv 0 0 0\n"
                   "f 1 2 3\nf 2 1 4\nf 1 2 5\nf 1 1 2\n");
  const LoadedMesh m = load_mesh(d.file("messy.obj"));
  EXPECT_EQ(m.report.vertices_read, 7u);
  EXPECT_EQ(m.report.nonmanifold_faces, 0u);
  EXPECT_EQ(m.report.faces_kept_apart, 1u);
  EXPECT_EQ(m.report.degenerate_faces, 1u);
  EXPECT_EQ(m.report.duplicate_vertices, 1u);
  EXPECT_EQ(m.report.isolated_vertices, 2u);  // 6 and 7 never had a face; 5 is the kept face's own
  EXPECT_EQ(m.mesh.n_faces(), 3u);
  // The file's vertices keep their order (labels can be written in the file's order); the kept face has
  // copies of vertices 1 and 2 after them.
  EXPECT_EQ(m.mesh.n_vertices(), 9u);
  EXPECT_EQ(test::faces_of(m.mesh).back(), (std::array<int, 3>{7, 8, 4}));
  EXPECT_FALSE(m.report.warnings().empty());

  LoadOptions weld;
  weld.weld = true;
  const LoadedMesh w = load_mesh(d.file("messy.obj"), weld);
  // Welding merges vertex 7 into vertex 1 and drops unused vertex 6; vertex 5 stays, the third face's.
  EXPECT_EQ(w.mesh.n_vertices(), 7u);
  EXPECT_EQ(w.report.welded_vertices, 2u);
  EXPECT_EQ(w.report.isolated_vertices, 0u);
  LoadOptions drop;
  drop.keep_refused_faces = false;
  const LoadedMesh dropped = load_mesh(d.file("messy.obj"), drop);
  EXPECT_EQ(dropped.report.nonmanifold_faces, 1u);
  EXPECT_EQ(dropped.report.faces_kept_apart, 0u);
  EXPECT_EQ(dropped.mesh.n_faces(), 2u);
  EXPECT_EQ(dropped.mesh.n_vertices(), 7u);
}

TEST(Io, PolygonsAreTriangulatedAndCounted) {
  test::TempDir d;
  test::write_text(d.file("quad.off"), "OFF\n4 1 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n4 0 1 2 3\n");
  const LoadedMesh m = load_mesh(d.file("quad.off"));
  EXPECT_EQ(m.mesh.n_faces(), 2u);
  EXPECT_EQ(m.report.polygons_triangulated, 1u);
}

// A Windows editor writes a UTF-8 byte-order mark at the start of a text file. Glued to the first keyword it
// made the OBJ reader drop that line (`v 9 9 9` gone: every face then joined the wrong vertices, with no error),
// a material library lose its first material, and the OFF and PLY headers, label files and batch manifests
// fail: each reads as if the mark were not there.
TEST(Io, AUtf8ByteOrderMarkIsNoPartOfTheFirstLine) {
  test::TempDir d;
  const std::string bom = "\xEF\xBB\xBF";
  test::write_text(d.file("m.obj"), bom + "v 9 9 9\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 2 4 3\nf 2 3 5\nf 2 5 4\nf 3 4 5\n"
                                   "mtllib m.mtl\nusemtl red\n");
  test::write_text(d.file("m.mtl"), bom + "newmtl red\nKd 1 0 0\n");
  const LoadedMesh obj = load_mesh(d.file("m.obj"));
  EXPECT_EQ(obj.mesh.n_vertices(), 5u);
  EXPECT_EQ(obj.mesh.point(Mesh::VertexHandle(0)), Vec3(9, 9, 9));
  EXPECT_EQ(obj.report.isolated_vertices, 1u);
  ASSERT_EQ(obj.materials.size(), 1u);
  EXPECT_EQ(obj.materials[0].base_color[1], 0.0) << "the library's first material, red, was read";
  EXPECT_TRUE(obj.report.missing_files.empty());
  test::write_text(d.file("m.off"), bom + "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_EQ(load_mesh(d.file("m.off")).mesh.n_faces(), 4u);
  test::write_text(d.file("m.ply"), bom + "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 4\nproperty list uchar int vertex_indices\n"
                                   "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n");
  EXPECT_EQ(load_mesh(d.file("m.ply")).mesh.n_faces(), 4u);
  test::write_text(d.file("labels.txt"), bom + "3\n1\n");
  EXPECT_EQ(read_labels(d.file("labels.txt")), (std::vector<int>{3, 1}));
}

// A coordinate beyond float range (1e39 reads as a double) was written as inf by every format that stores
// 32-bit floats, a file basin then refused: those refuse it before writing, naming the vertex; PLY and text
// OFF store the coordinates as doubles then, and OBJ keeps them as it keeps every double.
TEST(Io, CoordinatesBeyondFloatRangeAreNotWrittenAsInfinity) {
  test::TempDir d;
  test::write_text(d.file("big.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1e39\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const LoadedMesh m = load_mesh(d.file("big.obj"));
  SaveOptions binary;
  binary.binary = true;
  for (const char* ext : {"glb", "gltf", "off", "stl"}) {
    const std::string out = d.file(std::string("out.") + ext);
    try {
      save_mesh(m.mesh, out, std::string(ext) == "off" ? binary : SaveOptions{});
      ADD_FAILURE() << ext << " written";
    } catch (const IoError& e) {
      EXPECT_EQ(e.kind(), IoError::Kind::kBadCoordinates) << ext;
      EXPECT_NE(std::string(e.what()).find("vertex 3 has a coordinate (1e+39) beyond the 32-bit floats"),
                std::string::npos)
          << e.what();
      EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos) << "one line: " << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(out)) << ext;
  }
  for (const auto& [ext, o] :
       {std::pair<const char*, SaveOptions>{"obj", {}}, {"ply", {}}, {"ply", binary}, {"off", {}}}) {
    const std::string out = d.file(std::string("out.") + ext);
    save_mesh(m.mesh, out, o);
    EXPECT_EQ(load_mesh(out).mesh.point(Mesh::VertexHandle(3))[2], 1e39) << ext << " binary " << o.binary;
  }
}

// A mesh far below a float's range (a cube of side 1e-200) was written as zeros, every vertex at the origin,
// by every format but OBJ: PLY and text OFF store it as doubles, the float-only formats refuse it, naming the
// vertex and the formats that keep it. A coordinate below the range in a mesh many times its size (1e-40
// beside 1) is no loss as a float, and stays one.
TEST(Io, CoordinatesBelowFloatRangeAreNotWrittenAsZeros) {
  test::TempDir d;
  Mesh tiny = make_cube().mesh;
  for (auto v : tiny.vertices()) tiny.set_point(v, tiny.point(v) * 1e-200);
  SaveOptions binary;
  binary.binary = true;
  for (const char* ext : {"glb", "gltf", "off", "stl"}) {
    const std::string out = d.file(std::string("tiny.") + ext);
    try {
      save_mesh(tiny, out, std::string(ext) == "off" ? binary : SaveOptions{});
      ADD_FAILURE() << ext << " written";
    } catch (const IoError& e) {
      const std::string what = e.what();
      EXPECT_EQ(e.kind(), IoError::Kind::kBadCoordinates) << ext;
      EXPECT_NE(what.find(out), std::string::npos) << "names the file: " << what;
      EXPECT_NE(what.find("below the range of the 32-bit floats"), std::string::npos) << what;
      EXPECT_NE(what.find("a .ply, .obj or text .off output keeps it"), std::string::npos) << what;
      EXPECT_EQ(what.find('\n'), std::string::npos) << "one line: " << what;
    }
    EXPECT_FALSE(std::filesystem::exists(out)) << ext;
  }
  for (const auto& [ext, o] :
       {std::pair<const char*, SaveOptions>{"obj", {}}, {"ply", {}}, {"ply", binary}, {"off", {}}}) {
    const std::string out = d.file(std::string("tiny.") + ext);
    save_mesh(tiny, out, o);
    const Mesh back = load_mesh(out).mesh;
    ASSERT_EQ(back.n_vertices(), tiny.n_vertices()) << ext;
    for (auto v : tiny.vertices()) {
      EXPECT_EQ(back.point(v), tiny.point(v)) << ext << " binary " << o.binary << ": vertex " << v.idx();
    }
  }
  Mesh unit = make_cube().mesh;
  const Vec3 p = unit.point(Mesh::VertexHandle(0));
  unit.set_point(Mesh::VertexHandle(0), Vec3(1e-40, p[1], p[2]));
  save_mesh(unit, d.file("unit.ply"));
  EXPECT_NE(test::read_text(d.file("unit.ply")).find("property float x"), std::string::npos);
  save_mesh(unit, d.file("unit.stl"));
  EXPECT_EQ(load_mesh(d.file("unit.stl")).mesh.n_faces(), unit.n_faces());
}

TEST(Io, RoundTripEveryFormat) {
  test::TempDir d;
  ShapeOptions o;
  o.density = 6;
  o.irregular = true;
  const Shape s = make_cad_part(o);
  for (const char* ext : {"obj", "off", "ply", "stl"}) {
    const std::string p = d.file(std::string("part.") + ext);
    save_mesh(s.mesh, p);
    const LoadedMesh m = load_mesh(p, [&] {
      LoadOptions lo;
      lo.weld = std::string(ext) == "stl";  // STL stores triangles, not shared vertices
      return lo;
    }());
    EXPECT_EQ(m.mesh.n_faces(), s.mesh.n_faces()) << ext;
    EXPECT_EQ(m.mesh.n_vertices(), s.mesh.n_vertices()) << ext;
    EXPECT_EQ(m.report.nonmanifold_faces, 0u) << ext;
  }
}

// A file named as another format than its bytes are (a GLB renamed .obj, a binary STL saved as .off) gave the
// named reader's error, which said nothing of what the file is. Whatever the bytes clearly are is read, with
// a warning that says so; the report's format is the content's.
TEST(Io, AFileNamedAsAnotherFormatIsReadAsItsContent) {
  test::TempDir d;
  const Mesh cube = make_cube(test::irregular(3, 7)).mesh;
  struct Written {
    std::string format, file;
  };
  std::vector<Written> written;
  for (const char* format : {"obj", "off", "ply", "stl", "gltf", "glb"}) {
    for (const bool binary : {false, true}) {
      const std::string f = format;
      if (binary && f != "ply" && f != "stl") continue;
      SaveOptions so;
      so.binary = binary;
      const std::string file = d.file(std::string(binary ? "bin-" : "text-") + format + "/cube." + format);
      std::filesystem::create_directories(std::filesystem::path(file).parent_path());
      save_mesh(cube, file, so);
      written.push_back({f, file});
    }
  }
  auto upper = [](std::string s) {
    for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
  };
  LoadOptions weld;
  weld.weld = true;  // STL stores triangles, not shared vertices: every file welded to compare them
  for (const Written& w : written) {
    const LoadedMesh right = load_mesh(w.file, weld);
    EXPECT_EQ(right.report.format, w.format);
    EXPECT_EQ(right.report.named_format, "") << w.file;
    for (const char* name : {"obj", "off", "ply", "stl", "gltf", "glb"}) {
      if (w.format == name) continue;
      const std::string renamed = std::filesystem::path(w.file).replace_extension(name).string();
      std::filesystem::copy_file(w.file, renamed, std::filesystem::copy_options::overwrite_existing);
      const LoadedMesh m = load_mesh(renamed, weld);
      if (w.format.rfind("gl", 0) == 0 && std::string(name).rfind("gl", 0) == 0) {
        // glTF's reader tells JSON from binary by the bytes, whichever the name: nothing to warn of.
        EXPECT_EQ(m.report.format, name) << renamed;
        EXPECT_EQ(m.report.named_format, "") << renamed;
        EXPECT_EQ(m.mesh.n_faces(), right.mesh.n_faces()) << renamed;
        continue;
      }
      EXPECT_EQ(m.report.format, w.format) << renamed;
      EXPECT_EQ(m.report.named_format, name) << renamed;
      EXPECT_EQ(m.mesh.n_faces(), right.mesh.n_faces()) << renamed;
      EXPECT_EQ(m.mesh.n_vertices(), right.mesh.n_vertices()) << renamed;
      const std::vector<std::string> warnings = m.report.warnings();
      ASSERT_FALSE(warnings.empty()) << renamed;
      EXPECT_EQ(warnings[0], "content is " + upper(w.format) + ", not " + upper(name) +
                                 " as its name says: read as " + upper(w.format));
    }
  }
  // A name of no format: refused as before, with what the content is.
  std::filesystem::copy_file(written[2].file, d.file("cube.xyz"));
  try {
    load_mesh(d.file("cube.xyz"));
    ADD_FAILURE() << "cube.xyz loaded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.kind(), IoError::Kind::kUnknownFormat);
    EXPECT_NE(std::string(e.what()).find("; its content is PLY: name it .ply"), std::string::npos)
        << e.what();
  }
  // Bytes that are no format clearly get the named reader's own error.
  test::write_text(d.file("words.ply"), "neither ply nor anything\n");
  EXPECT_EQ(load_error(d.file("words.ply")), IoError::Kind::kParse);
}

// A NaN corner in a binary STL came out at (0, 0, 0), exit 0, with a warning about faces wound against
// their neighbours; in an ASCII STL the mesh was "a point cloud". Both are refused, naming where.
TEST(Io, StlWithANanCornerIsRefusedNamingIt) {
  test::TempDir d;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::string bytes(80, ' ');
  const uint32_t n = 2;
  bytes.append(reinterpret_cast<const char*>(&n), 4);
  const float tris[2][12] = {{0, 0, 1, 0, 0, 0, 1, 0, 0, 1, 1, 0}, {0, 0, 1, 0, 0, 0, 1, 1, 0, nan, 1, 0}};
  for (const auto& t : tris) {
    bytes.append(reinterpret_cast<const char*>(t), sizeof t);
    bytes.append(2, '\0');
  }
  const std::string bin = d.file("nan-bin.stl");
  test::write_text(bin, bytes);
  const std::string ascii = d.file("nan.stl");
  test::write_text(ascii,
                   "solid nan\n facet normal 0 0 1\n  outer loop\n"
                   "   vertex 0 0 0\n   vertex 1 0 0\n   vertex nan 1 0\n"
                   "  endloop\n endfacet\nendsolid nan\n");
  for (const auto& [path, where] : {std::pair<std::string, std::string>{bin, "triangle 1: corner 2"},
                                    std::pair<std::string, std::string>{ascii, "line 6"}}) {
    try {
      load_mesh(path);
      ADD_FAILURE() << path << " loaded";
    } catch (const IoError& e) {
      EXPECT_NE(std::string(e.what()).find(": " + where), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("NaN or infinite"), std::string::npos) << e.what();
    }
  }
}

// A CAD program writes each STL triangle's corners from the triangle's own computation: the corner two faces
// share can come out 1e-17 apart (here beside 0), which left apart is a crack through the part.
TEST(Io, StlCornersAtTheSamePlaceAreJoined) {
  test::TempDir d;
  const std::string p = d.file("crack.stl");
  test::write_text(p,
                   "solid crack\n"
                   " facet normal 0 0 1\n  outer loop\n"
                   "   vertex 0 0 0\n   vertex 1 0 0\n   vertex 1 1 0\n"
                   "  endloop\n endfacet\n"
                   " facet normal 0 0 1\n  outer loop\n"
                   "   vertex 1e-17 -1e-17 0\n   vertex 1 1 0\n   vertex 0 1 0\n"
                   "  endloop\n endfacet\n"
                   "endsolid crack\n");
  const LoadedMesh joined = load_mesh(p);
  EXPECT_EQ(joined.mesh.n_vertices(), 4u);
  EXPECT_EQ(joined.report.stl_joined_vertices, 1u);
  EXPECT_EQ(joined.report.welded_vertices, 0u);
  size_t borders = 0;
  for (auto e : joined.mesh.edges()) borders += joined.mesh.is_boundary(e);
  EXPECT_EQ(borders, 4u);  // the square's outline; the diagonal is shared
  const auto said = joined.report.warnings();
  EXPECT_TRUE(std::any_of(said.begin(), said.end(),
                          [](const std::string& w) { return w.find("STL corners joined") != std::string::npos; }));

  LoadOptions apart;
  apart.stl_join_tolerance = 0;  // as OpenMesh's reader gives them: identical positions only
  const LoadedMesh cracked = load_mesh(p, apart);
  EXPECT_EQ(cracked.mesh.n_vertices(), 5u);
  EXPECT_EQ(cracked.report.stl_joined_vertices, 0u);

  // Corners that differ by more than the tolerance stay apart, and other formats are read as written.
  LoadOptions tight;
  tight.stl_join_tolerance = 1e-20;
  EXPECT_EQ(load_mesh(p, tight).mesh.n_vertices(), 5u);
  const std::string off = d.file("crack.off");
  test::write_text(off, "OFF\n5 2 0\n0 0 0\n1 0 0\n1 1 0\n1e-17 -1e-17 0\n0 1 0\n3 0 1 2\n3 3 2 4\n");
  EXPECT_EQ(load_mesh(off).mesh.n_vertices(), 5u);
}

TEST(Io, SaveIsAtomicAndLeavesNoTemporaryFiles) {
  test::TempDir d;
  const Shape s = make_cube();
  const std::string p = d.file("cube.ply");
  std::vector<Rgb> colours(s.mesh.n_faces(), Rgb{10, 20, 30});
  SaveOptions so;
  so.face_colors = &colours;
  save_mesh(s.mesh, p, so);
  save_mesh(s.mesh, p, so);  // replacing an existing file works
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d.path)) {
    ++files;
    EXPECT_EQ(e.path().filename().string(), "cube.ply");
  }
  EXPECT_EQ(files, 1);
  EXPECT_THROW(save_mesh(s.mesh, d.file("no/such/dir/cube.ply")), IoError);
  EXPECT_THROW(save_mesh(s.mesh, d.file("cube.xyz")), IoError);
  for (const auto& e : std::filesystem::directory_iterator(d.path)) EXPECT_EQ(e.path().filename().string(), "cube.ply");
}

TEST(Io, Labels) {
  test::TempDir d;
  write_labels(d.file("l.txt"), {0, 3, -1, 7});
  EXPECT_EQ(read_labels(d.file("l.txt")), (std::vector<int>{0, 3, -1, 7}));
  test::write_text(d.file("bad.txt"), "1\n2\nthree\n");
  EXPECT_THROW(read_labels(d.file("bad.txt")), IoError);
  EXPECT_THROW(read_labels(d.file("none.txt")), IoError);
}

TEST(Io, ArraysRoundTripAndValidation) {
  MeshArrays a;
  a.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  a.triangles = {0, 1, 2, 1, 3, 2};
  const Mesh m = from_arrays(a);
  const MeshArrays b = to_arrays(m);
  EXPECT_EQ(b.positions, a.positions);
  EXPECT_EQ(b.triangles.size(), a.triangles.size());
  MeshArrays bad = a;
  bad.triangles.push_back(0);
  EXPECT_THROW(from_arrays(bad), MeshError);
  bad = a;
  bad.triangles[4] = 9;
  EXPECT_THROW(from_arrays(bad), MeshError);
  bad = a;
  bad.positions[4] = std::nan("");
  EXPECT_THROW(from_arrays(bad), MeshError);
}

TEST(Io, FacesWoundAgainstTheirNeighboursAreKeptApart) {
  test::TempDir d;
  // A fan of four triangles around vertex 0 (0-based) whose last two an exporter wound the other way: each
  // runs an edge in the direction its neighbour does (3->0, 0->1), which OpenMesh refuses. They are kept with
  // the file's winding, on copies of vertices 0, 1 and 3 (vertex 4 had no other face and is taken as it is),
  // and as one piece: between themselves they agree.
  test::write_text(d.file("flipped.obj"),
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv -1 0 0\nv 0 -1 0\n"
                   "f 1 2 3\nf 1 3 4\nf 1 5 4\nf 1 2 5\n");
  const LoadedMesh m = load_mesh(d.file("flipped.obj"));
  EXPECT_EQ(m.mesh.n_faces(), 4u);
  EXPECT_EQ(m.report.nonmanifold_faces, 0u);
  EXPECT_EQ(m.report.faces_kept_apart, 2u);
  EXPECT_EQ(m.mesh.n_vertices(), 8u);
  EXPECT_EQ(m.report.vertex_copies, 3u);
  EXPECT_EQ(m.report.isolated_vertices, 0u);
  std::vector<double> nz;
  for (auto f : m.mesh.faces()) nz.push_back(m.mesh.calc_face_normal(f)[2]);
  EXPECT_EQ(nz, (std::vector<double>{1, 1, -1, -1}));
  // The two kept faces share their edge: one piece of two faces, with three border edges each side.
  size_t shared = 0;
  for (auto e : m.mesh.edges()) shared += !m.mesh.is_boundary(e);
  EXPECT_EQ(shared, 2u);  // 0-2 between the first two, copy-of-0 to 4 between the last two
}

TEST(Io, SkippedFacesAndPerFaceValues) {
  MeshArrays a;
  a.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0};
  // A square's two triangles, a degenerate face between them, and the first triangle again (its halfedges are
  // taken: OpenMesh refuses it as non-manifold).
  a.triangles = {0, 1, 2, 0, 0, 1, 1, 3, 2, 0, 1, 2};
  BuildReport r;
  const Mesh m = from_arrays(a, &r);
  EXPECT_EQ(m.n_faces(), 2u);
  EXPECT_EQ(r.degenerate_faces, 1u);
  EXPECT_EQ(r.nonmanifold_faces, 1u);
  EXPECT_EQ(r.skipped_faces, (std::vector<int32_t>{1, 3}));
  EXPECT_EQ(values_of_added_faces({10, 11, 12, 13}, r), (std::vector<int32_t>{10, 12}));
  EXPECT_EQ(values_of_input_faces({7, 8}, r), (std::vector<int32_t>{7, -1, 8, -1}));
  EXPECT_EQ(values_of_input_faces({7, 8}, r, 99), (std::vector<int32_t>{7, 99, 8, 99}));
  EXPECT_THROW(values_of_added_faces({1, 2}, r), MeshError);       // one per input face
  EXPECT_THROW(values_of_input_faces({1, 2, 3, 4}, r), MeshError); // one per mesh face
  // The report is reset by each call.
  a.triangles = {0, 1, 2, 1, 3, 2};
  from_arrays(a, &r);
  EXPECT_TRUE(r.skipped_faces.empty());
}

TEST(Io, SharedMeshesLoadClean) {
  BASIN_REQUIRE_SHARED_MESH(fandisk, "fandisk.obj");
  const LoadedMesh m = load_mesh(fandisk);
  EXPECT_EQ(m.mesh.n_faces(), 12946u);
  EXPECT_EQ(m.mesh.n_vertices(), 6475u);
  EXPECT_TRUE(m.report.warnings().empty());
  BASIN_REQUIRE_SHARED_MESH(bunny, "stanford-bunny.obj");
  const LoadedMesh b = load_mesh(bunny);
  EXPECT_EQ(b.report.isolated_vertices, 1113u);  // SOURCES.md: 35,947 vertices, 34,834 used
  EXPECT_EQ(b.mesh.n_faces(), 69451u);
}

}  // namespace
}  // namespace basin
