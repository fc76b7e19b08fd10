// Mesh IO at 1M faces: loading an OBJ with our reader (load_mesh), with the path through OpenMesh's reader
// that basin had before, with OpenMesh's read_mesh alone and with tinyobjloader (parse only, no mesh built);
// loading the same mesh as ASCII OFF and binary PLY, ours against OpenMesh's; and writing OBJ and PLY with
// ours and with OpenMesh's writers. The mesh is generated and written to a temporary OBJ once per run.
#include <benchmark/benchmark.h>

#include <OpenMesh/Core/IO/MeshIO.hh>

#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <string>

#ifdef BASIN_HAVE_TINYOBJLOADER
#include <tiny_obj_loader.h>
#endif

#include "basin/detail/openmesh_reader.hpp"
#include "basin/io.hpp"
#include "bench_shapes.hpp"

namespace {

namespace fs = std::filesystem;

constexpr int64_t kFaces = 1000000;

// The generated mesh, written once as OBJ (by our writer, which keeps full precision), removed at exit.
struct ObjFile {
  fs::path dir;
  std::string path, off_path, ply_path;
  size_t faces = 0;
  ObjFile() {
    dir = fs::temp_directory_path() / ("basin-io-bench-" + std::to_string(::getpid()));
    fs::create_directories(dir);
    path = (dir / "part.obj").string();
    const basin::Mesh& m = basin::bench::irregular_shape("cad-part", kFaces);
    faces = m.n_faces();
    basin::save_mesh(m, path);
    off_path = (dir / "part.off").string();
    basin::save_mesh(m, off_path);
    ply_path = (dir / "part.ply").string();
    basin::SaveOptions binary;
    binary.binary = true;
    basin::save_mesh(m, ply_path, binary);
  }
  ~ObjFile() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

const ObjFile& obj_file() {
  static ObjFile f;
  return f;
}

void set_counters(benchmark::State& state, size_t faces, const std::string& path = obj_file().path) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * faces));
  state.counters["faces"] = static_cast<double>(faces);
  state.counters["MB"] = static_cast<double>(fs::file_size(path)) / 1e6;
}

// The same mesh as ASCII OFF and as binary PLY: our readers against the path through OpenMesh's (without the
// checks ours make).
void BM_Load(benchmark::State& state, const char* format, bool openmesh) {
  const ObjFile& f = obj_file();
  const std::string& path = std::string(format) == "off" ? f.off_path : f.ply_path;
  for (auto _ : state) {
    basin::LoadedMesh m = openmesh ? basin::detail::load_mesh_with_openmesh(path) : basin::load_mesh(path);
    benchmark::DoNotOptimize(m.mesh.n_faces());
  }
  set_counters(state, f.faces, path);
}

void BM_LoadObj_Basin(benchmark::State& state) {
  const ObjFile& f = obj_file();
  for (auto _ : state) {
    basin::LoadedMesh m = basin::load_mesh(f.path);
    benchmark::DoNotOptimize(m.mesh.n_faces());
  }
  set_counters(state, f.faces);
}

// load_mesh as it was: the validating pre-scan, OpenMesh's OBJ reader into raw arrays, then the same checks.
void BM_LoadObj_OpenMeshPath(benchmark::State& state) {
  const ObjFile& f = obj_file();
  for (auto _ : state) {
    basin::LoadedMesh m = basin::detail::load_mesh_with_openmesh(f.path);
    benchmark::DoNotOptimize(m.mesh.n_faces());
  }
  set_counters(state, f.faces);
}

// OpenMesh's own read_mesh into a mesh of our type: no validation, no counting.
void BM_LoadObj_OpenMeshReadMesh(benchmark::State& state) {
  const ObjFile& f = obj_file();
  for (auto _ : state) {
    basin::Mesh m;
    OpenMesh::IO::read_mesh(m, f.path);
    benchmark::DoNotOptimize(m.n_faces());
  }
  set_counters(state, f.faces);
}

#ifdef BASIN_HAVE_TINYOBJLOADER
// tinyobjloader (Debian's, double precision): parsing into its arrays only, no mesh built and nothing
// checked.
void BM_LoadObj_TinyObjLoaderParseOnly(benchmark::State& state) {
  const ObjFile& f = obj_file();
  for (auto _ : state) {
    tinyobj::ObjReader reader;
    tinyobj::ObjReaderConfig config;
    config.triangulate = false;
    reader.ParseFromFile(f.path, config);
    benchmark::DoNotOptimize(reader.GetShapes().size());
  }
  set_counters(state, f.faces);
}
BENCHMARK(BM_LoadObj_TinyObjLoaderParseOnly)->Unit(benchmark::kMillisecond)->Iterations(3);
#endif

// The floor under any reader that builds our Mesh: from_arrays alone on the same buffers.
void BM_FromArraysOnly(benchmark::State& state) {
  const basin::MeshArrays a = basin::to_arrays(basin::load_mesh(obj_file().path).mesh);
  for (auto _ : state) {
    basin::Mesh m = basin::from_arrays(a);
    benchmark::DoNotOptimize(m.n_faces());
  }
  set_counters(state, a.face_count());
}

void BM_Save(benchmark::State& state, const char* ext, bool binary, bool openmesh) {
  const basin::Mesh& m = basin::bench::irregular_shape("cad-part", kFaces);
  const std::string out = (obj_file().dir / (std::string("out.") + ext)).string();
  for (auto _ : state) {
    if (openmesh) {
      OpenMesh::IO::Options opt;
      if (binary) opt += OpenMesh::IO::Options::Binary;
      OpenMesh::IO::write_mesh(m, out, opt, 17);
    } else {
      basin::SaveOptions o;
      o.binary = binary;
      basin::save_mesh(m, out, o);
    }
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * m.n_faces()));
  state.counters["MB"] = static_cast<double>(fs::file_size(out)) / 1e6;
}

BENCHMARK(BM_LoadObj_Basin)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_LoadObj_OpenMeshPath)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_LoadObj_OpenMeshReadMesh)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Load, off_basin, "off", false)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Load, off_openmesh_path, "off", true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Load, ply_binary_basin, "ply", false)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Load, ply_binary_openmesh_path, "ply", true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK(BM_FromArraysOnly)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Save, obj_basin, "obj", false, false)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Save, obj_openmesh, "obj", false, true)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_Save, ply_ascii_openmesh, "ply", false, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);
BENCHMARK_CAPTURE(BM_Save, ply_binary_openmesh, "ply", true, true)
    ->Unit(benchmark::kMillisecond)
    ->Iterations(3);

}  // namespace

BENCHMARK_MAIN();
