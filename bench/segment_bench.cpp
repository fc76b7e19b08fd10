// Segmentation speed at ~10k, 100k and 1M faces, stage by stage, beside OpenMesh's update_normals() on the
// same mesh (the yardstick: the whole segmentation must take at most 8x one normals pass).
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "bench_shapes.hpp"

namespace {

using namespace basin;

// The generated CAD-like part, irregular and rotated, with about `faces` triangles (cached per size).
const Mesh& part(int64_t faces) { return bench::irregular_shape("cad-part", faces); }

void faces_counter(benchmark::State& state, const Mesh& m) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(m.n_faces()));
  state.counters["faces"] = static_cast<double>(m.n_faces());
}

void BM_UpdateNormals(benchmark::State& state) {
  Mesh m = part(state.range(0));
  m.request_vertex_normals();
  for (auto _ : state) {
    m.update_normals();
    benchmark::DoNotOptimize(m.normal(Mesh::VertexHandle(0)));
  }
  faces_counter(state, m);
}

void BM_Topology(benchmark::State& state) {
  const Mesh& m = part(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(build_topology(m));
  faces_counter(state, m);
}

void BM_Height(benchmark::State& state) {
  const Mesh& m = part(state.range(0));
  const Topology t = build_topology(m);
  const HeightKind kind = static_cast<HeightKind>(state.range(1));
  for (auto _ : state) benchmark::DoNotOptimize(raw_vertex_height(t, kind));
  state.SetLabel(to_string(kind));
  faces_counter(state, m);
}

void BM_Graph(benchmark::State& state) {
  const Mesh& m = part(state.range(0));
  const Topology t = build_topology(m);
  for (auto _ : state) {
    if (state.range(1) == 0) {
      benchmark::DoNotOptimize(vertex_graph(t));
    } else {
      benchmark::DoNotOptimize(edge_graph(t));
    }
  }
  state.SetLabel(state.range(1) == 0 ? "vertex" : "edge");
  faces_counter(state, m);
}

void BM_Watershed(benchmark::State& state) {
  const Mesh& m = part(state.range(0));
  const Segmentation s = segment(m);
  for (auto _ : state) benchmark::DoNotOptimize(watershed(s.graph, s.node_height));
  faces_counter(state, m);
}

void BM_Merge(benchmark::State& state) {
  const Mesh& m = part(state.range(0));
  const Segmentation s = segment(m);
  for (auto _ : state) {
    const MergeHierarchy h = build_merge_hierarchy(s.graph, s.node_height, s.basins, Saliency::kDepth, s.node_area);
    benchmark::DoNotOptimize(cut_by_threshold(h, s.effective_threshold));
  }
  faces_counter(state, m);
}

void BM_Segment(benchmark::State& state) {
  const Mesh& m = part(state.range(0));
  size_t regions = 0;
  for (auto _ : state) regions = segment(m).region_count();
  state.counters["regions"] = static_cast<double>(regions);
  faces_counter(state, m);
}

const std::vector<int64_t> kSizes = {10'000, 100'000, 1'000'000};

BENCHMARK(BM_UpdateNormals)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Topology)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Height)->ArgsProduct({kSizes, {0, 1, 2}})->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Graph)->ArgsProduct({kSizes, {0, 1}})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Watershed)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Merge)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Segment)->ArgsProduct({kSizes})->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
