// Metrics speed: two-sided distance plus normal deviation (what `basin compare` runs per method) between two
// differently triangulated spheres of about 10k, 100k and 1M faces, with as many samples each way as faces.
// The bar (issue 4): two 1M-face meshes, 1M samples each way, under 10 s.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>

#include "basin/detail/bvh.hpp"
#include "basin/metrics.hpp"
#include "basin/shapes.hpp"

namespace basin {
namespace {

// A cube-sphere has 12 d^2 faces; two seeds give two different irregular triangulations of the same surface.
const Mesh& sphere(int64_t faces, uint32_t seed) {
  static std::map<std::pair<int64_t, uint32_t>, Mesh> cache;
  auto it = cache.find({faces, seed});
  if (it == cache.end()) {
    ShapeOptions o;
    o.density = static_cast<int>(std::lround(std::sqrt(static_cast<double>(faces) / 12.0)));
    o.irregular = true;
    o.seed = seed;
    it = cache.emplace(std::make_pair(faces, seed), make_sphere(o).mesh).first;
  }
  return it->second;
}

void BM_CompareSurfaces(benchmark::State& state) {
  const Mesh& a = sphere(state.range(0), 1);
  const Mesh& b = sphere(state.range(0), 2);
  SampleOptions o;
  o.samples = static_cast<size_t>(state.range(0));
  SurfaceComparison c;
  for (auto _ : state) {
    c = compare_surfaces(a, b, o);
    benchmark::DoNotOptimize(c);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * 2 * state.range(0));  // samples measured
  state.counters["faces"] = static_cast<double>(a.n_faces());
  state.counters["hausdorff"] = c.distance.hausdorff;
  state.counters["normal_mean_deg"] = c.normals.mean_deg;
}
BENCHMARK(BM_CompareSurfaces)
    ->Arg(10000)
    ->Arg(100000)
    ->Arg(1000000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// The hierarchy alone: build over 1M faces.
void BM_TriangleBvhBuild(benchmark::State& state) {
  const Mesh& a = sphere(state.range(0), 1);
  for (auto _ : state) {
    detail::TriangleBvh bvh(a);
    benchmark::DoNotOptimize(bvh);
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * state.range(0));
}
BENCHMARK(BM_TriangleBvhBuild)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace basin

BENCHMARK_MAIN();
