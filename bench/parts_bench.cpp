// `parts` mode against `features` mode on the same generated mesh (an irregular, rotated torus, which has
// concave and convex curvature) at about 100k and 1M faces. The bar (issue 7): parts at most 3x features at
// 1M faces.
#include <benchmark/benchmark.h>

#include <cmath>
#include <map>
#include <memory>

#include "basin/parts.hpp"
#include "basin/shapes.hpp"
#include "bench_shapes.hpp"

namespace {

using namespace basin;

const Mesh& torus(int64_t faces) { return bench::irregular_shape("torus", faces); }

void report(benchmark::State& state, const Mesh& m, const Segmentation& seg) {
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * static_cast<int64_t>(m.n_faces()));
  state.counters["faces"] = static_cast<double>(m.n_faces());
  state.counters["regions"] = static_cast<double>(seg.region_count());
}

// features: segment() at SegmentOptions' defaults (the features preset).
void BM_SegmentFeatures(benchmark::State& state) {
  const Mesh& m = torus(state.range(0));
  const SegmentOptions o = mode_options(SegmentMode::kFeatures);
  Segmentation seg;
  for (auto _ : state) seg = segment(m, o);
  report(state, m, seg);
}

// parts: the parts preset with the automatic count (what `basin segment --mode parts` runs).
void BM_SegmentParts(benchmark::State& state) {
  const Mesh& m = torus(state.range(0));
  Segmentation seg;
  for (auto _ : state) seg = segment_parts(m);
  report(state, m, seg);
}

// parts with a given count: no automatic rule, the concave height and 20 smoothing passes alone.
void BM_SegmentPartsGivenCount(benchmark::State& state) {
  const Mesh& m = torus(state.range(0));
  SegmentOptions o = mode_options(SegmentMode::kParts);
  o.regions = 3;
  Segmentation seg;
  for (auto _ : state) seg = segment(m, o);
  report(state, m, seg);
}

BENCHMARK(BM_SegmentFeatures)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SegmentParts)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SegmentPartsGivenCount)->Arg(100000)->Arg(1000000)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
