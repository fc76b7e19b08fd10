// glTF 2.0 in and out: round trips through .gltf and .glb, buffers embedded, external and as data: URIs, every
// index type and triangle mode, node transforms, what cannot be carried reported, bad files refused with typed
// errors, and material boundaries kept by decimation. Every file is built here, byte by byte.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "basin/decimate.hpp"
#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "io_test_helpers.hpp"
#include "process_helpers.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using nlohmann::json;
constexpr int kByte = 5121, kShort = 5123, kInt = 5125, kFloat = 5126;

std::string base64(const std::vector<uint8_t>& b) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string s;
  for (size_t i = 0; i < b.size(); i += 3) {
    const uint32_t n = (uint32_t{b[i]} << 16) | (i + 1 < b.size() ? uint32_t{b[i + 1]} << 8 : 0) |
                       (i + 2 < b.size() ? uint32_t{b[i + 2]} : 0);
    s += k[(n >> 18) & 63];
    s += k[(n >> 12) & 63];
    s += i + 1 < b.size() ? k[(n >> 6) & 63] : '=';
    s += i + 2 < b.size() ? k[n & 63] : '=';
  }
  return s;
}

// A glTF document and its one binary buffer, assembled in the test.
struct Doc {
  json j = {{"asset", {{"version", "2.0"}}}};
  std::vector<uint8_t> bin;

  template <typename T>
  int view(const std::vector<T>& values) {
    while (bin.size() % 4) bin.push_back(0);
    const size_t at = bin.size();
    bin.resize(at + values.size() * sizeof(T));
    std::memcpy(bin.data() + at, values.data(), values.size() * sizeof(T));
    j["bufferViews"].push_back({{"buffer", 0}, {"byteOffset", at}, {"byteLength", values.size() * sizeof(T)}});
    return static_cast<int>(j["bufferViews"].size() - 1);
  }
  int accessor(int view, int component, size_t count, const char* type) {
    j["accessors"].push_back({{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}});
    return static_cast<int>(j["accessors"].size() - 1);
  }
  int positions(const std::vector<float>& xyz) { return accessor(view(xyz), kFloat, xyz.size() / 3, "VEC3"); }
  template <typename T>
  int indices(const std::vector<T>& idx, int component) {
    return accessor(view(idx), component, idx.size(), "SCALAR");
  }
  void primitive(json p, int mesh = 0) {
    while (j["meshes"].size() <= static_cast<size_t>(mesh)) j["meshes"].push_back({{"primitives", json::array()}});
    j["meshes"][mesh]["primitives"].push_back(p);
  }
  // `how`: "external" (.bin beside it), "data" (data: URI) or "glb".
  std::string write(const test::TempDir& d, const std::string& name, const std::string& how) {
    while (bin.size() % 4) bin.push_back(0);
    json doc = j;
    if (how == "glb") {
      doc["buffers"] = {{{"byteLength", bin.size()}}};
    } else if (how == "data") {
      doc["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64(bin)}}};
    } else {
      std::ofstream(d.file(name + ".bin"), std::ios::binary).write(reinterpret_cast<const char*>(bin.data()),
                                                                  static_cast<std::streamsize>(bin.size()));
      doc["buffers"] = {{{"byteLength", bin.size()}, {"uri", name + ".bin"}}};
    }
    const std::string path = d.file(name + (how == "glb" ? ".glb" : ".gltf"));
    std::string text = doc.dump();
    if (how != "glb") {
      test::write_text(path, text);
      return path;
    }
    while (text.size() % 4) text.push_back(' ');
    std::vector<uint8_t> out;
    auto u32 = [&out](uint32_t v) {
      for (int k = 0; k < 4; ++k) out.push_back(static_cast<uint8_t>(v >> (8 * k)));
    };
    out.insert(out.end(), {'g', 'l', 'T', 'F'});
    u32(2);
    u32(static_cast<uint32_t>(12 + 8 + text.size() + 8 + bin.size()));
    u32(static_cast<uint32_t>(text.size()));
    u32(0x4E4F534A);
    out.insert(out.end(), text.begin(), text.end());
    u32(static_cast<uint32_t>(bin.size()));
    u32(0x004E4942);
    out.insert(out.end(), bin.begin(), bin.end());
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(out.data()), static_cast<std::streamsize>(out.size()));
    return path;
  }
};

// The JSON of a written .gltf or .glb.
json json_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.rfind("glTF", 0) != 0) return json::parse(bytes);
  uint32_t length = 0;
  std::memcpy(&length, bytes.data() + 12, 4);
  return json::parse(bytes.substr(20, length));
}

// A unit quad (two triangles) in the z = 0 plane.
const std::vector<float> kQuad = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};

// The quad with TEXCOORD_0 and a PNG image as texture 0, for the tests of materials and textures: its
// accessors (positions, texture coordinates, indices) and the image's bytes; the primitive and the materials
// are each test's own.
struct TexturedQuad {
  Doc doc;
  int pos = -1, uv = -1, idx = -1;
  std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 9, 8, 7, 6};
  TexturedQuad() {
    pos = doc.positions(kQuad);
    uv = doc.accessor(doc.view(std::vector<float>{0, 0, 0.5f, 0, 0.5f, 0.5f, 0, 0.5f}), kFloat, 4, "VEC2");
    idx = doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort);
    doc.j["images"] = {{{"bufferView", doc.view(png)}, {"mimeType", "image/png"}}};
    doc.j["textures"] = {{{"source", 0}}};
  }
};

// A mesh whose faces are sorted by label, with the labels: written as glTF it reads back face for face.
struct Labelled {
  Mesh mesh;
  std::vector<int32_t> labels;
};

// The cube split by the plane x = 0 into two materials (0: x < 0, 1: x > 0), faces sorted by material. The
// boundary crosses the flat sides, where nothing but the labels keeps it.
Labelled two_material_cube(int density, bool irregular) {
  ShapeOptions o;
  o.density = density;
  o.irregular = irregular;
  const Mesh cube = make_cube(o).mesh;
  MeshArrays a = to_arrays(cube), sorted;
  sorted.positions = a.positions;
  Labelled out;
  for (int32_t want : {0, 1}) {
    for (auto f : cube.faces()) {
      double cx = 0;
      for (auto v : cube.fv_range(f)) cx += cube.point(v)[0] / 3;
      if ((cx > 0) != (want == 1)) continue;
      for (auto v : cube.fv_range(f)) sorted.triangles.push_back(v.idx());
      out.labels.push_back(want);
    }
  }
  out.mesh = from_arrays(sorted);
  return out;
}

// A buffer URI naming a folder was "cannot be parsed as glTF: std::bad_alloc" (tinygltf sized the folder as a
// file), and one naming no file "File not found" without the file: each names the buffer and the file now.
TEST(Gltf, ABufferThatIsAFolderOrMissingIsNamed) {
  test::TempDir d;
  std::filesystem::create_directories(d.path / "sub");
  for (const auto& [uri, says] : std::vector<std::pair<std::string, std::string>>{
           {"sub", "buffer 0: sub is a folder, not a file"},
           {"nothere.bin", "buffer 0: " + (d.path / "nothere.bin").string() + " not found"}}) {
    test::write_text(d.file("m.gltf"), R"({"asset": {"version": "2.0"}, "buffers": [{"uri": ")" + uri +
                                            R"(", "byteLength": 36}]})");
    try {
      load_mesh(d.file("m.gltf"));
      ADD_FAILURE() << uri << " loaded";
    } catch (const IoError& e) {
      EXPECT_EQ(std::string(e.what()), d.file("m.gltf") + ": " + says);
    }
  }
}

TEST(Gltf, RoundTripGltfAndGlb) {
  test::TempDir d;
  const Labelled cube = two_material_cube(6, true);
  const std::vector<MaterialInfo> materials = {{"left", {1, 0, 0, 1}, 0.0, 0.5, true}, {"right", {0, 0, 1, 1}, 1.0, 0.25, false}};
  for (const char* ext : {"gltf", "glb"}) {
    const std::string p = d.file(std::string("cube.") + ext);
    SaveOptions so;
    so.face_labels = &cube.labels;
    so.materials = &materials;
    save_mesh(cube.mesh, p, so);
    const LoadedMesh m = load_mesh(p);
    EXPECT_EQ(test::faces_of(m.mesh), test::faces_of(cube.mesh)) << ext;
    EXPECT_EQ(m.face_materials, cube.labels) << ext;
    ASSERT_EQ(m.mesh.n_vertices(), cube.mesh.n_vertices()) << ext;
    for (auto v : m.mesh.vertices()) {
      const Vec3& p0 = cube.mesh.point(v);
      // glTF positions are 32-bit floats: the same mesh, to float precision.
      for (int k = 0; k < 3; ++k) EXPECT_EQ(m.mesh.point(v)[k], static_cast<double>(static_cast<float>(p0[k]))) << v.idx();
    }
    ASSERT_EQ(m.materials.size(), 2u);
    EXPECT_EQ(m.materials[0].name, "left");
    EXPECT_EQ(m.materials[1].base_color, (std::array<double, 4>{0, 0, 1, 1}));
    EXPECT_EQ(m.materials[0].double_sided, true);
    EXPECT_EQ(m.materials[1].roughness, 0.25);
    EXPECT_TRUE(m.report.warnings().empty()) << ext;
    // Written again, it reads back exactly: floats stay floats.
    const std::string q = d.file(std::string("again.") + ext);
    SaveOptions so2;
    so2.face_labels = &m.face_materials;
    so2.materials = &m.materials;
    save_mesh(m.mesh, q, so2);
    const LoadedMesh n = load_mesh(q);
    EXPECT_EQ(to_arrays(n.mesh).positions, to_arrays(m.mesh).positions) << ext;
    EXPECT_EQ(test::faces_of(n.mesh), test::faces_of(m.mesh)) << ext;
  }
  // Faces in any order come back grouped by label, each face intact.
  const Shape part = make_cad_part(test::irregular(5, 2));
  std::vector<int32_t> labels(part.mesh.n_faces());
  for (size_t f = 0; f < labels.size(); ++f) labels[f] = part.face_patch[f] % 3;
  SaveOptions so;
  so.face_labels = &labels;
  save_mesh(part.mesh, d.file("part.glb"), so);
  const LoadedMesh m = load_mesh(d.file("part.glb"));
  ASSERT_EQ(m.mesh.n_faces(), part.mesh.n_faces());
  std::vector<std::pair<int32_t, std::array<int, 3>>> a, b;
  const auto fa = test::faces_of(part.mesh), fb = test::faces_of(m.mesh);
  for (size_t f = 0; f < fa.size(); ++f) a.push_back({labels[f], fa[f]}), b.push_back({m.face_materials[f], fb[f]});
  std::stable_sort(a.begin(), a.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
  EXPECT_EQ(a, b);
  ASSERT_EQ(m.materials.size(), 3u);
  EXPECT_EQ(m.materials[2].name, "region-2");  // generic materials for labels without one
}

TEST(Gltf, BuffersExternalDataUriAndBinaryWithEveryIndexType) {
  test::TempDir d;
  for (const char* how : {"external", "data", "glb"}) {
    for (int component : {kByte, kShort, kInt}) {
      Doc doc;
      const int pos = doc.positions(kQuad);
      int idx = 0;
      if (component == kByte) idx = doc.indices(std::vector<uint8_t>{0, 1, 2, 0, 2, 3}, component);
      if (component == kShort) idx = doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, component);
      if (component == kInt) idx = doc.indices(std::vector<uint32_t>{0, 1, 2, 0, 2, 3}, component);
      doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
      const std::string p = doc.write(d, std::string("quad-") + how + std::to_string(component), how);
      const LoadedMesh m = load_mesh(p);
      EXPECT_EQ(test::faces_of(m.mesh), (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}})) << p;
      EXPECT_EQ(m.mesh.point(Mesh::VertexHandle(2)), Vec3(1, 1, 0)) << p;
      EXPECT_TRUE(m.face_materials.empty()) << p;  // no material named
      EXPECT_EQ(m.report.format, std::string(how) == "glb" ? "glb" : "gltf");
    }
  }
}

TEST(Gltf, NodeTransformsInstancesAndSharedPositions) {
  test::TempDir d;
  Doc doc;
  const int pos = doc.positions(kQuad);
  // Two primitives over one POSITION accessor (two materials): their vertices are shared.
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", doc.indices(std::vector<uint16_t>{0, 1, 2}, kShort)}, {"material", 0}});
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", doc.indices(std::vector<uint16_t>{0, 2, 3}, kShort)}, {"material", 1}});
  doc.j["materials"] = {{{"name", "a"}}, {{"name", "b"}}};
  // Node 0 moves its child (node 1, the mesh) by +10 in x; node 2 instances the mesh again, rotated 90 degrees
  // about z and scaled 2; a matrix node (3) places a third copy at z = 5.
  const double s = std::sqrt(0.5);
  doc.j["nodes"] = {{{"translation", {10, 0, 0}}, {"children", {1}}},
                    {{"mesh", 0}},
                    {{"mesh", 0}, {"rotation", {0, 0, s, s}}, {"scale", {2, 2, 2}}},
                    {{"mesh", 0}, {"matrix", {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 5, 1}}}};
  doc.j["scenes"] = {{{"nodes", {0, 2, 3}}}};
  doc.j["scene"] = 0;
  const LoadedMesh m = load_mesh(doc.write(d, "nodes", "glb"));
  ASSERT_EQ(m.mesh.n_vertices(), 12u);  // 3 instances of 4 shared vertices
  ASSERT_EQ(m.mesh.n_faces(), 6u);
  auto near = [](const Vec3& a, const Vec3& b) { return (a - b).norm() < 1e-6; };
  EXPECT_TRUE(near(m.mesh.point(Mesh::VertexHandle(2)), Vec3(11, 1, 0)));
  EXPECT_TRUE(near(m.mesh.point(Mesh::VertexHandle(4 + 1)), Vec3(0, 2, 0)));  // (1,0,0) rotated, scaled
  EXPECT_TRUE(near(m.mesh.point(Mesh::VertexHandle(8 + 3)), Vec3(0, 1, 5)));
  EXPECT_EQ(m.face_materials, (std::vector<int32_t>{0, 1, 0, 1, 0, 1}));
  // What is left out is the nodes themselves: the meshes are joined at their places.
  ASSERT_EQ(m.report.not_carried.size(), 1u);
  EXPECT_EQ(m.report.not_carried.begin()->first.rfind("glTF nodes", 0), 0u);
  EXPECT_EQ(m.report.not_carried.begin()->second, 4u);
}

// The parts of a WebXR controller model are named nodes ("trigger", "thumbstick") that an app finds by name
// to move them: each face keeps its node's and mesh's names, a glTF output writes a node of that name per
// part, and an OBJ output `o` and `g` lines, which a glTF output makes nodes again.
TEST(Gltf, NodeAndMeshNamesGoWithTheirFacesThroughGltfAndObj) {
  test::TempDir d;
  Doc doc;
  const int pos = doc.positions(kQuad);
  const int idx = doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort);
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"material", 0}}, 0);
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}}, 1);
  doc.j["meshes"][0]["name"] = "trigger-mesh";
  doc.j["meshes"][1]["name"] = "stick-mesh";
  doc.j["materials"] = {{{"name", "plastic"}}};
  doc.j["nodes"] = {{{"name", "controller"}, {"children", {1, 2}}},
                    {{"name", "trigger"}, {"mesh", 0}},
                    {{"name", "thumbstick"}, {"mesh", 1}, {"translation", {0, 0, 1}}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  const LoadedMesh m = load_mesh(doc.write(d, "controller", "glb"));
  ASSERT_EQ(m.mesh.n_faces(), 4u);
  EXPECT_EQ(m.face_names, (std::vector<int32_t>{0, 0, 1, 1}));
  ASSERT_EQ(m.names.size(), 2u);
  EXPECT_EQ(m.names[0], (PartName{"trigger", "trigger-mesh"}));
  EXPECT_EQ(m.names[1], (PartName{"thumbstick", "stick-mesh"}));
  const auto save = test::save_with_names;
  save(m, d.file("out.glb"));
  const json j = json_of(d.file("out.glb"));
  ASSERT_EQ(j["nodes"].size(), 2u) << j["nodes"];
  EXPECT_EQ(j["nodes"][0]["name"], "trigger");
  EXPECT_EQ(j["nodes"][1]["name"], "thumbstick");
  EXPECT_EQ(j["meshes"][j["nodes"][0]["mesh"].get<int>()]["name"], "trigger-mesh");
  EXPECT_EQ(j["meshes"][j["nodes"][1]["mesh"].get<int>()]["name"], "stick-mesh");
  EXPECT_EQ(j["scenes"][0]["nodes"], json({0, 1}));
  const LoadedMesh back = load_mesh(d.file("out.glb"));
  EXPECT_EQ(back.face_names, m.face_names);
  EXPECT_EQ(back.names, m.names);
  EXPECT_EQ(back.face_materials, m.face_materials);
  // glTF to OBJ: objects and groups; OBJ to glTF: nodes and meshes again.
  save(m, d.file("out.obj"));
  const std::string text = test::read_text(d.file("out.obj"));
  EXPECT_NE(text.find("o trigger\ng trigger-mesh\nusemtl plastic\nf "), std::string::npos) << text;
  EXPECT_NE(text.find("o thumbstick\ng stick-mesh\nusemtl DefaultMaterial\nf "), std::string::npos) << text;
  const LoadedMesh obj = load_mesh(d.file("out.obj"));
  EXPECT_EQ(obj.face_names, m.face_names);
  EXPECT_EQ(obj.names, m.names);
  save(obj, d.file("again.gltf"));
  const json again = json_of(d.file("again.gltf"));
  ASSERT_EQ(again["nodes"].size(), 2u);
  EXPECT_EQ(again["nodes"][0]["name"], "trigger");
  EXPECT_EQ(again["nodes"][1]["name"], "thumbstick");
  EXPECT_EQ(load_mesh(d.file("again.gltf")).face_names, m.face_names);
  // Without names: one node and one mesh, neither named.
  SaveOptions plain;
  save_mesh(m.mesh, d.file("plain.gltf"), plain);
  const json p = json_of(d.file("plain.gltf"));
  ASSERT_EQ(p["nodes"].size(), 1u);
  EXPECT_FALSE(p["nodes"][0].contains("name"));
  EXPECT_FALSE(p["meshes"][0].contains("name"));
}

TEST(Gltf, AMirroringNodeTurnsItsTriangles) {
  // glTF: where a node's world transform has a negative determinant, its triangles wind clockwise. The quad
  // faces +z; mirrored in x (a left hand made from a right one) it must still face +z, not inside out.
  test::TempDir d;
  Doc doc;
  const int pos = doc.positions(kQuad);
  const int nrm = doc.accessor(doc.view(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}), kFloat, 4, "VEC3");
  doc.primitive({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}},
                 {"indices", doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort)}});
  doc.j["nodes"] = {{{"mesh", 0}}, {{"mesh", 0}, {"scale", {-1, 1, 1}}}, {{"mesh", 0}, {"scale", {-1, -1, -1}}}};
  doc.j["scenes"] = {{{"nodes", {0, 1, 2}}}};
  const LoadedMesh m = load_mesh(doc.write(d, "mirror", "glb"));
  ASSERT_EQ(m.mesh.n_faces(), 6u);
  std::vector<double> nz;
  for (auto f : m.mesh.faces()) nz.push_back(m.mesh.calc_face_normal(f)[2]);
  // The third node mirrors in all three axes: the quad turns to face -z, as a point reflection does.
  EXPECT_EQ(nz, (std::vector<double>{1, 1, 1, 1, -1, -1}));
  // The shading normals agree with the faces (they go by the inverse transpose, not its mirror).
  const AttributeChannel* n = m.attributes.channel("NORMAL");
  ASSERT_NE(n, nullptr);
  for (auto f : m.mesh.faces()) {
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(m.attributes.wedge(m.attributes.corners[3 * f.idx() + k])[n->offset + 2], nz[f.idx()]);
    }
  }
}

TEST(Gltf, StripsFansNonIndexedAndMeshesOutsideTheScene) {
  test::TempDir d;
  Doc doc;
  const int pos = doc.positions(kQuad);
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", doc.indices(std::vector<uint8_t>{0, 1, 3, 2}, kByte)}, {"mode", 5}});
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", doc.indices(std::vector<uint8_t>{0, 1, 2, 3}, kByte)}, {"mode", 6}}, 1);
  // Non-indexed: the positions themselves, three by three.
  doc.primitive({{"attributes", {{"POSITION", doc.positions({0, 0, 1, 1, 0, 1, 0, 1, 1})}}}}, 2);
  doc.j["nodes"] = {{{"mesh", 0}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  const LoadedMesh m = load_mesh(doc.write(d, "modes", "data"));
  // Strip 0 1 3 2: triangles (0,1,3) and, the other way round, (1,2,3); fan 0 1 2 3: (0,1,2), (0,2,3).
  EXPECT_EQ(test::faces_of(m.mesh), (std::vector<std::array<int, 3>>{{0, 1, 3}, {1, 2, 3}, {4, 5, 6}, {4, 6, 7}, {8, 9, 10}}));
  EXPECT_EQ(m.report.not_carried.at("glTF meshes outside the default scene (loaded untransformed, not dropped)"), 2u);
}

TEST(Gltf, WhatCannotBeCarriedIsReported) {
  test::TempDir d;
  Doc doc;
  const int pos = doc.positions(kQuad);
  const int nrm = doc.accessor(doc.view(std::vector<float>(12, 0.f)), kFloat, 4, "VEC3");
  const int uv = doc.accessor(doc.view(std::vector<float>(8, 0.f)), kFloat, 4, "VEC2");
  const int idx = doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort);
  doc.primitive({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}, {"COLOR_0", nrm}, {"_EXTRA", uv}}},
                 {"indices", idx},
                 {"targets", {{{"POSITION", nrm}}}}});
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"mode", 1}});
  doc.primitive({{"attributes", {{"POSITION", pos}}}, {"mode", 0}});
  doc.j["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {{"children", {0}}}};
  doc.j["skins"] = {{{"joints", {1}}}};
  const LoadedMesh m = load_mesh(doc.write(d, "extras", "external"));
  EXPECT_EQ(m.mesh.n_faces(), 2u);
  const auto& n = m.report.not_carried;
  // Normals, texture coordinates and colours are carried (as per-corner attributes); other attributes not.
  EXPECT_EQ(n.count("glTF NORMAL attributes"), 0u);
  EXPECT_EQ(n.count("glTF TEXCOORD_0 attributes"), 0u);
  EXPECT_EQ(n.count("glTF COLOR_0 attributes"), 0u);
  EXPECT_NE(m.attributes.channel("NORMAL"), nullptr);
  EXPECT_NE(m.attributes.channel("TEXCOORD_0"), nullptr);
  EXPECT_NE(m.attributes.channel("COLOR_0"), nullptr);
  EXPECT_EQ(n.at("glTF _EXTRA attributes"), 1u);
  EXPECT_EQ(n.at("glTF morph targets"), 1u);
  EXPECT_EQ(n.at("glTF line primitives (LINES, LINE_LOOP, LINE_STRIP)"), 1u);
  EXPECT_EQ(n.at("glTF POINTS primitives"), 1u);
  EXPECT_EQ(n.at("glTF skins (bind pose loaded, not skinned)"), 1u);
  // Two nodes: the hierarchy, names and transforms are not carried (the meshes are joined at their places).
  const auto nodes = std::find_if(n.begin(), n.end(), [](const auto& e) { return e.first.rfind("glTF nodes", 0) == 0; });
  ASSERT_NE(nodes, n.end());
  EXPECT_EQ(nodes->second, 2u);
  size_t reported = 0;
  for (const auto& w : m.report.warnings()) reported += w.find("not carried") != std::string::npos;
  EXPECT_EQ(reported, n.size());
}

TEST(Gltf, MaterialNamesThatAreNotUtf8AreWrittenAsLatin1) {
  // An OBJ's usemtl names are bytes (Latin-1 in older exporters); glTF's JSON holds UTF-8 only.
  test::TempDir d;
  test::write_text(d.file("latin.obj"), "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nusemtl caf\xe9\nf 1 2 3\n"
                                        "usemtl caf\xc3\xa9 au lait\nf 2 4 3\n");
  const LoadedMesh m = load_mesh(d.file("latin.obj"));
  ASSERT_EQ(m.materials.size(), 2u);
  SaveOptions so;
  so.face_labels = &m.face_materials;
  so.materials = &m.materials;
  save_mesh(m.mesh, d.file("latin.gltf"), so);
  std::ifstream in(d.file("latin.gltf"));
  const json j = json::parse(in);
  EXPECT_EQ(j["materials"][0]["name"], "caf\xc3\xa9");
  EXPECT_EQ(j["materials"][1]["name"], "caf\xc3\xa9 au lait");  // valid UTF-8 stays as it is
}

IoError::Kind load_error(const std::string& path, const std::string& expect_in_message = "") {
  try {
    load_mesh(path);
  } catch (const IoError& e) {
    EXPECT_EQ(e.path(), path);
    EXPECT_EQ(std::string(e.what()).rfind(path + ": ", 0), 0u) << e.what();
    EXPECT_NE(std::string(e.what()).find(expect_in_message), std::string::npos) << e.what();
    return e.kind();
  }
  ADD_FAILURE() << path << " loaded without error";
  return IoError::Kind::kWrite;
}

TEST(Gltf, BadFilesGiveTypedErrors) {
  test::TempDir d;
  using K = IoError::Kind;
  auto quad = [] {
    Doc doc;
    const int pos = doc.positions(kQuad);
    doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort)}});
    return doc;
  };
  // Truncated GLB, at several lengths.
  const std::string whole = quad().write(d, "whole", "glb");
  std::ifstream in(whole, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t cut : {size_t{3}, size_t{16}, bytes.size() / 2, bytes.size() - 4}) {
    const std::string p = d.file("cut" + std::to_string(cut) + ".glb");
    test::write_text(p, bytes.substr(0, cut));
    EXPECT_EQ(load_error(p), K::kParse) << cut;
  }
  test::write_text(d.file("garbage.gltf"), "{ this is not json");
  EXPECT_EQ(load_error(d.file("garbage.gltf"), "cannot be parsed as glTF"), K::kParse);
  test::write_text(d.file("empty-object.gltf"), "{}");
  EXPECT_EQ(load_error(d.file("empty-object.gltf")), K::kParse);  // no asset version
  test::write_text(d.file("nomesh.gltf"), R"({"asset": {"version": "2.0"}})");
  EXPECT_EQ(load_error(d.file("nomesh.gltf"), "no faces"), K::kEmpty);
  // glTF 1.0 is refused as such, whether tinygltf reads its JSON or not (dictionaries instead of arrays).
  test::write_text(d.file("one.gltf"), R"({"asset": {"version": "1.0"}, "meshes": []})");
  EXPECT_EQ(load_error(d.file("one.gltf"), "is glTF 1.0: only glTF 2.0 is read"), K::kUnknownFormat);
  test::write_text(d.file("dict.gltf"), R"({"meshes": {"box": {"primitives": []}}})");
  EXPECT_EQ(load_error(d.file("dict.gltf"), "is glTF 1.0: only glTF 2.0 is read"), K::kUnknownFormat);

  Doc doc = quad();
  doc.j["accessors"][0]["bufferView"] = 7;
  EXPECT_EQ(load_error(doc.write(d, "view", "glb"), "buffer view 7 does not exist"), K::kParse);
  doc = quad();
  doc.j["bufferViews"][0]["byteLength"] = 4000;
  EXPECT_EQ(load_error(doc.write(d, "past", "data"), "reaches past the end of buffer 0"), K::kParse);
  doc = quad();
  doc.j["accessors"][0]["count"] = 40;
  EXPECT_EQ(load_error(doc.write(d, "count", "glb"), "do not fit in buffer view 0"), K::kParse);
  doc = quad();
  doc.j["accessors"][0]["byteOffset"] = 1u << 31;
  EXPECT_EQ(load_error(doc.write(d, "offset", "glb"), "do not fit"), K::kParse);
  doc = quad();
  doc.j["meshes"][0]["primitives"][0]["indices"] = 9;
  EXPECT_EQ(load_error(doc.write(d, "noacc", "glb"), "accessor"), K::kParse);
  doc = quad();
  doc.j["meshes"][0]["primitives"][0]["material"] = 3;
  EXPECT_EQ(load_error(doc.write(d, "nomat", "glb"), "material 3 does not exist"), K::kParse);
  {
    Doc b;
    const int pos = b.positions(kQuad);
    b.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", b.indices(std::vector<uint16_t>{0, 1, 4}, kShort)}});
    EXPECT_EQ(load_error(b.write(d, "index", "glb"), "index 4 (element 2) is out of range: POSITION has 4 vertices"), K::kBadIndex);
  }
  {
    Doc b;
    const int pos = b.positions({0, 0, 0, 1, 0, 0, 0, std::nanf(""), 0});
    b.primitive({{"attributes", {{"POSITION", pos}}}});
    EXPECT_EQ(load_error(b.write(d, "nan", "external"), "POSITION element 2 has a NaN"), K::kBadCoordinates);
    const int inf = b.positions({0, 0, 0, 1, 0, 0, 0, INFINITY, 0});
    b.j["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = inf;
    EXPECT_EQ(load_error(b.write(d, "inf", "glb")), K::kBadCoordinates);
  }
  doc = quad();
  doc.write(d, "nobin", "external");
  std::filesystem::remove(d.file("nobin.bin"));
  EXPECT_EQ(load_error(d.file("nobin.gltf")), K::kParse);
  doc = quad();
  doc.j["meshes"][0]["primitives"][0]["mode"] = 4;
  doc.j["accessors"][1]["count"] = 5;  // 5 indices: not whole triangles
  EXPECT_EQ(load_error(doc.write(d, "five", "glb"), "not a multiple of 3"), K::kParse);
  doc = quad();
  doc.j["extensionsRequired"] = {"KHR_draco_mesh_compression"};
  doc.j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  EXPECT_EQ(load_error(doc.write(d, "draco", "glb"),
                       "glTF extension KHR_draco_mesh_compression is required and not supported"),
            K::kParse);
  doc = quad();
  doc.j["accessors"][0]["sparse"] = {{"count", 1},
                                     {"indices", {{"bufferView", 1}, {"componentType", kShort}}},
                                     {"values", {{"bufferView", 0}}}};
  EXPECT_EQ(load_error(doc.write(d, "sparse", "glb"), "sparse"), K::kParse);
  doc = quad();
  doc.j["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  EXPECT_EQ(load_error(doc.write(d, "cycle", "glb"), "appears twice"), K::kParse);
}

// Compressed files as exporters write them: Draco (the primitive's accessors have no buffer view, its data in
// the extension's own) and meshopt (buffer views in a fallback buffer that has no bytes). tinygltf refuses
// them before the reader sees extensionsRequired, with "accessor[0] invalid bufferView"; the error is one
// line naming the file and the extension, with the way out. Another required extension is named without it.
TEST(Gltf, CompressedFilesAreRefusedNamingTheExtension) {
  test::TempDir d;
  Doc draco;
  const int packed = draco.view(std::vector<uint8_t>(64, 7));
  draco.j["accessors"] = {
      {{"componentType", kShort}, {"count", 6}, {"type", "SCALAR"}},
      {{"componentType", kFloat}, {"count", 4}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}}};
  draco.primitive(
      {{"attributes", {{"POSITION", 1}}},
       {"indices", 0},
       {"extensions",
        {{"KHR_draco_mesh_compression", {{"bufferView", packed}, {"attributes", {{"POSITION", 0}}}}}}}});
  draco.j["extensionsUsed"] = {"KHR_draco_mesh_compression"};
  draco.j["extensionsRequired"] = {"KHR_draco_mesh_compression"};

  Doc meshopt;
  const int pos = meshopt.positions(kQuad);
  const int idx = meshopt.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort);
  meshopt.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
  meshopt.j["extensionsUsed"] = {"EXT_meshopt_compression"};
  meshopt.j["extensionsRequired"] = {"EXT_meshopt_compression"};

  const std::string hint =
      " is required and not supported (decompress the file first, e.g. with glTF-Transform)";
  for (const char* how : {"glb", "external"}) {
    SCOPED_TRACE(how);
    const std::string a = draco.write(d, std::string("draco-") + how, how);
    EXPECT_EQ(load_error(a, "glTF extension KHR_draco_mesh_compression" + hint), IoError::Kind::kParse);
    // Meshopt: every buffer view is the compressed copy's, in a buffer 1 of the declared size and no bytes.
    const std::string b = meshopt.write(d, std::string("meshopt-") + how, how);
    if (std::string(how) == "external") {
      json j = json_of(b);
      j["buffers"].push_back(
          {{"byteLength", 256}, {"extensions", {{"EXT_meshopt_compression", {{"fallback", true}}}}}});
      for (json& v : j["bufferViews"]) {
        v["extensions"] = {
            {"EXT_meshopt_compression",
             {{"buffer", 0}, {"byteLength", 8}, {"byteStride", 4}, {"count", 2}, {"mode", "ATTRIBUTES"}}}};
        v["buffer"] = 1;
      }
      test::write_text(b, j.dump());
    }
    EXPECT_EQ(load_error(b, "glTF extension EXT_meshopt_compression" + hint), IoError::Kind::kParse);
  }
  // Through `basin decimate`: exit 1, the one line.
  std::string err;
  EXPECT_EQ(test::run_cli("decimate " + d.file("draco-external.gltf") + " " + d.file("out.glb"), &err), 1);
  EXPECT_EQ(err, "basin: " + d.file("draco-external.gltf") + ": glTF extension KHR_draco_mesh_compression" +
                     hint + "\n");
  EXPECT_FALSE(std::filesystem::exists(d.file("out.glb")));
  // Another extension basin does not read: named, with no word of decompressing.
  meshopt.j["extensionsUsed"] = meshopt.j["extensionsRequired"] = {"EXT_mesh_gpu_instancing"};
  const std::string other = meshopt.write(d, "instancing", "glb");
  load_error(other, "glTF extension EXT_mesh_gpu_instancing is required and not supported");
  try {
    load_mesh(other);
  } catch (const IoError& e) {
    EXPECT_EQ(std::string(e.what()).find("decompress"), std::string::npos) << e.what();
  }
}

// Decimating a two-material mesh with its materials as the labels keeps every material boundary: each output
// face stays wholly on its material's side of the plane x = 0.
void expect_materials_apart(const Mesh& mesh, const std::vector<int32_t>& material) {
  ASSERT_EQ(material.size(), mesh.n_faces());
  size_t per[2] = {0, 0}, wrong = 0;
  for (auto f : mesh.faces()) {
    const int32_t m = material[f.idx()];
    ASSERT_TRUE(m == 0 || m == 1);
    ++per[m];
    for (auto v : mesh.fv_range(f)) wrong += m == 0 ? mesh.point(v)[0] > 1e-6 : mesh.point(v)[0] < -1e-6;
  }
  EXPECT_EQ(wrong, 0u) << "a face reaches across the material boundary";
  EXPECT_GT(per[0], 0u);
  EXPECT_GT(per[1], 0u);
}

TEST(Gltf, DecimatingWithMaterialLabelsKeepsEveryMaterialBoundary) {
  test::TempDir d;
  const Labelled cube = two_material_cube(12, false);
  SaveOptions so;
  so.face_labels = &cube.labels;
  save_mesh(cube.mesh, d.file("cube.glb"), so);
  LoadedMesh in = load_mesh(d.file("cube.glb"));
  DecimateOptions o;
  o.ratio = 0.05;
  o.policy = BoundaryPolicy::kPreserve;
  o.face_labels = in.face_materials;
  const DecimateReport r = decimate(in.mesh, o);
  EXPECT_LT(r.faces_after, cube.mesh.n_faces() / 5);
  expect_materials_apart(in.mesh, r.face_labels);
  // Without the labels the boundary is not kept: the test can tell.
  LoadedMesh plain = load_mesh(d.file("cube.glb"));
  DecimateOptions p = o;
  p.policy = BoundaryPolicy::kNone;
  const DecimateReport rp = decimate(plain.mesh, p);
  size_t crossing = 0;
  for (auto f : plain.mesh.faces()) {
    double lo = 1e9, hi = -1e9;
    for (auto v : plain.mesh.fv_range(f)) lo = std::min(lo, plain.mesh.point(v)[0]), hi = std::max(hi, plain.mesh.point(v)[0]);
    crossing += lo < -1e-6 && hi > 1e-6;
  }
  EXPECT_GT(crossing, 0u);
  EXPECT_EQ(rp.face_labels.size(), plain.mesh.n_faces());
}


// Most exporters give each material's primitive vertices of its own: welding joins them, labels kept.
TEST(Gltf, WeldJoinsPrimitivesWithVerticesOfTheirOwn) {
  test::TempDir d;
  Doc doc;
  doc.primitive({{"attributes", {{"POSITION", doc.positions({0, 0, 0, 1, 0, 0, 1, 1, 0})}}}, {"material", 1}});
  doc.primitive({{"attributes", {{"POSITION", doc.positions({0, 0, 0, 1, 1, 0, 0, 1, 0})}}}, {"material", 0}});
  doc.j["materials"] = {{{"name", "a"}}, {{"name", "b"}}};
  const std::string p = doc.write(d, "seams", "glb");
  const LoadedMesh apart = load_mesh(p);
  EXPECT_EQ(apart.mesh.n_vertices(), 6u);
  EXPECT_EQ(apart.report.duplicate_vertices, 2u);
  LoadOptions weld;
  weld.weld = true;
  const LoadedMesh joined = load_mesh(p, weld);
  EXPECT_EQ(joined.mesh.n_vertices(), 4u);
  EXPECT_EQ(joined.face_materials, (std::vector<int32_t>{1, 0}));
  EXPECT_EQ(test::faces_of(joined.mesh), (std::vector<std::array<int, 3>>{{0, 1, 2}, {0, 2, 3}}));
}

int run_cli(const std::string& args) {
  const int status = std::system((std::string(BASIN_CLI) + " " + args + " >/dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// `basin decimate in.glb out.glb --preserve-boundaries` keeps the materials apart and writes them back.
TEST(Gltf, CliDecimateKeepsMaterialsApart) {
  test::TempDir d;
  const Labelled cube = two_material_cube(12, false);
  const std::vector<MaterialInfo> materials = {{"left", {1, 0, 0, 1}, 0.0, 0.5, false}, {"right", {0, 0, 1, 1}, 0.0, 0.5, false}};
  SaveOptions so;
  so.face_labels = &cube.labels;
  so.materials = &materials;
  const std::string in = d.file("in.glb");
  save_mesh(cube.mesh, in, so);
  for (const char* from : {"", " --labels-from materials"}) {
    const std::string out = d.file(std::string("out") + (*from ? "-materials" : "-auto") + ".glb");
    ASSERT_EQ(run_cli("decimate " + in + " " + out + " --preserve-boundaries --ratio 0.05" + from), 0) << from;
    const LoadedMesh m = load_mesh(out);
    EXPECT_LT(m.mesh.n_faces(), cube.mesh.n_faces() / 5) << from;
    expect_materials_apart(m.mesh, m.face_materials);
    ASSERT_EQ(m.materials.size(), 2u);
    EXPECT_EQ(m.materials[0].name, "left");
    EXPECT_EQ(m.materials[1].name, "right");
  }
  // Without a boundary policy the materials still travel with the faces.
  ASSERT_EQ(run_cli("decimate " + in + " " + d.file("plain.gltf") + " --ratio 0.5"), 0);
  const LoadedMesh plain = load_mesh(d.file("plain.gltf"));
  EXPECT_EQ(plain.face_materials.size(), plain.mesh.n_faces());
  EXPECT_EQ(test::distinct(plain.face_materials), 2u);
  // A file without two materials cannot give material labels; a bad mode is bad usage.
  save_mesh(cube.mesh, d.file("one.ply"));
  EXPECT_EQ(run_cli("decimate " + d.file("one.ply") + " " + d.file("x.glb") + " --labels-from materials"), 1);
  EXPECT_EQ(run_cli("decimate " + in + " " + d.file("x.glb") + " --labels-from colours"), 2);
}

// A textured input's open borders move along themselves unless --keep-borders is given: a flat textured sheet,
// whose straight border costs nothing to simplify, keeps all 4n of its border vertices only when asked to.
TEST(Gltf, CliLetsATexturedAssetsBordersMoveUnlessAskedToKeepThem) {
  test::TempDir d;
  const int n = 16;
  MeshArrays a;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) a.positions.insert(a.positions.end(), {double(i) / n, double(j) / n, 0.0});
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const int32_t v = j * (n + 1) + i;
      a.triangles.insert(a.triangles.end(), {v, v + 1, v + n + 2, v, v + n + 2, v + n + 1});
    }
  }
  const Mesh sheet = from_arrays(a);
  CornerAttributes uv;
  uv.add_channel("TEXCOORD_0", AttributeKind::kTexcoord, 2);
  for (auto v : sheet.vertices()) {
    uv.values.push_back(static_cast<float>(sheet.point(v)[0]));
    uv.values.push_back(static_cast<float>(sheet.point(v)[1]));
  }
  for (auto f : sheet.faces()) {
    for (auto v : sheet.fv_range(f)) uv.corners.push_back(v.idx());
  }
  SaveOptions so;
  so.attributes = &uv;
  const std::string in = d.file("sheet.glb");
  save_mesh(sheet, in, so);
  auto border_vertices = [](const std::string& path) {
    const LoadedMesh m = load_mesh(path);
    EXPECT_FALSE(m.attributes.empty()) << path;
    size_t k = 0;
    for (auto v : m.mesh.vertices()) k += m.mesh.is_boundary(v) ? 1 : 0;
    return k;
  };
  ASSERT_EQ(border_vertices(in), size_t(4 * n));
  ASSERT_EQ(run_cli("decimate " + in + " " + d.file("moved.glb") + " --ratio 0.1"), 0);
  EXPECT_LT(border_vertices(d.file("moved.glb")), size_t(2 * n));
  ASSERT_EQ(run_cli("decimate " + in + " " + d.file("kept.glb") + " --ratio 0.1 --keep-borders"), 0);
  EXPECT_EQ(border_vertices(d.file("kept.glb")), size_t(4 * n));
}

// A textured quad: NORMAL, TEXCOORD_0, a material whose base colour is a texture, its image in a buffer view.
TEST(Gltf, AttributesMaterialsAndImagesGoThrough) {
  test::TempDir d;
  Doc doc;
  const int pos = doc.positions(kQuad);
  const int nrm = doc.accessor(doc.view(std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}), kFloat, 4, "VEC3");
  const int uv = doc.accessor(doc.view(std::vector<float>{0, 0, 0.5f, 0, 0.5f, 0.5f, 0, 0.5f}), kFloat, 4, "VEC2");
  const int idx = doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort);
  const std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 1, 2, 3, 4, 5, 6, 7, 8};
  const int image_view = doc.view(png);
  doc.j["images"] = {{{"bufferView", image_view}, {"mimeType", "image/png"}, {"name", "skin"}}};
  doc.j["samplers"] = {{{"magFilter", 9729}}};
  doc.j["textures"] = {{{"source", 0}, {"sampler", 0}}};
  // A material extension goes with its material (no "not carried" line), and the asset's copyright with it.
  doc.j["materials"] = {{{"name", "painted"},
                         {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}},
                         {"extensions", {{"KHR_materials_emissive_strength", {{"emissiveStrength", 2.0}}}}}}};
  doc.j["extensionsUsed"] = {"KHR_materials_emissive_strength"};
  doc.j["asset"]["copyright"] = "(c) the test's author";
  doc.primitive({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}, {"TEXCOORD_0", uv}}},
                 {"indices", idx},
                 {"material", 0}});
  doc.j["nodes"] = {{{"mesh", 0}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  for (const char* how : {"glb", "data"}) {
    SCOPED_TRACE(how);
    const LoadedMesh in = load_mesh(doc.write(d, std::string("tex-") + how, how));
    ASSERT_EQ(in.attributes.channels.size(), 2u);
    ASSERT_TRUE(in.gltf_assets != nullptr);
    EXPECT_TRUE(in.report.not_carried.empty()) << in.report.not_carried.begin()->first;
    std::vector<int32_t> material(in.mesh.n_faces(), 0);
    SaveOptions so;
    so.attributes = &in.attributes;
    so.gltf_assets = in.gltf_assets.get();
    so.face_labels = &material;
    for (const char* ext : {".glb", ".gltf"}) {
      const std::string out = d.file(std::string("out-") + how + ext);
      save_mesh(in.mesh, out, so);
      const LoadedMesh back = load_mesh(out);
      ASSERT_EQ(back.mesh.n_faces(), 2u);
      ASSERT_EQ(back.attributes.stride, in.attributes.stride);
      // The same attributes at every corner (by position: the vertex order may differ).
      for (auto f : back.mesh.faces()) {
        int k = 0;
        for (auto v : back.mesh.fv_range(f)) {
          const float* a = back.attributes.wedge(back.attributes.corners[3 * f.idx() + k++]);
          const Vec3 p = back.mesh.point(v);
          EXPECT_FLOAT_EQ(a[3], static_cast<float>(p[0] * 0.5)) << ext;  // u = x / 2
          EXPECT_FLOAT_EQ(a[4], static_cast<float>(p[1] * 0.5)) << ext;
          EXPECT_FLOAT_EQ(a[2], 1.0f);
        }
      }
      ASSERT_TRUE(back.gltf_assets != nullptr);
      ASSERT_EQ(back.materials.size(), 1u);
      EXPECT_EQ(back.materials[0].name, "painted");
      EXPECT_EQ(back.face_materials, std::vector<int32_t>(2, 0));
      // The image's bytes, embedded: saved again, the file holds them.
      std::ifstream file(out, std::ios::binary);
      const std::string bytes((std::istreambuf_iterator<char>(file)), std::istreambuf_iterator<char>());
      if (std::string(ext) == ".glb") {
        EXPECT_NE(bytes.find(std::string(png.begin(), png.end())), std::string::npos);
      } else {
        EXPECT_NE(bytes.find("\"images\""), std::string::npos);
        EXPECT_NE(bytes.find("\"baseColorTexture\""), std::string::npos);
      }
      EXPECT_NE(bytes.find("(c) the test's author"), std::string::npos);
      EXPECT_NE(bytes.find("\"emissiveStrength\""), std::string::npos);
    }
  }
}

TEST(Gltf, BaseColourTexturesGoToObjAndBack) {
  // glTF to OBJ: a library of the output's own names the material's texture, written beside it; OBJ to glTF:
  // the library's texture is embedded as the material's baseColorTexture. The bytes go through unchanged.
  test::TempDir d;
  TexturedQuad quad;
  Doc& doc = quad.doc;
  const int pos = quad.pos, uv = quad.uv, idx = quad.idx;
  const std::vector<uint8_t>& png = quad.png;
  doc.j["materials"] = {{{"name", "painted"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  doc.primitive({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}, {"indices", idx}, {"material", 0}});
  const LoadedMesh in = load_mesh(doc.write(d, "painted", "glb"));
  test::save_converted(in, d.file("painted.obj"));
  EXPECT_TRUE(std::filesystem::exists(d.file("painted.mtl")));
  EXPECT_EQ(test::read_text(d.file("painted_material0.png")), std::string(png.begin(), png.end()));
  const LoadedMesh obj = load_mesh(d.file("painted.obj"));
  ASSERT_EQ(obj.materials.size(), 1u);
  EXPECT_EQ(obj.materials[0].name, "painted");
  EXPECT_TRUE(obj.report.missing_files.empty());
  const std::vector<EncodedImage> from_obj = base_color_textures(obj);
  ASSERT_EQ(from_obj.size(), 1u);
  EXPECT_EQ(from_obj[0].bytes, std::vector<unsigned char>(png.begin(), png.end()));
  test::save_converted(obj, d.file("again.glb"));
  const LoadedMesh glb = load_mesh(d.file("again.glb"));
  const std::vector<EncodedImage> from_glb = base_color_textures(glb);
  ASSERT_EQ(from_glb.size(), 1u);
  EXPECT_EQ(from_glb[0].bytes, std::vector<unsigned char>(png.begin(), png.end()));
  EXPECT_EQ(from_glb[0].mime, "image/png");

  // Materials sharing an image write it once; a name with '#' (a comment in OBJ) or none is made one.
  Doc two;
  const int p2 = two.positions(kQuad);
  const int uv2 = two.accessor(two.view(std::vector<float>(8, 0.25f)), kFloat, 4, "VEC2");
  two.j["images"] = {{{"bufferView", two.view(png)}, {"mimeType", "image/png"}}};
  two.j["textures"] = {{{"source", 0}}};
  const json textured = {{"baseColorTexture", {{"index", 0}}}};
  two.j["materials"] = {{{"name", "Material #79"}, {"pbrMetallicRoughness", textured}},
                        {{"pbrMetallicRoughness", textured}}};
  two.primitive({{"attributes", {{"POSITION", p2}, {"TEXCOORD_0", uv2}}},
                 {"indices", two.indices(std::vector<uint16_t>{0, 1, 2}, kShort)}, {"material", 0}});
  two.primitive({{"attributes", {{"POSITION", p2}, {"TEXCOORD_0", uv2}}},
                 {"indices", two.indices(std::vector<uint16_t>{0, 2, 3}, kShort)}, {"material", 1}});
  test::save_converted(load_mesh(two.write(d, "two", "glb")), d.file("two.obj"));
  EXPECT_FALSE(std::filesystem::exists(d.file("two_material1.png")));
  const LoadedMesh back = load_mesh(d.file("two.obj"));
  ASSERT_EQ(back.materials.size(), 2u);
  EXPECT_EQ(back.materials[0].name, "Material _79");
  EXPECT_EQ(back.materials[1].name, "material1");
  const std::vector<EncodedImage> shared = base_color_textures(back);
  EXPECT_EQ(shared[0].bytes, shared[1].bytes);
  EXPECT_FALSE(shared[1].bytes.empty());
  // Back to glTF, the one image is embedded once for both materials.
  test::save_converted(back, d.file("two.gltf"));
  std::ifstream file(d.file("two.gltf"));
  const json j = json::parse(file);
  EXPECT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["materials"][0]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
  EXPECT_EQ(j["materials"][1]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 0);
}

// glTF's alpha modes into an MTL library: BLEND writes d (and, textured, map_d: the texture's alpha), so
// that glTF to OBJ to glTF keeps the alpha and the blending; OPAQUE writes no d, since glTF draws its alpha
// as 1; MASK and doubleSided have no MTL statement, and the materials that lose them are named.
TEST(Gltf, AlphaModesAndDoubleSidednessInAnObjOutput) {
  test::TempDir d;
  TexturedQuad quad;
  Doc& doc = quad.doc;
  const json textured = {{"baseColorTexture", {{"index", 0}}}, {"baseColorFactor", {1, 1, 1, 0.5}}};
  doc.j["materials"] = {{{"name", "blend"}, {"alphaMode", "BLEND"}, {"pbrMetallicRoughness", textured}},
                        {{"name", "mask"},
                         {"alphaMode", "MASK"},
                         {"alphaCutoff", 0.25},
                         {"doubleSided", true},
                         {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                        {{"name", "opaque"}, {"pbrMetallicRoughness", textured}},
                        {{"name", "plain-mask"}, {"alphaMode", "MASK"}}};
  for (int m = 0; m < 4; ++m) {
    std::vector<float> xyz = kQuad;
    for (size_t k = 0; k < xyz.size(); k += 3) xyz[k] += 2.0f * static_cast<float>(m);
    doc.primitive({{"attributes", {{"POSITION", doc.positions(xyz)}, {"TEXCOORD_0", quad.uv}}},
                   {"indices", quad.idx},
                   {"material", m}});
  }
  const LoadedMesh in = load_mesh(doc.write(d, "alpha", "glb"));
  ASSERT_EQ(in.materials.size(), 4u);
  EXPECT_EQ(in.materials[1].alpha_mode, AlphaMode::kMask);
  EXPECT_EQ(in.materials[1].alpha_cutoff, 0.25);
  const std::vector<std::string> lost = not_written(in, d.file("x.obj"));
  ASSERT_EQ(lost.size(), 2u);
  EXPECT_EQ(lost[0],
            "glTF alphaMode MASK of materials mask (alphaCutoff 0.25), plain-mask (alphaCutoff 0.5) not written: OBJ "
            "output has no alpha cut-out (a base colour texture's alpha goes to map_d, which OBJ readers blend; "
            "without one the faces are opaque)");
  EXPECT_EQ(lost[1], "glTF doubleSided of material mask not written: OBJ output has no double-sided materials (a "
                     "reader may cull their back faces)");
  EXPECT_TRUE(not_written(in, d.file("x.gltf")).empty());

  test::save_converted(in, d.file("x.obj"));
  EXPECT_EQ(test::read_text(d.file("x.mtl")),
            "# materials of x.obj\n"
            "newmtl blend\nKd 1 1 1\nd 0.5\nmap_Kd x_material0.png\nmap_d x_material0.png\n"
            "newmtl mask\nKd 1 1 1\nmap_Kd x_material0.png\nmap_d x_material0.png\n"
            "newmtl opaque\nKd 1 1 1\nmap_Kd x_material0.png\n"
            "newmtl plain-mask\nKd 1 1 1\n");
  const LoadedMesh obj = load_mesh(d.file("x.obj"));
  ASSERT_EQ(obj.materials.size(), 4u);
  const AlphaMode modes[] = {AlphaMode::kBlend, AlphaMode::kBlend, AlphaMode::kOpaque, AlphaMode::kOpaque};
  const double alphas[] = {0.5, 1, 1, 1};
  for (size_t m = 0; m < 4; ++m) {
    EXPECT_EQ(obj.materials[m].alpha_mode, modes[m]) << obj.materials[m].name;
    EXPECT_EQ(obj.materials[m].base_color[3], alphas[m]) << obj.materials[m].name;
  }
  // Back to glTF: the blended material is blended, with its alpha.
  test::save_converted(obj, d.file("back.glb"));
  const json j = json_of(d.file("back.glb"));
  EXPECT_EQ(j["materials"][0]["alphaMode"], "BLEND");
  EXPECT_EQ(j["materials"][0]["pbrMetallicRoughness"]["baseColorFactor"], json({1, 1, 1, 0.5}));
  EXPECT_FALSE(j["materials"][2].contains("alphaMode"));

  // `basin decimate` says each as a warning naming the output.
  std::string err;
  const std::string out = d.file("low.obj");
  ASSERT_EQ(test::run_cli("decimate " + d.file("alpha.glb") + " " + out + " --ratio 1", &err), 0) << err;
  for (const std::string& w : lost) {
    EXPECT_NE(err.find("basin: " + out + ": warning: " + w + "\n"), std::string::npos) << err;
  }
}

// An n x n grid of quads over [x0, x0 + 1] x [0, 1] at z = 0, a primitive of `doc` with vertices of its own,
// NORMAL (+z) and TEXCOORD_0 (u = x / 2, v = y) as asked, and `material` (-1: none).
json grid_primitive(Doc& doc, int n, float x0, bool normal, bool uv, int material) {
  std::vector<float> xyz, nrm, tex;
  for (int j = 0; j <= n; ++j) {
    for (int i = 0; i <= n; ++i) {
      const float x = x0 + static_cast<float>(i) / static_cast<float>(n), y = static_cast<float>(j) / static_cast<float>(n);
      xyz.insert(xyz.end(), {x, y, 0.0f});
      nrm.insert(nrm.end(), {0.0f, 0.0f, 1.0f});
      tex.insert(tex.end(), {x / 2, y});
    }
  }
  std::vector<uint16_t> idx;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) {
      const auto a = static_cast<uint16_t>(j * (n + 1) + i);
      const auto b = static_cast<uint16_t>(a + 1), c = static_cast<uint16_t>(a + n + 2), e = static_cast<uint16_t>(a + n + 1);
      idx.insert(idx.end(), {a, b, c, a, c, e});
    }
  }
  const size_t count = xyz.size() / 3;
  json attributes = {{"POSITION", doc.positions(xyz)}};
  if (normal) attributes["NORMAL"] = doc.accessor(doc.view(nrm), kFloat, count, "VEC3");
  if (uv) attributes["TEXCOORD_0"] = doc.accessor(doc.view(tex), kFloat, count, "VEC2");
  json p = {{"attributes", attributes}, {"indices", doc.indices(idx, kShort)}};
  if (material >= 0) p["material"] = material;
  return p;
}

// The attributes each primitive of a written .gltf names, by the primitive's material (-1: none).
std::map<int, std::set<std::string>> attributes_by_material(const std::string& path) {
  std::ifstream in(path);
  const json j = json::parse(in);
  std::map<int, std::set<std::string>> out;
  for (const json& p : j["meshes"][0]["primitives"]) {
    std::set<std::string>& names = out[p.value("material", -1)];
    for (const auto& item : p["attributes"].items()) names.insert(item.key());
  }
  return out;
}

// The reader fills a channel a primitive lacks with defaults; the writer leaves it out again, per material: a
// material's primitive writes the channels its input primitives had (their union), faces without a material
// being a group of their own. Kept through `basin decimate`; a mesh without that knowledge writes every channel.
TEST(Gltf, EachMaterialWritesOnlyTheChannelsItsPrimitivesHad) {
  test::TempDir d;
  Doc doc;
  doc.primitive(grid_primitive(doc, 4, 0, true, true, 0));     // textured
  doc.primitive(grid_primitive(doc, 4, 1, false, false, 1));   // plain: neither
  doc.primitive(grid_primitive(doc, 4, 2, false, false, 0));   // textured material, its other primitive
  doc.primitive(grid_primitive(doc, 4, 3, true, false, -1));   // no material, normals alone
  const std::vector<uint8_t> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 1, 2, 3, 4};
  doc.j["images"] = {{{"bufferView", doc.view(png)}, {"mimeType", "image/png"}}};
  doc.j["textures"] = {{{"source", 0}}};
  doc.j["materials"] = {{{"name", "painted"}, {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}},
                        {{"name", "plain"}, {"pbrMetallicRoughness", {{"baseColorFactor", {0.2, 0.4, 0.6, 1}}}}}};
  doc.j["nodes"] = {{{"mesh", 0}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  const std::string input = doc.write(d, "mixed", "glb");
  const LoadedMesh in = load_mesh(input);
  ASSERT_TRUE(in.attributes.channel("NORMAL") && in.attributes.channel("TEXCOORD_0"));
  ASSERT_TRUE(in.gltf_assets != nullptr);
  // Reported as given a default, not as dropped.
  EXPECT_EQ(in.report.defaults_given.at(
                "glTF primitives without TEXCOORD_0, which others have: given (0, 0); a glTF "
                "output names TEXCOORD_0 only on the materials whose primitives had it"),
            3u);
  EXPECT_EQ(in.report.not_carried.count("glTF primitives without TEXCOORD_0 (written with defaults)"), 0u);
  const std::map<int, std::set<std::string>> expected = {
      {-1, {"POSITION", "NORMAL"}}, {0, {"POSITION", "NORMAL", "TEXCOORD_0"}}, {1, {"POSITION"}}};

  SaveOptions so;
  so.attributes = &in.attributes;
  so.gltf_assets = in.gltf_assets.get();
  so.face_labels = &in.face_materials;
  save_mesh(in.mesh, d.file("out.gltf"), so);
  EXPECT_EQ(attributes_by_material(d.file("out.gltf")), expected);
  // Read back, the same faces per material, the texture coordinates where the file had them; written again,
  // the same channels.
  const LoadedMesh back = load_mesh(d.file("out.gltf"));
  ASSERT_EQ(back.mesh.n_faces(), in.mesh.n_faces());
  for (int32_t m : {-1, 0, 1}) {
    EXPECT_EQ(std::count(back.face_materials.begin(), back.face_materials.end(), m),
              std::count(in.face_materials.begin(), in.face_materials.end(), m)) << m;
  }
  const AttributeChannel* uv = back.attributes.channel("TEXCOORD_0");
  ASSERT_TRUE(uv != nullptr);
  for (auto f : back.mesh.faces()) {
    int k = 0;
    for (auto v : back.mesh.fv_range(f)) {
      const float* a = back.attributes.wedge(back.attributes.corners[3 * f.idx() + k++]);
      const double x = back.mesh.point(v)[0];
      if (back.face_materials[f.idx()] == 0 && x < 1.5) {
        EXPECT_FLOAT_EQ(a[uv->offset], static_cast<float>(x / 2));
      }
    }
  }
  SaveOptions again = so;
  again.attributes = &back.attributes;
  again.gltf_assets = back.gltf_assets.get();
  again.face_labels = &back.face_materials;
  save_mesh(back.mesh, d.file("again.gltf"), again);
  EXPECT_EQ(attributes_by_material(d.file("again.gltf")), expected);

  // Through `basin decimate`, faces removed and reordered: each material keeps its channels.
  for (const char* flags : {" --ratio 0.3", " --ratio 0.3 --preserve-boundaries", " --ratio 0.3 --labels-from segmentation"}) {
    ASSERT_EQ(run_cli("decimate " + input + " " + d.file("low.gltf") + flags), 0) << flags;
    EXPECT_EQ(attributes_by_material(d.file("low.gltf")), expected) << flags;
    EXPECT_LT(load_mesh(d.file("low.gltf")).mesh.n_faces(), in.mesh.n_faces()) << flags;
  }

  // Without the input's assets nothing is known: every primitive writes every channel, as before.
  SaveOptions plain;
  plain.attributes = &in.attributes;
  plain.face_labels = &in.face_materials;
  plain.materials = &in.materials;
  save_mesh(in.mesh, d.file("plain.gltf"), plain);
  const std::set<std::string> every = {"POSITION", "NORMAL", "TEXCOORD_0"};
  EXPECT_EQ(attributes_by_material(d.file("plain.gltf")), (std::map<int, std::set<std::string>>{{-1, every}, {0, every}, {1, every}}));
  SaveOptions unlabelled;
  unlabelled.attributes = &in.attributes;
  save_mesh(in.mesh, d.file("one.gltf"), unlabelled);
  EXPECT_EQ(attributes_by_material(d.file("one.gltf")), (std::map<int, std::set<std::string>>{{-1, every}}));
}

// magicleap-two.glb's case: COLOR_0 on one material's primitives only. The others are given white, and the
// warning says so, and what a glTF output does (names COLOR_0 on that material alone), never "dropped".
TEST(Gltf, ChannelsMissingOnSomePrimitivesAreReportedAsGivenDefaults) {
  test::TempDir d;
  Doc doc;
  doc.primitive(grid_primitive(doc, 4, 0, true, true, 0));
  doc.primitive(grid_primitive(doc, 4, 1, true, true, 0));
  json coloured = grid_primitive(doc, 4, 2, true, true, 1);
  coloured["attributes"]["COLOR_0"] =
      doc.accessor(doc.view(std::vector<float>(4 * 25, 0.5f)), kFloat, 25, "VEC4");
  doc.primitive(coloured);
  doc.j["materials"] = {{{"name", "plain"}}, {{"name", "painted"}}};
  doc.j["nodes"] = {{{"mesh", 0}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  const std::string input = doc.write(d, "colours", "glb");
  const std::string line =
      "2 glTF primitives without COLOR_0, which others have: given white; a glTF output names "
      "COLOR_0 only on the materials whose primitives had it";
  const LoadedMesh in = load_mesh(input);
  EXPECT_TRUE(in.report.not_carried.empty()) << in.report.not_carried.begin()->first;
  const std::vector<std::string> warnings = in.report.warnings();
  EXPECT_NE(std::find(warnings.begin(), warnings.end(), line), warnings.end());
  for (const std::string& w : warnings) EXPECT_EQ(w.find("dropped"), std::string::npos) << w;
  // The white the plain faces were given.
  const AttributeChannel* colour = in.attributes.channel("COLOR_0");
  ASSERT_TRUE(colour != nullptr);
  for (size_t f = 0; f < in.face_materials.size(); ++f) {
    const float* c = in.attributes.wedge(in.attributes.corners[3 * f]) + colour->offset;
    EXPECT_FLOAT_EQ(c[0], in.face_materials[f] == 0 ? 1.0f : 0.5f) << f;
  }

  // What the line says of a glTF output holds through `basin decimate`, whose stderr has the line as it is.
  std::string err;
  ASSERT_EQ(test::run_cli("decimate " + input + " " + d.file("low.gltf") + " --ratio 0.5", &err), 0) << err;
  EXPECT_NE(err.find("warning: " + line + "\n"), std::string::npos) << err;
  EXPECT_EQ(err.find("dropped"), std::string::npos) << err;
  const std::map<int, std::set<std::string>> expected = {
      {0, {"POSITION", "NORMAL", "TEXCOORD_0"}}, {1, {"POSITION", "NORMAL", "TEXCOORD_0", "COLOR_0"}}};
  EXPECT_EQ(attributes_by_material(d.file("low.gltf")), expected);

  // OBJ corners without the vt or vn that other corners have: given a default, said the same way.
  const std::string obj = d.file("partial.obj");
  test::write_text(obj,
                   "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\n"
                   "f 1/1/1 2/2/1 3/3/1\nf 1 3 4\n");
  const LoadedMesh partial = load_mesh(obj);
  EXPECT_TRUE(partial.report.not_carried.empty()) << partial.report.not_carried.begin()->first;
  EXPECT_EQ(partial.report.defaults_given,
            (std::map<std::string, size_t>{
                {"OBJ face corners without normals, which others have: given +z", 3},
                {"OBJ face corners without texture coordinates, which others have: given (0, 0)", 3}}));
}

TEST(Gltf, BadAttributesNameTheirAccessor) {
  test::TempDir d;
  {
    Doc doc;
    const int pos = doc.positions(kQuad);
    const int uv = doc.accessor(doc.view(std::vector<float>(6, 0.f)), kFloat, 3, "VEC2");
    doc.primitive({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}});
    load_error(doc.write(d, "short-uv", "glb"), "TEXCOORD_0 (accessor 1) has 3 elements, POSITION has 4");
  }
  {
    Doc doc;
    const int pos = doc.positions(kQuad);
    std::vector<float> values(8, 0.f);
    values[5] = std::nanf("");
    const int uv = doc.accessor(doc.view(values), kFloat, 4, "VEC2");
    doc.primitive({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}});
    EXPECT_EQ(load_error(doc.write(d, "nan-uv", "glb"), "TEXCOORD_0 (accessor 1) element 2 is not a number"),
              IoError::Kind::kBadCoordinates);
  }
  {
    Doc doc;
    const int pos = doc.positions(kQuad);
    const int nrm = doc.accessor(doc.view(std::vector<float>(8, 0.f)), kFloat, 4, "VEC2");
    doc.primitive({{"attributes", {{"POSITION", pos}, {"NORMAL", nrm}}}});
    load_error(doc.write(d, "vec2-normal", "glb"), "wrong element type for NORMAL");
  }
  {
    // A texture file that is missing: loaded, and reported, naming the file.
    Doc doc;
    const int pos = doc.positions(kQuad);
    doc.j["images"] = {{{"uri", "missing.png"}}};
    doc.j["textures"] = {{{"source", 0}}};
    const int idx = doc.indices(std::vector<uint16_t>{0, 1, 2, 0, 2, 3}, kShort);
    doc.primitive({{"attributes", {{"POSITION", pos}}}, {"indices", idx}});
    const LoadedMesh m = load_mesh(doc.write(d, "missing-image", "data"));
    ASSERT_EQ(m.report.missing_files.size(), 1u);
    EXPECT_NE(m.report.missing_files[0].find(d.file("missing.png") + " not found"), std::string::npos);
  }
}

// Images in files beside a .gltf (a plain name, a percent-escaped one, one in a subfolder with a '+', one
// named with Windows separators) and one missing: the four are read, as their materials' base colour
// textures, and embedded in a .glb or .gltf output; the missing one is a warning naming its file, and the
// mesh still loads and decimates. A .gltf output in the input's folder writes nothing beside itself.
TEST(Gltf, ExternalImageFilesAreReadAndEmbedded) {
  test::TempDir d;
  std::filesystem::create_directories(d.path / "tex" / "wood");
  std::filesystem::create_directories(d.path / "out");
  const std::vector<std::string> uris = {"plain.png", "my%20image.png", "tex/wood/grain+1.png",
                                         "tex\\wood\\knot.png", "missing.png"};
  const std::vector<std::string> files = {"plain.png", "my image.png", "tex/wood/grain+1.png",
                                          "tex/wood/knot.png"};
  std::vector<std::vector<unsigned char>> images;
  Doc doc;
  for (size_t i = 0; i < uris.size(); ++i) {
    const int m = static_cast<int>(i);
    doc.primitive(grid_primitive(doc, 2, static_cast<float>(i), true, true, m));
    doc.j["images"].push_back({{"uri", uris[i]}});
    doc.j["textures"].push_back({{"source", m}});
    doc.j["materials"].push_back({{"name", "m" + std::to_string(i)},
                                  {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", m}}}}}});
    if (i >= files.size()) continue;
    images.push_back({0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, static_cast<unsigned char>(i), 7, 7, 7});
    std::ofstream(d.path / files[i], std::ios::binary)
        .write(reinterpret_cast<const char*>(images[i].data()),
               static_cast<std::streamsize>(images[i].size()));
  }
  doc.j["nodes"] = {{{"mesh", 0}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  const std::string input = doc.write(d, "scene", "external");
  const std::vector<std::string> before = test::list_dir(d.path.string());

  const LoadedMesh in = load_mesh(input);
  ASSERT_TRUE(in.gltf_assets != nullptr);
  ASSERT_EQ(in.report.missing_files.size(), 1u);
  const std::string missing = in.report.missing_files[0];
  EXPECT_NE(missing.find("glTF image 4: file " + d.file("missing.png") + " not found"), std::string::npos)
      << missing;
  const std::vector<std::string> warnings = in.report.warnings();
  EXPECT_EQ(std::count(warnings.begin(), warnings.end(), missing), 1);
  // The side files read, for `basin batch` to see them change: the buffer, then each image found.
  std::vector<std::string> read{d.file("scene.bin")};
  for (const std::string& f : files) read.push_back((d.path / f).string());
  EXPECT_EQ(in.report.files_read, read);
  auto expect_textures = [&](const LoadedMesh& m, const std::string& what) {
    const std::vector<EncodedImage> t = base_color_textures(m);
    ASSERT_EQ(t.size(), uris.size()) << what;
    for (size_t i = 0; i < images.size(); ++i) {
      EXPECT_EQ(t[i].bytes, images[i]) << what << " " << uris[i];
      EXPECT_EQ(t[i].mime, "image/png") << what << " " << uris[i];
    }
    EXPECT_TRUE(t[4].bytes.empty()) << what;
  };
  expect_textures(in, "input");

  // Written elsewhere, the images travel inside the output; the missing one keeps its URI.
  SaveOptions so;
  so.attributes = &in.attributes;
  so.gltf_assets = in.gltf_assets.get();
  so.face_labels = &in.face_materials;
  for (const char* name : {"out/copy.glb", "out/copy.gltf"}) {
    save_mesh(in.mesh, d.file(name), so);
    const json j = json_of(d.file(name));
    for (size_t i = 0; i < images.size(); ++i) {
      EXPECT_FALSE(j["images"][i].contains("uri")) << name << " " << i;
      EXPECT_TRUE(j["images"][i].contains("bufferView")) << name << " " << i;
    }
    EXPECT_EQ(j["images"][4].value("uri", ""), "missing.png") << name;
    expect_textures(load_mesh(d.file(name)), name);
  }
  EXPECT_EQ(test::list_dir(d.file("out")), (std::vector<std::string>{"copy.glb", "copy.gltf"}));

  // `basin decimate` to a .gltf in the input's folder: reduced, one warning line for the missing image, and
  // nothing beside the output changed.
  std::string err;
  ASSERT_EQ(test::run_cli("decimate " + input + " " + d.file("low.gltf") + " --ratio 0.5", &err), 0) << err;
  EXPECT_NE(err.find("warning: " + missing + "\n"), std::string::npos) << err;
  EXPECT_EQ(err.find("not found", err.find("not found") + 1), std::string::npos) << err;
  std::vector<std::string> after = before;
  after.push_back("low.gltf");
  std::sort(after.begin(), after.end());
  EXPECT_EQ(test::list_dir(d.path.string()), after);
  for (size_t i = 0; i < images.size(); ++i) {
    EXPECT_EQ(test::read_bytes((d.path / files[i]).string()),
              std::string(images[i].begin(), images[i].end()));
  }
  const LoadedMesh low = load_mesh(d.file("low.gltf"));
  EXPECT_LT(low.mesh.n_faces(), in.mesh.n_faces());
  expect_textures(low, "decimated");
  for (size_t i = 0; i < images.size(); ++i)
    EXPECT_FALSE(json_of(d.file("low.gltf"))["images"][i].contains("uri")) << i;
}

// An OBJ output names its textures <stem>_material<k>.png beside itself: where the input's own images have
// those names (material 0's is low_material1.png, material 1's low_material0.png), they are left as they were
// and the output's textures take other names, which its library names, each texture its own. So too where
// an earlier output's library named the input's files (its own to replace, but for the load having read them).
TEST(Gltf, AnObjOutputsTexturesNeverReplaceTheInputsImages) {
  test::TempDir d;
  const std::vector<std::string> names = {"low_material1.png", "low_material0.png"};
  std::vector<std::vector<unsigned char>> images;
  Doc doc;
  for (int m = 0; m < 2; ++m) {
    doc.primitive(grid_primitive(doc, 2, static_cast<float>(m), false, true, m));
    doc.j["images"].push_back({{"uri", names[static_cast<size_t>(m)]}});
    doc.j["textures"].push_back({{"source", m}});
    doc.j["materials"].push_back({{"name", "m" + std::to_string(m)},
                                  {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", m}}}}}});
    images.push_back({0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, static_cast<unsigned char>(m), 5, 5, 5});
    std::ofstream(d.file(names[static_cast<size_t>(m)]), std::ios::binary)
        .write(reinterpret_cast<const char*>(images.back().data()), static_cast<std::streamsize>(images.back().size()));
  }
  doc.j["nodes"] = {{{"mesh", 0}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  const std::string input = doc.write(d, "two", "external");
  auto expect_intact = [&](const std::string& what) {
    for (size_t m = 0; m < 2; ++m) {
      EXPECT_EQ(test::read_bytes(d.file(names[m])), std::string(images[m].begin(), images[m].end())) << what << m;
    }
  };
  auto expect_output = [&](const std::string& what) {
    const LoadedMesh back = load_mesh(d.file("low.obj"));
    const std::vector<EncodedImage> t = base_color_textures(back);
    ASSERT_EQ(t.size(), 2u) << what;
    for (size_t m = 0; m < 2; ++m) EXPECT_EQ(t[m].bytes, images[m]) << what << m;
    EXPECT_NE(back.materials[0].texture_file, back.materials[1].texture_file) << what;
  };
  // The library alone: the files there of other bytes are left alone.
  test::save_converted(load_mesh(input), d.file("low.obj"));
  expect_intact("save_mesh");
  expect_output("save_mesh");
  // An earlier output whose library named the input's images: the CLI passes the files read, never replaced.
  test::write_text(d.file("low.obj"), "mtllib low.mtl\n");
  test::write_text(d.file("low.mtl"), "newmtl m0\nmap_Kd low_material0.png\nnewmtl m1\nmap_Kd low_material1.png\n");
  std::string err;
  ASSERT_EQ(test::run_cli("decimate " + input + " " + d.file("low.obj") + " --ratio 0.9", &err), 0) << err;
  expect_intact("cli");
  expect_output("cli");
}

// An image URI may name any file (../secret.txt) and an image may be of a kind glTF does not hold (BMP):
// judged by their bytes, neither is written into a glTF output nor beside an OBJ output, the texture
// references to them are left out, and a warning names each, and the URI that leaves the asset's folder.
TEST(Gltf, ImagesThatAreNotPngOrJpegAreNotWritten) {
  test::TempDir d, elsewhere;
  test::write_text(elsewhere.file("secret.txt"), "hostname-of-the-server\n");
  const std::string secret = "../" + elsewhere.path.filename().string() + "/secret.txt";
  test::write_text(d.file("wood.bmp"), std::string("BM\x3a\0\0\0\0\0\0\0\x36\0\0\0", 14) + "bitmap");
  const std::vector<unsigned char> png = {0x89, 'P', 'N', 'G', 0x0D, 0x0A, 0x1A, 0x0A, 1, 2, 3, 4};
  std::ofstream(d.file("ok.png"), std::ios::binary)
      .write(reinterpret_cast<const char*>(png.data()), static_cast<std::streamsize>(png.size()));
  const std::vector<std::string> uris = {secret, "wood.bmp", "ok.png"};
  Doc doc;
  for (int m = 0; m < 3; ++m) {
    doc.primitive(grid_primitive(doc, 2, static_cast<float>(m), false, true, m));
    doc.j["images"].push_back({{"uri", uris[static_cast<size_t>(m)]}, {"mimeType", "image/png"}});
    doc.j["textures"].push_back({{"source", m}});
    doc.j["materials"].push_back({{"name", "m" + std::to_string(m)},
                                  {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", m}}}}}});
  }
  doc.j["nodes"] = {{{"mesh", 0}}};
  doc.j["scenes"] = {{{"nodes", {0}}}};
  const LoadedMesh in = load_mesh(doc.write(d, "scene", "external"));
  const std::vector<std::string> w = not_written(in, d.file("out.glb"));
  ASSERT_EQ(w.size(), 3u);
  EXPECT_EQ(w[0], "glTF image 0 (" + secret + ") is outside the asset's folder, at " +
                      elsewhere.file("secret.txt") + ": read all the same");
  EXPECT_EQ(w[1], "glTF image 0 (" + secret + ") not written, nor the texture references to it: its bytes are not a "
                  "PNG or JPEG image, which glTF holds");
  EXPECT_EQ(w[2], "glTF image 1 (wood.bmp) not written, nor the texture references to it: its bytes are not a PNG "
                  "or JPEG image, which glTF holds");
  EXPECT_EQ(not_written(in, d.file("out.obj")).size(), 3u);
  SaveOptions so;
  so.attributes = &in.attributes;
  so.gltf_assets = in.gltf_assets.get();
  so.face_labels = &in.face_materials;
  save_mesh(in.mesh, d.file("out.glb"), so);
  save_mesh(in.mesh, d.file("out.gltf"), so);
  const std::string glb = test::read_bytes(d.file("out.glb"));
  EXPECT_EQ(glb.find("hostname-of-the-server"), std::string::npos);
  EXPECT_EQ(glb.find("bitmap"), std::string::npos);
  EXPECT_NE(glb.find(std::string(png.begin(), png.end())), std::string::npos);
  const json j = json_of(d.file("out.gltf"));
  ASSERT_EQ(j["images"].size(), 1u);
  EXPECT_EQ(j["images"][0].value("mimeType", ""), "image/png");
  EXPECT_FALSE(j["textures"][0].contains("source"));
  EXPECT_FALSE(j["textures"][1].contains("source"));
  EXPECT_EQ(j["textures"][2]["source"], 0);
  for (int m = 0; m < 2; ++m) EXPECT_FALSE(j["materials"][m]["pbrMetallicRoughness"].contains("baseColorTexture")) << m;
  EXPECT_EQ(j["materials"][2]["pbrMetallicRoughness"]["baseColorTexture"]["index"], 2);
  const std::vector<EncodedImage> back = base_color_textures(load_mesh(d.file("out.glb")));
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].bytes, png);
  // An OBJ output writes only the PNG beside itself.
  std::filesystem::create_directories(d.path / "obj");
  test::save_converted(in, d.file("obj/out.obj"));
  EXPECT_EQ(test::list_dir(d.file("obj")), (std::vector<std::string>{"out.mtl", "out.obj", "out_material2.png"}));
}

// What another format cannot hold is named before it is lost: a glTF's normal, occlusion and emissive maps, a
// base colour texture on its second texture coordinates and texture transforms, for an OBJ output; attributes
// and materials, for an STL output; nothing for glTF and GLB.
TEST(Gltf, WhatAnOutputFormatCannotHoldIsNamed) {
  test::TempDir d;
  TexturedQuad quad;
  Doc& doc = quad.doc;
  const int pos = quad.pos, uv = quad.uv, idx = quad.idx;
  doc.j["extensionsUsed"] = {"KHR_texture_transform"};
  const json tex = {{"index", 0}};
  doc.j["materials"] = {{{"name", "a"},
                         {"pbrMetallicRoughness", {{"baseColorTexture", tex}}},
                         {"normalTexture", tex},
                         {"occlusionTexture", tex}},
                        {{"name", "b"},
                         {"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}},
                         {"normalTexture", tex},
                         {"emissiveFactor", {1, 0, 0}}}};
  doc.primitive({{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}, {"TEXCOORD_1", uv}}},
                 {"indices", idx},
                 {"material", 0}});
  const LoadedMesh in = load_mesh(doc.write(d, "maps", "glb"));
  EXPECT_TRUE(not_written(in, d.file("x.glb")).empty());
  EXPECT_TRUE(not_written(in, d.file("x.gltf")).empty());
  const std::vector<std::string> obj = not_written(in, d.file("x.obj"));
  ASSERT_EQ(obj.size(), 2u);
  EXPECT_EQ(obj[0], "attributes TEXCOORD_1 not written: OBJ output holds only TEXCOORD_0, NORMAL");
  EXPECT_EQ(obj[1],
            "glTF base colour textures on TEXCOORD_1 (OBJ has one set of texture coordinates) (1 material), "
            "emissive colours (1 material), normal textures (2 materials), occlusion textures (1 material), "
            "texture transforms (KHR_texture_transform) not written: OBJ output holds a colour, opacity and base "
            "colour texture per material");
  const std::vector<std::string> stl = not_written(in, d.file("x.STL"));
  ASSERT_EQ(stl.size(), 2u);
  EXPECT_EQ(stl[0], "attributes TEXCOORD_0, TEXCOORD_1 not written: STL output holds positions alone");
  EXPECT_EQ(stl[1], "materials (2) and their textures not written: STL output holds none (obj, gltf and glb do)");

  // `basin decimate` prints each as a warning naming the output, and its JSON lists them with the load's.
  std::string err;
  const std::string out = d.file("low.obj");
  ASSERT_EQ(test::run_cli("decimate " + d.file("maps.glb") + " " + out + " --ratio 0.5 --json " +
                              d.file("r.json"),
                          &err),
            0)
      << err;
  EXPECT_NE(err.find("basin: " + out + ": warning: " + obj[1] + "\n"), std::string::npos) << err;
  // Then the run's own (this small asset stops short of its target), as printed.
  const json report = json::parse(test::read_text(d.file("r.json")));
  std::vector<std::string> listed = report.at("warnings").get<std::vector<std::string>>();
  std::vector<std::string> expected = in.report.warnings();
  expected.insert(expected.end(), obj.begin(), obj.end());
  ASSERT_GE(listed.size(), expected.size());
  EXPECT_EQ(
      std::vector<std::string>(listed.begin(), listed.begin() + static_cast<std::ptrdiff_t>(expected.size())),
      expected);
  EXPECT_EQ(listed, test::warnings_printed(err));
  ASSERT_EQ(test::run_cli("decimate " + d.file("maps.glb") + " " + d.file("low.glb") +
                              " --ratio 0.5 --json " + d.file("r.json"),
                          &err),
            0);
  listed = json::parse(test::read_text(d.file("r.json"))).at("warnings").get<std::vector<std::string>>();
  EXPECT_EQ(listed, test::warnings_printed(err));
  expected = in.report.warnings();
  ASSERT_GE(listed.size(), expected.size());
  EXPECT_EQ(
      std::vector<std::string>(listed.begin(), listed.begin() + static_cast<std::ptrdiff_t>(expected.size())),
      expected)
      << "a glTF output holds what the input had: only the load's warnings and the run's";
}

// A material's texture, a texture's image or sampler that the file does not have is left out with a warning:
// written back, the output would be a glTF other readers refuse.
TEST(Gltf, ReferencesToNothingAreLeftOut) {
  test::TempDir d;
  TexturedQuad quad;
  Doc& doc = quad.doc;
  doc.j["textures"] = {{{"source", 0}, {"sampler", 3}}, {{"source", 5}}};
  doc.j["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 9}}}}},
                         {"normalTexture", {{"index", 1}}}}};
  doc.primitive({{"attributes", {{"POSITION", quad.pos}, {"TEXCOORD_0", quad.uv}}}, {"indices", quad.idx},
                 {"material", 0}});
  const LoadedMesh in = load_mesh(doc.write(d, "dangling", "glb"));
  const std::vector<std::string> w = in.report.warnings();
  const std::string line =
      "3 glTF references to a texture, image or sampler that the file does not have: not carried (dropped)";
  EXPECT_NE(std::find(w.begin(), w.end(), line), w.end());
  SaveOptions so;
  so.attributes = &in.attributes;
  so.gltf_assets = in.gltf_assets.get();
  so.face_labels = &in.face_materials;
  so.materials = &in.materials;
  save_mesh(in.mesh, d.file("out.gltf"), so);
  const json out = json::parse(test::read_text(d.file("out.gltf")));
  // at(): operator[] of a const json on a key or index it does not have is undefined (it read past the
  // object where tinygltf left out a pbrMetallicRoughness of defaults, and crashed now and then).
  const json& material = out.at("materials").at(0);
  EXPECT_FALSE(material.value("pbrMetallicRoughness", json::object()).contains("baseColorTexture"))
      << material;
  EXPECT_EQ(material.at("normalTexture").at("index"), 1);
  ASSERT_EQ(out.at("textures").size(), 2u);
  EXPECT_FALSE(out["textures"][0].contains("sampler"));
  EXPECT_FALSE(out["textures"][1].contains("source"));
}

}  // namespace
}  // namespace basin
