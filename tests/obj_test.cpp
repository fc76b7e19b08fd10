// Our OBJ reader: every face-corner form, negative and forward indices, polygons, comments, continued lines,
// usemtl labels, errors that name file and line; and the same mesh as OpenMesh's reader gives on valid files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "io_test_helpers.hpp"
#include "process_helpers.hpp"

namespace basin {
namespace {

using test::load_text;

std::string error_of(const test::TempDir& d, const std::string& text, IoError::Kind expected) {
  return test::error_of(d, "bad.obj", text, expected);
}

const char* kQuadVertices = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n";

TEST(Obj, EveryCornerFormGivesTheSameFaces) {
  test::TempDir d;
  const std::string tex = "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n", nrm = "vn 0 0 1\n";
  const std::vector<std::string> faces = {"f 1 2 3\nf 1 3 4\n", "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\n",
                                          "f 1//1 2//1 3//1\nf 1//1 3//1 4//1\n",
                                          "f 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n"};
  for (size_t i = 0; i < faces.size(); ++i) {
    const std::string& f = faces[i];
    const LoadedMesh m = load_text(d, "forms.obj", kQuadVertices + tex + nrm + f);
    EXPECT_EQ(test::faces_of(m.mesh), (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}})) << f;
    // The references a form has are carried as attributes (v flipped, as glTF has it); unused lines reported.
    const bool has_vt = i == 1 || i == 3, has_vn = i == 2 || i == 3;
    EXPECT_EQ(m.attributes.channel("TEXCOORD_0") != nullptr, has_vt) << f;
    EXPECT_EQ(m.attributes.channel("NORMAL") != nullptr, has_vn) << f;
    if (!has_vt && !has_vn) {
      EXPECT_EQ(m.report.not_carried.at("OBJ texture coordinates no face uses (vt lines)"), 4u);
      EXPECT_EQ(m.report.not_carried.at("OBJ normals no face uses (vn lines)"), 1u);
    }
    if (has_vt) {
      const AttributeChannel& c = *m.attributes.channel("TEXCOORD_0");
      // Corner 2 of face 0 is vertex 3 of the file, vt 3 = (1, 1): v flipped to 0.
      const float* uv = m.attributes.wedge(m.attributes.corners[2]) + c.offset;
      EXPECT_FLOAT_EQ(uv[0], 1.0f);
      EXPECT_FLOAT_EQ(uv[1], 0.0f);
    }
  }
}

TEST(Obj, AttributesAndMaterialLibrariesGoThroughAnObjOutput) {
  test::TempDir in_dir, out_dir;
  test::write_text(in_dir.file("skin.mtl"), "newmtl painted\nKd 1 1 1\nmap_Kd my texture.png\n");
  test::write_text(in_dir.file("my texture.png"), "not really a png");
  const LoadedMesh m = load_text(in_dir, "textured.obj",
                                 std::string("mtllib skin.mtl\n") + kQuadVertices + "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\nvn 0 0 1\n"
                                 "usemtl painted\nf 1/1/1 2/2/1 3/3/1\nf 1/1/1 3/3/1 4/4/1\n");
  ASSERT_EQ(m.material_libraries.size(), 1u);
  SaveOptions so;
  so.attributes = &m.attributes;
  so.material_libraries = &m.material_libraries;
  so.face_labels = &m.face_materials;
  so.materials = &m.materials;
  const std::string out = out_dir.file("low.obj");
  save_mesh(m.mesh, out, so);
  EXPECT_TRUE(std::filesystem::exists(out_dir.file("skin.mtl")));
  EXPECT_TRUE(std::filesystem::exists(out_dir.file("my texture.png")));
  const LoadedMesh back = load_mesh(out);
  ASSERT_EQ(back.attributes.stride, m.attributes.stride);
  EXPECT_EQ(back.materials.size(), 1u);
  EXPECT_EQ(back.materials[0].name, "painted");
  for (size_t c = 0; c < back.attributes.corners.size(); ++c) {
    const float* a = back.attributes.wedge(back.attributes.corners[c]);
    const float* b = m.attributes.wedge(m.attributes.corners[c]);
    for (int k = 0; k < m.attributes.stride; ++k) EXPECT_FLOAT_EQ(a[k], b[k]);
  }
}

TEST(Obj, SideFilesOfTwoInputsWithTheSameNamesDoNotOverwriteEachOther) {
  // Two inputs in folders of their own, each with a skin.mtl and a wood.png of its own, written into one
  // folder (as a batch does): the second's library and texture go under its output's stem, its library names
  // that texture, and the first's files are left as they were. Written again, the same files are reused.
  test::TempDir a_dir, b_dir, out_dir;
  for (auto* d : {&a_dir, &b_dir}) {
    const std::string who = d == &a_dir ? "a" : "b";
    test::write_text(d->file("skin.mtl"), "newmtl " + who + "-paint\nmap_Kd wood.png\n");
    test::write_text(d->file("wood.png"), "the wood of " + who);
  }
  auto save_as = [&](test::TempDir& d, const std::string& name) {
    const LoadedMesh m = load_text(d, "m.obj", std::string("mtllib skin.mtl\n") + kQuadVertices +
                                                   "vt 0 0\nusemtl x\nf 1/1 2/1 3/1\n");
    SaveOptions so;
    so.attributes = &m.attributes;
    so.material_libraries = &m.material_libraries;
    save_mesh(m.mesh, out_dir.file(name), so);
  };
  save_as(a_dir, "m.obj");
  save_as(b_dir, "m-2.obj");
  save_as(b_dir, "m-2.obj");
  EXPECT_EQ(test::read_text(out_dir.file("skin.mtl")), "newmtl a-paint\nmap_Kd wood.png\n");
  EXPECT_EQ(test::read_text(out_dir.file("wood.png")), "the wood of a");
  EXPECT_EQ(test::read_text(out_dir.file("m-2_skin.mtl")), "newmtl b-paint\nmap_Kd m-2_wood.png\n");
  EXPECT_EQ(test::read_text(out_dir.file("m-2_wood.png")), "the wood of b");
  EXPECT_FALSE(std::filesystem::exists(out_dir.file("m-2_2_skin.mtl")));
  EXPECT_NE(test::read_text(out_dir.file("m-2.obj")).find("mtllib m-2_skin.mtl\n"), std::string::npos);
  const LoadedMesh back = load_mesh(out_dir.file("m-2.obj"));
  EXPECT_TRUE(back.report.missing_files.empty());
}

// The names of the regular files and folders in `dir`, sorted.
std::vector<std::string> entries_of(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir)) {
    out.push_back(std::filesystem::relative(e.path(), dir).generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(Obj, AFailedWriteLeavesNoSideFilesBehind) {
  // The library and textures an OBJ output copies beside itself are written only with it: where its rename
  // fails (a folder in the way) or a side file cannot be written (a file where a texture's folder goes),
  // those this write created are removed again, and what was there before is left as it was.
  test::TempDir in_dir;
  std::filesystem::create_directories(in_dir.path / "textures");
  test::write_text(in_dir.file("skin.mtl"), "newmtl a\nmap_Kd wood.png\nnewmtl b\nmap_Kd textures/b.png\n");
  test::write_text(in_dir.file("wood.png"), "wood");
  test::write_text(in_dir.file("textures/b.png"), "b");
  const LoadedMesh m = load_text(in_dir, "m.obj",
                                 std::string("mtllib skin.mtl\n") + kQuadVertices +
                                     "vt 0 0\nusemtl a\nf 1/1 2/1 3/1\nusemtl b\nf 1/1 3/1 4/1\n");
  SaveOptions so;
  so.attributes = &m.attributes;
  so.material_libraries = &m.material_libraries;
  so.face_labels = &m.face_materials;
  so.materials = &m.materials;
  auto expect_write_error = [&](const std::string& out) {
    try {
      save_mesh(m.mesh, out, so);
      ADD_FAILURE() << "written: " << out;
    } catch (const IoError& e) {
      EXPECT_EQ(e.kind(), IoError::Kind::kWrite) << e.what();
    }
  };
  {
    test::TempDir out_dir;
    std::filesystem::create_directories(out_dir.file("low.obj"));  // the rename fails
    test::write_text(out_dir.file("wood.png"), "wood");            // there before: the same bytes, reused
    expect_write_error(out_dir.file("low.obj"));
    EXPECT_EQ(entries_of(out_dir.file("")), (std::vector<std::string>{"low.obj", "wood.png"}));
    EXPECT_EQ(test::read_text(out_dir.file("wood.png")), "wood");
    // With the folder gone, the same write succeeds and writes them all.
    std::filesystem::remove(out_dir.file("low.obj"));
    save_mesh(m.mesh, out_dir.file("low.obj"), so);
    EXPECT_EQ(entries_of(out_dir.file("")),
              (std::vector<std::string>{"low.obj", "skin.mtl", "textures", "textures/b.png", "wood.png"}));
  }
  {
    test::TempDir out_dir;
    test::write_text(out_dir.file("textures"), "a file where the folder goes");
    expect_write_error(out_dir.file("low.obj"));  // wood.png is written before textures/b.png fails
    EXPECT_EQ(entries_of(out_dir.file("")), (std::vector<std::string>{"textures"}));
    EXPECT_EQ(test::read_text(out_dir.file("textures")), "a file where the folder goes");
  }
}

TEST(Obj, LibraryColoursGiveTheMaterialsTheirs) {
  // Kd and d (or Tr) of each material the faces use, for a glTF output's base colour factor; not metals.
  test::TempDir d;
  test::write_text(d.file("c.mtl"), "newmtl red paint\r\nKd 0.5 0.25 1\nd 0.5\nnewmtl glass\nKd 2 0 0\nTr 0.75\n");
  const LoadedMesh m = load_text(d, "c.obj", "mtllib c.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\n"
                                             "usemtl red paint\nf 1 2 3\nusemtl glass\nf 2 4 3\nusemtl none\nf 1 4 2\n");
  ASSERT_EQ(m.materials.size(), 3u);
  EXPECT_EQ(m.materials[0].base_color, (std::array<double, 4>{0.5, 0.25, 1, 0.5}));
  EXPECT_EQ(m.materials[1].base_color, (std::array<double, 4>{1, 0, 0, 0.25}));  // clamped; Tr is 1 - d
  EXPECT_EQ(m.materials[2].base_color, (std::array<double, 4>{1, 1, 1, 1}));     // not in the library
  for (const MaterialInfo& mi : m.materials) EXPECT_EQ(mi.metallic, 0.0);
}

TEST(Obj, SideFilesStayInTheOutputsFolderAndAreItsOwnWhenWrittenAgain) {
  // A texture up from its library's folder is written beside the output by its name (nothing outside the
  // output's folder is written), and an output written again after its input's library changed replaces the
  // files it named before instead of piling up renamed copies.
  test::TempDir d;
  std::filesystem::create_directories(d.file("src/m"));
  std::filesystem::create_directories(d.file("src/common"));
  std::filesystem::create_directories(d.file("out"));
  auto source = [&](const std::string& colour, const std::string& image) {
    test::write_text(d.file("src/m/mat.mtl"), "newmtl wood\nKd " + colour + "\nmap_Kd ../common/tex.png\n");
    test::write_text(d.file("src/common/tex.png"), image);
  };
  auto save = [&]() {
    const LoadedMesh m = load_text(d, "src/m/chair.obj", "mtllib mat.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n"
                                                         "usemtl wood\nf 1/1 2/1 3/1\n");
    SaveOptions so;
    so.attributes = &m.attributes;
    so.material_libraries = &m.material_libraries;
    save_mesh(m.mesh, d.file("out/chair.obj"), so);
  };
  source("1 0 0", "first");
  save();
  EXPECT_EQ(test::read_text(d.file("out/mat.mtl")), "newmtl wood\nKd 1 0 0\nmap_Kd tex.png\n");
  EXPECT_EQ(test::read_text(d.file("out/tex.png")), "first");
  EXPECT_FALSE(std::filesystem::exists(d.file("common")));
  source("0 1 0", "second");
  save();
  size_t files = 0;
  for (const auto& e : std::filesystem::directory_iterator(d.file("out"))) files += e.is_regular_file();
  EXPECT_EQ(files, 3u);  // chair.obj, mat.mtl, tex.png
  EXPECT_EQ(test::read_text(d.file("out/mat.mtl")), "newmtl wood\nKd 0 1 0\nmap_Kd tex.png\n");
  EXPECT_EQ(test::read_text(d.file("out/tex.png")), "second");
}

// A material library written on Windows (`.\wood.jpg`, a subfolder with a space in the name, `mtllib
// .\scene.mtl`, CRLF line ends) and a texture that is missing. The textures found are read (the base colour
// textures) and copied beside an OBJ output, whose library names them with '/'; the missing one is one
// warning line naming the library and the texture, and the mesh still loads and decimates.
TEST(Obj, WindowsSeparatorsInMaterialLibrariesAndMissingTextures) {
  test::TempDir in_dir, out_dir;
  std::filesystem::create_directories(in_dir.path / "textures");
  test::write_text(in_dir.file("scene.mtl"),
                   "newmtl wood\r\nKd 1 1 1\r\nmap_Kd .\\wood.jpg\r\n"
                   "newmtl skin\r\nmap_Kd -s 1 1 1 textures\\skin a.png\r\n"
                   "newmtl gone\r\nmap_Kd textures\\gone.png\r\n");
  test::write_text(in_dir.file("wood.jpg"), "wood bytes");
  test::write_text(in_dir.file("textures/skin a.png"), "skin bytes");
  // Per material a flat 4 x 4 grid of quads with vertices of its own, texture coordinates = position.
  constexpr int kN = 4;
  std::string obj = "mtllib .\\scene.mtl\n";
  for (int m = 0; m < 3; ++m) {
    for (int j = 0; j <= kN; ++j) {
      for (int i = 0; i <= kN; ++i) {
        obj += "v " + std::to_string(i + (kN + 1) * m) + " " + std::to_string(j) + " 0\n";
        obj += "vt " + std::to_string(i * 0.25) + " " + std::to_string(j * 0.25) + "\n";
      }
    }
  }
  const char* names[] = {"wood", "skin", "gone"};
  for (int m = 0; m < 3; ++m) {
    obj += std::string("usemtl ") + names[m] + "\n";
    auto at = [&](int i, int j) {
      const std::string k = std::to_string(m * (kN + 1) * (kN + 1) + j * (kN + 1) + i + 1);
      return " " + k + "/" + k;
    };
    for (int j = 0; j < kN; ++j) {
      for (int i = 0; i < kN; ++i)
        obj += "f" + at(i, j) + at(i + 1, j) + at(i + 1, j + 1) + at(i, j + 1) + "\n";
    }
  }
  const LoadedMesh m = load_text(in_dir, "scene.obj", obj);
  ASSERT_EQ(m.materials.size(), 3u);
  ASSERT_EQ(m.report.missing_files.size(), 1u);
  const std::string missing = m.report.missing_files[0];
  EXPECT_EQ(
      missing.rfind(
          in_dir.file("scene.mtl") + ": map_Kd texture textures\\gone.png (material gone) not found", 0),
      0u)
      << missing;
  const std::vector<EncodedImage> t = base_color_textures(m);
  ASSERT_EQ(t.size(), 3u);
  EXPECT_EQ(std::string(t[0].bytes.begin(), t[0].bytes.end()), "wood bytes");
  EXPECT_EQ(std::string(t[1].bytes.begin(), t[1].bytes.end()), "skin bytes");
  EXPECT_TRUE(t[2].bytes.empty());

  SaveOptions so;
  so.attributes = &m.attributes;
  so.material_libraries = &m.material_libraries;
  so.face_labels = &m.face_materials;
  so.materials = &m.materials;
  save_mesh(m.mesh, out_dir.file("copy.obj"), so);
  EXPECT_EQ(test::read_bytes(out_dir.file("wood.jpg")), "wood bytes");
  EXPECT_EQ(test::read_bytes(out_dir.file("textures/skin a.png")), "skin bytes");
  EXPECT_FALSE(std::filesystem::exists(out_dir.file("textures/gone.png")));
  EXPECT_EQ(test::read_bytes(out_dir.file("scene.mtl")),
            "newmtl wood\r\nKd 1 1 1\r\nmap_Kd ./wood.jpg\r\n"
            "newmtl skin\r\nmap_Kd -s 1 1 1 textures/skin a.png\r\n"
            "newmtl gone\r\nmap_Kd textures/gone.png\r\n");
  const LoadedMesh back = load_mesh(out_dir.file("copy.obj"));
  EXPECT_EQ(base_color_textures(back)[1].bytes, t[1].bytes);
  ASSERT_EQ(back.report.missing_files.size(), 1u);
  EXPECT_NE(back.report.missing_files[0].find("textures/gone.png (material gone) not found"),
            std::string::npos);

  // Through `basin decimate`: reduced, with one warning line for the missing texture.
  std::string err;
  ASSERT_EQ(
      test::run_cli("decimate " + in_dir.file("scene.obj") + " " + out_dir.file("low.obj") + " --ratio 0.5",
                    &err),
      0)
      << err;
  EXPECT_NE(err.find("warning: " + missing + "\n"), std::string::npos) << err;
  EXPECT_EQ(err.find("not found", err.find("not found") + 1), std::string::npos) << err;
  EXPECT_LT(load_mesh(out_dir.file("low.obj")).mesh.n_faces(), m.mesh.n_faces());

  // A library that is not there at all is a warning too.
  const LoadedMesh lone =
      load_text(in_dir, "lone.obj", std::string("mtllib nowhere.mtl\n") + kQuadVertices + "f 1 2 3\n");
  ASSERT_EQ(lone.report.missing_files.size(), 1u);
  EXPECT_NE(lone.report.missing_files[0].find(in_dir.file("nowhere.mtl") + " (mtllib) not found"),
            std::string::npos);
}

// What the load fuzzer found once: a file with attributes welds its copies of a position, and drops unused
// vertices, and the report counts every one (the vertices read are the mesh's plus those welded).
TEST(Obj, AttributesWeldCopiesAndCountThem) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, "copies.obj",
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 1 0 0\nv 1 1 0\nv 5 5 5\n"
                                 "vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1\n"
                                 "f 1/1 2/2 3/3\nf 1/1 3/3 4/4\nf 6/1 5/2 7/3\n");
  EXPECT_EQ(m.mesh.n_vertices(), 5u);
  EXPECT_EQ(m.mesh.n_vertices() + m.report.welded_vertices, m.report.vertices_read);
  EXPECT_EQ(m.attributes.corners.size(), 9u);
}

TEST(Obj, BadAttributeReferencesNameTheLine) {
  test::TempDir d;
  EXPECT_THROW(load_text(d, "vt-range.obj", std::string(kQuadVertices) + "vt 0 0\nf 1/1 2/2 3/1\n"), IoError);
  try {
    load_text(d, "vt-nan.obj", std::string(kQuadVertices) + "vt nan 0\nf 1/1 2/1 3/1\n");
    ADD_FAILURE() << "loaded";
  } catch (const IoError& e) {
    EXPECT_EQ(e.kind(), IoError::Kind::kBadCoordinates);
    EXPECT_NE(std::string(e.what()).find("line 5"), std::string::npos) << e.what();
  }
}

TEST(Obj, NegativeAndForwardIndices) {
  test::TempDir d;
  // -1 is the latest vertex read so far; a positive index may name a vertex defined further down.
  const LoadedMesh m = load_text(d, "rel.obj",
                                 "v 0 0 0\nv 1 0 0\nv 1 1 0\nf -3 -2 -1\nf 1 3 4\nv 0 1 0\nf -4 -2 -1\n");
  ASSERT_EQ(m.report.faces_read, 3u);
  // The third face repeats the second (the same corners in the same order): dropped as a duplicate, counted.
  EXPECT_EQ(m.report.duplicate_faces, 1u);
  EXPECT_EQ(m.report.nonmanifold_faces, 0u);
  EXPECT_EQ(test::faces_of(m.mesh), (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

TEST(Obj, PolygonsAreFansAndRepeatedCornersDropped) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, "poly.obj",
                                 "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\n"
                                 "f 1 2 3 4 5\n"  // a pentagon: 3 triangles
                                 "f 1 1 2\n"      // 2 distinct corners: dropped, counted
                                 "f\n");          // no corners at all
  EXPECT_EQ(test::faces_of(m.mesh), (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}, {0, 3, 4}}));
  EXPECT_EQ(m.report.polygons_triangulated, 1u);
  EXPECT_EQ(m.report.degenerate_faces, 2u);
  EXPECT_EQ(m.report.faces_read, 1u);
}

TEST(Obj, CommentsBlanksCrlfContinuationsAndSigns) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, "style.obj",
                                 "# a comment\r\n\r\n   \t\r\n"
                                 "o thing\r\ng group\r\ns 1\r\nmtllib none.mtl\r\n"
                                 "v +0 0 0 # inline comment\r\n"
                                 "v 1.0e0 0. -0\r\n"
                                 "v \\\r\n  .5 \\\n 1 0\r\n"  // continued twice
                                 "f 1 2 \\\n 3\n"
                                 "l 1 2\np 1\ncurv 0 1 1 2\n");
  ASSERT_EQ(m.mesh.n_vertices(), 3u);
  EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(2)), Vec3(0.5, 1, 0));
  EXPECT_EQ(test::faces_of(m.mesh), (std::vector<std::array<int, 3>>{{0, 1, 2}}));
  EXPECT_EQ(m.report.not_carried.at("OBJ line elements (l lines)"), 1u);
  EXPECT_EQ(m.report.not_carried.at("OBJ point elements (p lines)"), 1u);
  EXPECT_EQ(m.report.not_carried.size(), 3u);  // l, p and the curve
  bool reported = false;
  for (const auto& w : m.report.warnings()) reported |= w.find("OBJ line elements") != std::string::npos;
  EXPECT_TRUE(reported);
}

TEST(Obj, DoublePrecisionIsKept) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, "precise.obj",
                                 "v 0.1 0.2 0.30000000000000004\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(0)), Vec3(0.1, 0.2, 0.30000000000000004));
}

TEST(Obj, UsemtlGivesFaceMaterials) {
  test::TempDir d;
  const LoadedMesh m = load_text(d, "mtl.obj",
                                 std::string(kQuadVertices) + "v 0 0 1\n" + "f 2 1 5\nusemtl red\nf 1 2 3\n" +
                                     "usemtl  blue paint  # comment\nf 1 3 4\nusemtl red\nf 3 2 5 \n");
  EXPECT_EQ(m.face_materials, (std::vector<int32_t>{-1, 0, 1, 0}));
  ASSERT_EQ(m.materials.size(), 2u);
  // Faces refused on the way (a repeated face, a degenerate one) take their labels with them.
  const LoadedMesh r = load_text(d, "mtl-refused.obj",
                                 std::string(kQuadVertices) + "v 0 0 1\n" + "f 2 1 5\nusemtl red\nf 1 2 3\n" +
                                     "usemtl blue\nf 1 3 4\nf 1 2 3\nf 1 1 4\nusemtl red\nf 3 2 5\nf 4 5 1\n");
  EXPECT_EQ(r.report.duplicate_faces, 1u);
  EXPECT_EQ(r.report.degenerate_faces, 1u);
  EXPECT_EQ(r.face_materials, (std::vector<int32_t>{-1, 0, 1, 0, 0}));
  EXPECT_EQ(m.materials[0].name, "red");
  EXPECT_EQ(m.materials[1].name, "blue paint");
  const LoadedMesh plain = load_text(d, "plain.obj", std::string(kQuadVertices) + "f 1 2 3\n");
  EXPECT_TRUE(plain.face_materials.empty());
  EXPECT_TRUE(plain.materials.empty());
}

TEST(Obj, FacesWithoutAMaterialAfterOnesWithOneKeepHavingNone) {
  // usemtl holds until the next one, so a face without a material written after faces with one would take
  // theirs: the writer names kNoMaterialName there (assimp's default material, a name no library defines to
  // MeshLab and Blender), which reads back as no material. Faces keep their order.
  test::TempDir d;
  const LoadedMesh m =
      load_text(d, "strip.obj",
                std::string(kQuadVertices) +
                    "v 2 0 0\nv 2 1 0\nv 3 0 0\nf 1 2 3\nf 1 3 4\nf 2 5 6\nf 2 6 3\nf 5 7 6\n");
  std::vector<MaterialInfo> materials(2);
  materials[0].name = "red";
  materials[1].name = "blue";
  const std::vector<int32_t> labels = {-1, 0, -1, 1, -1};
  SaveOptions so;
  so.face_labels = &labels;
  so.materials = &materials;
  save_mesh(m.mesh, d.file("out.obj"), so);
  const std::string text = test::read_text(d.file("out.obj"));
  EXPECT_NE(text.find("f 1 2 3\nusemtl red\nf 1 3 4\nusemtl DefaultMaterial\nf 2 5 6\nusemtl blue\nf 2 6 3\n"
                      "usemtl DefaultMaterial\nf 5 7 6\n"),
            std::string::npos)
      << text;
  const LoadedMesh back = load_mesh(d.file("out.obj"));
  EXPECT_EQ(test::faces_of(back.mesh), test::faces_of(m.mesh));
  EXPECT_EQ(back.face_materials, labels);
  ASSERT_EQ(back.materials.size(), 2u);
  EXPECT_EQ(back.materials[0].name, "red");
  EXPECT_EQ(back.materials[1].name, "blue");
  for (const std::string& w : back.report.missing_files)
    EXPECT_EQ(w.find("DefaultMaterial"), std::string::npos) << w;
  // Faces all without one after the first: no material at all, as a file without usemtl.
  const std::vector<int32_t> first_only = {0, -1, -1, -1, -1};
  so.face_labels = &first_only;
  save_mesh(m.mesh, d.file("first.obj"), so);
  EXPECT_EQ(load_mesh(d.file("first.obj")).face_materials, first_only);
  // A library that defines a material of that name makes it one like any other.
  test::write_text(d.file("lib.mtl"), "newmtl DefaultMaterial\nKd 0 1 0\n");
  const LoadedMesh own = load_text(
      d, "own.obj", std::string("mtllib lib.mtl\n") + kQuadVertices + "usemtl DefaultMaterial\nf 1 2 3\n");
  ASSERT_EQ(own.materials.size(), 1u);
  EXPECT_EQ(own.face_materials, (std::vector<int32_t>{0}));
  EXPECT_EQ(own.materials[0].base_color, (std::array<double, 4>{0, 1, 0, 1}));
}

TEST(Obj, ObjectAndGroupNamesGoThroughAnObjOutput) {
  // o and g name each following face's part (a new object has no group, `g default` ends one); written again
  // where they change, they read back the same, faces in their order.
  test::TempDir d;
  const std::string faces =
      "f 1 2 3\no controller\ng trigger\nf 1 3 4\ng default\nf 2 5 6\no thumbstick\nf 2 6 3\n"
      "g stick top\nusemtl red\nf 5 7 6\n";
  const LoadedMesh m =
      load_text(d, "parts.obj", std::string(kQuadVertices) + "v 2 0 0\nv 2 1 0\nv 3 0 0\n" + faces);
  EXPECT_EQ(m.face_names, (std::vector<int32_t>{-1, 0, 1, 2, 3}));
  ASSERT_EQ(m.names.size(), 4u);
  EXPECT_EQ(m.names[0], (PartName{"controller", "trigger"}));
  EXPECT_EQ(m.names[1], (PartName{"controller", ""}));
  EXPECT_EQ(m.names[2], (PartName{"thumbstick", ""}));
  EXPECT_EQ(m.names[3], (PartName{"thumbstick", "stick top"}));
  test::save_with_names(m, d.file("out.obj"));
  const std::string text = test::read_text(d.file("out.obj"));
  EXPECT_NE(text.find(faces), std::string::npos) << text;
  const LoadedMesh back = load_mesh(d.file("out.obj"));
  EXPECT_EQ(test::faces_of(back.mesh), test::faces_of(m.mesh));
  EXPECT_EQ(back.face_names, m.face_names);
  EXPECT_EQ(back.names, m.names);
  EXPECT_EQ(back.face_materials, m.face_materials);
  // A face's material is named again after an o or g line, for readers that start a part with their default.
  const LoadedMesh two =
      load_text(d, "two.obj", std::string(kQuadVertices) + "usemtl red\nf 1 2 3\no a\nf 1 3 4\n");
  test::save_with_names(two, d.file("two-out.obj"));
  EXPECT_NE(test::read_text(d.file("two-out.obj")).find("usemtl red\nf 1 2 3\no a\nusemtl red\nf 1 3 4\n"),
            std::string::npos);
  // A file without o or g names nothing.
  const LoadedMesh plain = load_text(d, "plain.obj", std::string(kQuadVertices) + "s 1\nf 1 2 3\n");
  EXPECT_TRUE(plain.face_names.empty());
  EXPECT_TRUE(plain.names.empty());
}

TEST(Obj, BadLinesNameFileAndLine) {
  test::TempDir d;
  using K = IoError::Kind;
  const std::string v3 = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";
  EXPECT_NE(error_of(d, v3 + "v 1 2\nf 1 2 3\n", K::kParse).find("line 4: vertex has 2 coordinates"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "v 1 x 2\n", K::kParse).find("line 4: vertex coordinates cannot be read ('x')"),
            std::string::npos);
  EXPECT_NE(error_of(d, v3 + "v 1 2 3abc\n", K::kParse).find("line 4:"), std::string::npos);
  EXPECT_NE(error_of(d, "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n", K::kBadCoordinates).find("line 2:"),
            std::string::npos);
  EXPECT_NE(error_of(d, "v 0 0 -inf\n", K::kBadCoordinates).find("line 1:"), std::string::npos);
  EXPECT_NE(error_of(d, "v 0 0 1e999\n", K::kBadCoordinates).find("line 1:"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "f 1 2 x\n", K::kParse).find("line 4: face corner 'x'"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "f 1/x 2 3\n", K::kParse).find("line 4: face corner '1/x'"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "f 1// 2 3\n", K::kParse).find("line 4:"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "f 0 1 2\n", K::kBadIndex).find("line 4: vertex index 0"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "f -4 1 2\n", K::kBadIndex).find("line 4: relative vertex index -4"),
            std::string::npos);
  // A forward reference that no later vertex satisfies is reported at its line once the file is read.
  EXPECT_NE(error_of(d, v3 + "\nf 1 2 9\nv 1 1 1\n", K::kBadIndex).find("line 5: face uses vertex index 9 but the "
                                                                           "file has 4 vertices"),
            std::string::npos);
  EXPECT_NE(error_of(d, v3 + "f 1 2 99999999999\n", K::kBadIndex).find("line 4:"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "f 1 2 99999999999999999999999\n", K::kBadIndex).find("line 4:"), std::string::npos);
  // No faces: the error says what the file holds instead.
  EXPECT_NE(error_of(d, v3, K::kEmpty).find("mesh has no faces, only 3 vertices"), std::string::npos);
  EXPECT_NE(error_of(d, v3 + "l 1 2 3\nl 1 3\n", K::kEmpty)
                .find("mesh has no faces; the file has 2 OBJ line elements (l lines), which a mesh of triangles "
                      "does not carry"),
            std::string::npos);
  // UTF-16 text, with and without a byte-order mark (an editor on Windows writes either).
  std::string utf16 = "\xFF\xFE", bare;
  for (char c : v3 + "f 1 2 3\n") {
    utf16 += std::string{c, '\0'};
    bare += std::string{c, '\0'};
  }
  for (const std::string& text : {utf16, bare}) {
    EXPECT_NE(error_of(d, text, K::kEmpty).find("mesh has no faces: the file is UTF-16 text, and OBJ files are read "
                                               "as UTF-8 or ASCII"),
              std::string::npos);
  }
}

using test::expect_same_as_openmesh;

TEST(Obj, SameMeshAsOpenMeshOnGeneratedShapes) {
  test::TempDir d;
  for (const char* name : {"cube", "sphere", "torus", "cylinder", "cad-part"}) {
    const Shape s = make_shape(name, test::irregular(8, 3));
    const std::string p = d.file(std::string(name) + ".obj");
    save_mesh(s.mesh, p);
    expect_same_as_openmesh(p);
    // And ours reads back exactly what was written (shortest round-trip digits).
    const LoadedMesh m = load_mesh(p);
    EXPECT_EQ(to_arrays(m.mesh).positions, to_arrays(s.mesh).positions) << name;
  }
  // Problems counted the same way: a non-manifold face, a degenerate one, duplicates, isolated vertices,
  // polygons and forward references.
  test::write_text(d.file("messy.obj"),
                   "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nv 5 5 5\nv 0 0 0\n"
                   "f 1 2 3\nf 2 1 4\nf 1 2 5\nf 1 1 2\nf 3 2 8 9\nv 1 1 0\nv 2 2 2\nf 6 -1 -3 -2\n");
  expect_same_as_openmesh(d.file("messy.obj"));
}

TEST(Obj, SameMeshAsOpenMeshOnSharedMeshes) {
  BASIN_REQUIRE_SHARED_MESH(first, "fandisk.obj");
  for (const auto& e : std::filesystem::directory_iterator(std::filesystem::path(first).parent_path())) {
    if (e.path().extension() == ".obj") expect_same_as_openmesh(e.path().string());
  }
}

// An OBJ's material maps that a glTF output has no place for are named: a base colour texture glTF cannot
// embed (TGA) and the maps other than map_Kd, by key. Another OBJ holds them all.
TEST(Obj, WhatAGltfOutputCannotHoldIsNamed) {
  test::TempDir d;
  test::write_text(d.file("m.mtl"),
                   "newmtl wood\nmap_Kd wood.tga\nmap_Bump wood_n.png\nnewmtl skin\nmap_Kd skin.png\n"
                   "map_Bump skin_n.png\nmap_Ks skin_s.png\nnewmtl gone\nmap_Ks gone.png\n");
  for (const char* f : {"wood.tga", "wood_n.png", "skin.png", "skin_n.png", "skin_s.png"}) {
    test::write_text(d.file(f), (std::string(f).find(".png") != std::string::npos ? std::string("\x89PNG\r\n\x1a\n", 8)
                                                                                   : std::string("TGA")) +
                                    "bytes");
  }
  const LoadedMesh m = load_text(d, "m.obj",
                                 "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nusemtl wood\n"
                                 "f 1/1 2/1 3/1\nusemtl skin\nf 2/1 4/1 3/1\n");
  EXPECT_TRUE(not_written(m, d.file("x.obj")).empty());
  const std::vector<std::string> w = not_written(m, d.file("x.glb"));
  ASSERT_EQ(w.size(), 2u);
  EXPECT_EQ(w[0], d.file("m.mtl") + ": base colour texture wood.tga (material wood) not embedded: it is not a PNG "
                                    "or JPEG image, and glTF holds those");
  EXPECT_EQ(w[1], "OBJ material maps other than map_Kd not written: map_Bump (2), map_Ks (1); GLB output takes "
                  "each material's colour and base colour texture");
  const std::vector<std::string> ply = not_written(m, d.file("x.ply"));
  ASSERT_EQ(ply.size(), 1u);
  EXPECT_EQ(ply[0].rfind("materials (2) and their textures not written: PLY output", 0), 0u) << ply[0];
}

// What an OBJ holds and a mesh does not is said: vertex colours after x y z, a usemtl that no library
// defines. A texture named .jpg that is not a JPEG is not embedded in a glTF output, and that is said too.
TEST(Obj, VertexColoursUndefinedMaterialsAndFalseImagesAreNamed) {
  test::TempDir d;
  test::write_text(d.file("m.mtl"), "newmtl skin\nmap_Kd skin.jpg\n");
  test::write_text(d.file("skin.jpg"), "not a jpeg");
  const LoadedMesh m = load_text(d, "m.obj",
                                 "mtllib m.mtl\nv 0 0 0 1 0 0\nv 1 0 0 0 1 0\nv 0 1 0 0 0 1\nv 1 1 0 1\nvt 0 0\n"
                                 "usemtl skin\nf 1/1 2/1 3/1\nusemtl bone\nf 2/1 4/1 3/1\n");
  EXPECT_EQ(m.report.not_carried.at("OBJ vertex colours (r g b after x y z on v lines)"), 3u);
  const std::vector<std::string> w = m.report.warnings();
  EXPECT_NE(std::find(w.begin(), w.end(), "usemtl bone: no material library of the file defines it (white, no texture)"),
            w.end());
  EXPECT_TRUE(base_color_textures(m)[0].mime.empty());
  const std::vector<std::string> glb = not_written(m, d.file("x.glb"));
  ASSERT_EQ(glb.size(), 1u);
  EXPECT_EQ(glb[0], d.file("m.mtl") + ": base colour texture skin.jpg (material skin) not embedded: it is not a PNG "
                                      "or JPEG image, and glTF holds those");
  test::save_converted(m, d.file("x.glb"));
  EXPECT_EQ(base_color_textures(load_mesh(d.file("x.glb")))[0].bytes.size(), 0u);
}

// A library's map_Kd on faces without vt: a glTF material with a texture its primitive has no TEXCOORD_0 for
// is one the glTF validator refuses. It is left out, and said.
TEST(Obj, ATextureWithoutTextureCoordinatesIsNotEmbedded) {
  test::TempDir d;
  test::write_text(d.file("m.mtl"), "newmtl skin\nKd 1 0 0\nmap_Kd skin.png\n");
  test::write_text(d.file("skin.png"), std::string("\x89PNG\r\n\x1a\n", 8) + "rest of an image");
  const LoadedMesh m = load_text(d, "m.obj", "mtllib m.mtl\nusemtl skin\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  ASSERT_FALSE(base_color_textures(m)[0].bytes.empty());
  const std::vector<std::string> glb = not_written(m, d.file("x.glb"));
  ASSERT_EQ(glb.size(), 1u);
  EXPECT_EQ(glb[0], d.file("m.mtl") + ": base colour texture skin.png (material skin) not embedded: the faces have "
                                      "no texture coordinates (vt) to map it with");
  test::save_converted(m, d.file("x.glb"));
  const LoadedMesh back = load_mesh(d.file("x.glb"));
  EXPECT_EQ(base_color_textures(back)[0].bytes.size(), 0u);
  EXPECT_EQ(back.materials.at(0).base_color[1], 0.0) << "the colour is kept";
}

// A translucent OBJ material (d below 1, or an opacity map) is blended in a glTF output: a glTF reader draws
// the alpha of an OPAQUE material as 1. d wins over Tr wherever a material has both; a lone Tr is 1 - d; a lone
// Tr 1, which MeshLab writes for opaque materials, is read as opaque and counted (d 0 is still invisible).
TEST(Obj, TranslucentMaterialsAreBlendedInAGltfOutput) {
  test::TempDir d;
  test::write_text(d.file("m.mtl"),
                   "newmtl half\nKd 1 0 0\nd 0.5\n"
                   "newmtl cut\nmap_Kd leaf.png\nmap_d leaf.png\n"
                   "newmtl glass\nTr 0.25\n"
                   "newmtl meshlab\nKd 1 1 1\nTr 1.000000\nmap_Kd leaf.png\n"
                   "newmtl both\nTr 1\nd 1\n"
                   "newmtl tr-last\nd 0.4\nTr 0\n"
                   "newmtl gone\nd 0\n"
                   "newmtl solid\nKd 0 1 0\n");
  test::write_text(d.file("leaf.png"), std::string("\x89PNG\r\n\x1a\n", 8) + "an image");
  const char* names[] = {"half", "cut", "glass", "meshlab", "both", "tr-last", "gone", "solid"};
  std::string obj = "mtllib m.mtl\nvt 0 0\n";
  for (int m = 0; m < 8; ++m) {
    const std::string x = std::to_string(2 * m);
    obj += "v " + x + " 0 0\nv " + x + ".5 0 0\nv " + x + " 1 0\nusemtl " + names[m] + "\n";
    obj += "f -3/1 -2/1 -1/1\n";
  }
  const LoadedMesh m = load_text(d, "m.obj", obj);
  ASSERT_EQ(m.materials.size(), 8u);
  const double alpha[] = {0.5, 1, 0.75, 1, 1, 0.4, 0, 1};
  const AlphaMode mode[] = {AlphaMode::kBlend,  AlphaMode::kBlend,  AlphaMode::kBlend, AlphaMode::kOpaque,
                            AlphaMode::kOpaque, AlphaMode::kBlend, AlphaMode::kBlend, AlphaMode::kOpaque};
  for (size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(m.materials[k].base_color[3], alpha[k]) << names[k];
    EXPECT_EQ(m.materials[k].alpha_mode, mode[k]) << names[k];
  }
  EXPECT_EQ(m.report.not_carried.at("OBJ materials whose opacity is a lone Tr 1 (read as opaque, as MeshLab and "
                                    "other exporters mean it, not as invisible)"),
            1u);
  // An opacity map of the base colour texture's own image is that texture's alpha, which glTF holds.
  EXPECT_TRUE(not_written(m, d.file("x.gltf")).empty());
  // Written as glTF and read back: BLEND where translucent, OPAQUE (glTF's default) elsewhere.
  test::save_converted(m, d.file("x.gltf"));
  const std::string text = test::read_text(d.file("x.gltf"));
  size_t blended = 0;
  for (size_t at = text.find("\"BLEND\""); at != std::string::npos; at = text.find("\"BLEND\"", at + 1)) ++blended;
  EXPECT_EQ(blended, 5u);
  const LoadedMesh back = load_mesh(d.file("x.gltf"));
  ASSERT_EQ(back.materials.size(), 8u);
  for (size_t k = 0; k < 8; ++k) {
    EXPECT_EQ(back.materials[k].alpha_mode, mode[k]) << names[k];
    EXPECT_EQ(back.materials[k].base_color[3], alpha[k]) << names[k];
  }
}

}  // namespace
}  // namespace basin
