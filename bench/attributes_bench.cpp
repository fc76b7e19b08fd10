// Textured decimation speed (issue 16): positions only, with UVs and normals (seams kept, attributes carried),
// and a LOD chain (0.5, 0.25, 0.1) against its deepest level alone, on a generated irregular sphere with a UV
// seam along a meridian; and meshoptimizer's meshopt_simplify on the same mesh with the seam's vertices split,
// as a glTF holds it (it keeps seams where copies share a position), in the same binary.
//
// Read the ratios: Textured / Positions (the bar: 1.5x), LodChain / Textured (1.3x).
#include <benchmark/benchmark.h>

#include <cmath>

#include "basin/attribute_transfer.hpp"
#include "basin/decimate.hpp"
#include "basin/metrics.hpp"
#include "bench_shapes.hpp"
#include "peers.hpp"

namespace {

void report(benchmark::State& state, const basin::Mesh& in, const basin::Mesh& out) {
  basin::SampleOptions so;
  so.samples = 100000;
  state.counters["hausdorff"] = basin::mesh_distance(in, out, so).hausdorff;
  state.counters["faces_out"] = static_cast<double>(out.n_faces());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * in.n_faces()));
}

void BM_Positions(benchmark::State& state) {
  const basin::bench::Textured& t = basin::bench::textured_sphere(state.range(0));
  basin::Mesh out;
  double collapse_seconds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    out = t.mesh;
    state.ResumeTiming();
    basin::DecimateOptions o;
    o.ratio = 0.1;
    collapse_seconds += basin::decimate(out, o).seconds();
  }
  report(state, t.mesh, out);
  state.counters["decimate_s"] = collapse_seconds / static_cast<double>(state.iterations());
}

void BM_Textured(benchmark::State& state) {
  const basin::bench::Textured& t = basin::bench::textured_sphere(state.range(0));
  basin::Mesh out;
  basin::CornerAttributes attributes;
  double collapse_seconds = 0;
  for (auto _ : state) {
    state.PauseTiming();
    out = t.mesh;
    attributes = t.attributes;
    state.ResumeTiming();
    basin::DecimateOptions o;
    o.ratio = 0.1;
    collapse_seconds += basin::decimate(out, attributes, o).seconds();
  }
  report(state, t.mesh, out);
  // The decimation itself; the rest of the time is carrying the attributes to the output.
  state.counters["decimate_s"] = collapse_seconds / static_cast<double>(state.iterations());
  basin::SampleOptions so;
  so.samples = 100000;
  state.counters["uv_p95"] =
      basin::attribute_error(t.mesh, t.attributes, out, attributes, "TEXCOORD_0", so).p95;
}

void BM_LodChain(benchmark::State& state) {
  const basin::bench::Textured& t = basin::bench::textured_sphere(state.range(0));
  std::vector<basin::Lod> lods;
  for (auto _ : state) {
    basin::DecimateOptions o;
    lods = basin::decimate_lods(t.mesh, t.attributes, o, {0.5, 0.25, 0.1});
  }
  report(state, t.mesh, lods.back().mesh);
}

// meshopt_simplify on the split-vertex buffer (one vertex per wedge), to the same face count.
void BM_MeshoptSplit(benchmark::State& state) {
  const basin::bench::Textured& t = basin::bench::textured_sphere(state.range(0));
  std::vector<float> positions;
  std::vector<unsigned> index(t.attributes.corners.begin(), t.attributes.corners.end());
  std::vector<basin::Vec3> at(t.attributes.wedge_count());
  size_t k = 0;
  for (auto f : t.mesh.faces()) {
    for (auto v : t.mesh.fv_range(f)) at[static_cast<size_t>(t.attributes.corners[k++])] = t.mesh.point(v);
  }
  for (const basin::Vec3& p : at) {
    for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(p[c]));
  }
  const size_t target = static_cast<size_t>(std::ceil(0.1 * static_cast<double>(t.mesh.n_faces()))) * 3;
  std::vector<unsigned> dst(index.size());
  size_t n = 0;
  for (auto _ : state) {
    n = meshopt_simplify(dst.data(), index.data(), index.size(), positions.data(), at.size(), 3 * sizeof(float),
                         target, 1.0f);
    benchmark::DoNotOptimize(dst.data());
  }
  state.counters["faces_out"] = static_cast<double>(n / 3);
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * t.mesh.n_faces()));
}

void Sizes(benchmark::internal::Benchmark* b) {
  for (int64_t faces : {100000, 1000000}) b->Arg(faces);
  b->Unit(benchmark::kMillisecond);
}

}  // namespace

BENCHMARK(BM_Positions)->Apply(Sizes);
BENCHMARK(BM_Textured)->Apply(Sizes);
BENCHMARK(BM_LodChain)->Apply(Sizes);
BENCHMARK(BM_MeshoptSplit)->Apply(Sizes);
BENCHMARK_MAIN();
