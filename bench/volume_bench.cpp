// Volumes (paper 4.1): marching-cubes extraction plus curvature from the volume at every vertex, on built-in
// implicit volumes of 64^3 to 256^3 samples. The bar (issue 5): 256^3 in under 2 s.
#include <benchmark/benchmark.h>

#include <map>
#include <string>

#include "basin/volume.hpp"

namespace basin {
namespace {

const Volume& volume(const std::string& name, int resolution) {
  static std::map<std::pair<std::string, int>, Volume> cache;
  auto it = cache.find({name, resolution});
  if (it == cache.end()) {
    ShapeVolumeOptions o;
    o.resolution = resolution;
    it = cache.emplace(std::make_pair(name, resolution), make_shape_volume(name, o)).first;
  }
  return it->second;
}

// Extraction (welded triangle arrays) and H, K, D at every vertex: what the paper computes "as the surface
// is extracted". Items are volume samples.
void extract_and_curvature(benchmark::State& state, const std::string& name) {
  const Volume& v = volume(name, static_cast<int>(state.range(0)));
  size_t vertices = 0, faces = 0;
  for (auto _ : state) {
    const Isosurface s = extract_isosurface(v);
    const VolumeCurvature c = volume_curvature(v, s.arrays.positions);
    benchmark::DoNotOptimize(c.total.data());
    vertices = s.arrays.vertex_count();
    faces = s.arrays.face_count();
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(v.size()));
  state.counters["vertices"] = static_cast<double>(vertices);
  state.counters["faces"] = static_cast<double>(faces);
}

void BM_VolumeExtractCurvatureSphere(benchmark::State& state) {
  extract_and_curvature(state, "sphere");
}
void BM_VolumeExtractCurvatureTorus(benchmark::State& state) {
  extract_and_curvature(state, "torus");
}
void BM_VolumeExtractCurvatureUnion(benchmark::State& state) {
  extract_and_curvature(state, "union");
}
BENCHMARK(BM_VolumeExtractCurvatureSphere)
    ->Arg(64)
    ->Arg(128)
    ->Arg(256)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK(BM_VolumeExtractCurvatureTorus)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_VolumeExtractCurvatureUnion)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

// The same, plus building the OpenMesh mesh the segmentation takes (volume_surface, as the CLI runs it).
void BM_VolumeSurfaceSphere(benchmark::State& state) {
  const Volume& v = volume("sphere", static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const VolumeSurface s = volume_surface(v, {});
    benchmark::DoNotOptimize(s.curvature.total.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(v.size()));
}
BENCHMARK(BM_VolumeSurfaceSphere)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

// Extraction alone and curvature alone, to see where the time goes.
void BM_VolumeExtractOnly(benchmark::State& state) {
  const Volume& v = volume("sphere", static_cast<int>(state.range(0)));
  for (auto _ : state) {
    const Isosurface s = extract_isosurface(v);
    benchmark::DoNotOptimize(s.arrays.triangles.data());
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(v.size()));
}
BENCHMARK(BM_VolumeExtractOnly)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace basin

BENCHMARK_MAIN();
