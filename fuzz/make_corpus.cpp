// Writes the fuzzers' seed corpus: tiny generated shapes in every format and encoding the loaders read (glTF
// with per-face materials too), small
// NRRD volumes, and small meshes in the segment-then-decimate byte format. The corpus is generated at CI time
// (scripts/fuzz-smoke.sh), so no binary seed is committed.
//
//   fuzz_make_corpus DIR    writes DIR/<target>/<seed> for every fuzz target
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "basin/error.hpp"
#include "basin/io.hpp"
#include "basin/shapes.hpp"
#include "basin/volume.hpp"
#include "mesh_input.hpp"

namespace fs = std::filesystem;
using namespace basin;

namespace {

void write_bytes(const fs::path& p, const std::string& bytes) {
  std::ofstream(p, std::ios::binary) << bytes;
}

// Hand-written seeds reach what the writers never produce: polygons, comments, texture and normal indices,
// negative OBJ indices, extra PLY properties.
void text_seeds(const fs::path& dir) {
  write_bytes(dir / "fuzz_load_obj" / "quads.obj",
              "# a unit square as two quads\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nv 2 1 0\n"
              "vt 0 0\nvt 1 0\nvt 1 1\nvn 0 0 1\nf 1/1/1 2/2/1 3/3/1 4//1\nf 2 5 6 3\n");
  write_bytes(dir / "fuzz_load_obj" / "negative.obj",
              "o tri\nv 0 0 0\nv 1 0 0\nv 0 1 0\nf -3 -2 -1\ng other\nusemtl m\nv 0 0 1\nf 1 2 4\ns off\n");
  write_bytes(dir / "fuzz_load_off" / "polygon.off",
              "OFF\n# a pentagon and a triangle\n6 2 0\n0 0 0\n1 0 0\n1.5 1 0\n0.5 1.5 0\n-0.5 1 0\n0 0 1\n"
              "5 0 1 2 3 4\n3 0 1 5\n");
  write_bytes(dir / "fuzz_load_off" / "coloured.off",
              "COFF\n4 2 0\n0 0 0 255 0 0 255\n1 0 0 0 255 0 255\n0 1 0 0 0 255 255\n1 1 0 9 9 9 255\n"
              "3 0 1 2\n3 1 3 2\n");
  write_bytes(dir / "fuzz_load_ply" / "properties.ply",
              "ply\nformat ascii 1.0\ncomment extra properties\nelement vertex 4\nproperty float x\n"
              "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\nproperty uchar blue\n"
              "element face 2\nproperty list uchar int vertex_indices\nproperty float quality\nend_header\n"
              "0 0 0 1 2 3\n1 0 0 4 5 6\n0 1 0 7 8 9\n1 1 0 1 1 1\n3 0 1 2 0.5\n3 1 3 2 0.25\n");
  write_bytes(dir / "fuzz_load_stl" / "ascii.stl",
              "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\n"
              "endfacet\nfacet normal 0 0 1\nouter loop\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\n"
              "endfacet\nendsolid t\n");
  write_bytes(dir / "fuzz_load_nrrd" / "ascii.nrrd",
              "NRRD0004\n# a 2x2x3 ascii volume\ntype: short\ndimension: 3\nsizes: 2 2 3\nspacings: 1 2 0.5\n"
              "encoding: ascii\n\n0 0 0 0\n0 9 9 0\n0 0 0 0\n");
  write_bytes(dir / "fuzz_load_nrrd" / "skips.nrrd",
              "NRRD0005\ntype: uchar\ndimension: 3\nsizes: 2 2 2\nencoding: raw\nline skip: 1\nbyte skip: 2\n"
              "space origin: (1,2,3)\nkey:=value\n\nskipped line\nxx\x01\x02\x03\x04\x05\x06\x07\x08");
}

void mesh_seeds(const fs::path& dir) {
  std::vector<std::pair<std::string, Shape>> shapes;
  shapes.emplace_back("sparse-cube", make_sparse_cube());
  ShapeOptions one;
  one.density = 1;
  for (const char* name : {"cube", "cylinder", "sphere", "torus"}) shapes.emplace_back(name, make_shape(name, one));
  ShapeOptions irregular = one;
  irregular.density = 2;
  irregular.irregular = true;
  irregular.rotate = true;
  shapes.emplace_back("cube-irregular", make_shape("cube", irregular));
  for (const auto& [name, shape] : shapes) {
    const Mesh& m = shape.mesh;
    std::vector<Rgb> colours(m.n_faces());
    for (size_t f = 0; f < colours.size(); ++f) {
      const int p = shape.face_patch[f];
      colours[f] = {static_cast<uint8_t>(40 * p), static_cast<uint8_t>(255 - 30 * p), 128};
    }
    for (const char* ext : {"obj", "off", "ply", "stl", "gltf", "glb"}) {
      const fs::path target = dir / (std::string("fuzz_load_") + ext);
      SaveOptions o;
      save_mesh(m, (target / (name + "." + ext)).string(), o);
      const std::string e = ext;
      if (e == "ply" || e == "stl" || e == "off") {
        o.binary = true;
        save_mesh(m, (target / (name + "-binary." + ext)).string(), o);
      }
      if (e == "gltf" || e == "glb") {
        // One primitive per patch, the patch as its material.
        const std::vector<int32_t> labels(shape.face_patch.begin(), shape.face_patch.end());
        SaveOptions with_labels;
        with_labels.face_labels = &labels;
        save_mesh(shape.mesh, (target / (name + "-materials." + ext)).string(), with_labels);
      }
      if (e == "ply") {
        o.face_colors = &colours;
        save_mesh(m, (target / (name + "-colours-binary." + ext)).string(), o);
        o.binary = false;
        save_mesh(m, (target / (name + "-colours." + ext)).string(), o);
      }
    }
    // The segment-then-decimate target takes meshes of at most 33 vertices.
    const MeshArrays a = to_arrays(m);
    if (a.vertex_count() >= 3 && a.vertex_count() <= 33) {
      const uint8_t headers[][4] = {{0x00, 0x00, 0x7f, 0x00},   // covariance, vertex graph, no policy
                                    {0x49, 0x41, 0x3f, 0x13},   // total, edge graph, preserve, endpoint, 3 regions
                                    {0x2a, 0x00, 0x3f, 0x13},   // dihedral, edge graph, lock, 3 regions
                                    {0x42, 0x0c, 0x1f, 0x80},   // dihedral, preserve, volume saliency, free borders
                                    {0x23, 0x30, 0x7f, 0x40},   // concave, lock, vertex labels, parts mode
                                    {0x41, 0x57, 0x00, 0x25}};  // total, preserve, curvature cost, vertex labels
      int k = 0;
      for (const auto& h : headers) {
        const std::vector<uint8_t> bytes = fuzz::encode_mesh_input(a, h[0], h[1], h[2], h[3]);
        write_bytes(dir / "fuzz_segment_decimate" / (name + "-" + std::to_string(k++)),
                    std::string(bytes.begin(), bytes.end()));
      }
    }
  }
}

void volume_seeds(const fs::path& dir) {
  // A 6x5x4 ball of values, in the types and byte orders NRRD allows.
  Volume v = make_volume({6, 5, 4}, {1, 0.5, 2}, {-1, 0, 3});
  for (int k = 0; k < 4; ++k)
    for (int j = 0; j < 5; ++j)
      for (int i = 0; i < 6; ++i) {
        const double r = std::sqrt((i - 2.5) * (i - 2.5) + (j - 2.0) * (j - 2.0) + (k - 1.5) * (k - 1.5));
        v.values[v.index(i, j, k)] = static_cast<float>(100 * (2.0 - r));
      }
  const fs::path t = dir / "fuzz_load_nrrd";
  struct Variant {
    const char* name;
    ScalarType type;
    Endian endian;
  };
  const Variant variants[] = {{"float", ScalarType::kFloat, Endian::kLittle},
                              {"short-big", ScalarType::kInt16, Endian::kBig},
                              {"uchar", ScalarType::kUInt8, Endian::kLittle},
                              {"double-big", ScalarType::kDouble, Endian::kBig},
                              {"uint", ScalarType::kUInt32, Endian::kLittle}};
  for (const Variant& x : variants) {
    NrrdWriteOptions o;
    o.type = x.type;
    o.endian = x.endian;
    write_nrrd(v, (t / (std::string(x.name) + ".nrrd")).string(), o);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: fuzz_make_corpus DIR\n");
    return 2;
  }
  const fs::path dir = argv[1];
  try {
    for (const char* t : {"fuzz_load_obj", "fuzz_load_off", "fuzz_load_ply", "fuzz_load_stl", "fuzz_load_gltf",
                          "fuzz_load_glb", "fuzz_load_nrrd", "fuzz_segment_decimate"}) {
      fs::create_directories(dir / t);
    }
    text_seeds(dir);
    mesh_seeds(dir);
    volume_seeds(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fuzz_make_corpus: %s\n", e.what());
    return 1;
  }
  return 0;
}
