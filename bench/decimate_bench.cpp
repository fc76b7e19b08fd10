// Decimation speed and quality against the peers in the same binary: meshoptimizer's meshopt_simplify and
// OpenMesh's Decimater (ModQuadricT + ModNormalFlippingT), each taking the same mesh to the same face count.
// Counter "hausdorff": two-sided Hausdorff distance to the input over the input's bounding-box diagonal.
#include <benchmark/benchmark.h>
#include <meshoptimizer.h>

#include <OpenMesh/Tools/Decimater/DecimaterT.hh>
#include <OpenMesh/Tools/Decimater/ModNormalFlippingT.hh>
#include <OpenMesh/Tools/Decimater/ModQuadricT.hh>

#include <map>

#include "basin/decimate.hpp"
#include "basin/metrics.hpp"
#include "basin/shapes.hpp"

namespace {

// Generated sphere and CAD part at about 10k, 100k and 1M faces (density -> faces: sphere 6*2*d^2).
const basin::Mesh& input(int kind, int density) {
  static std::map<std::pair<int, int>, basin::Mesh> cache;
  auto it = cache.find({kind, density});
  if (it != cache.end()) return it->second;
  basin::ShapeOptions o;
  o.density = density;
  o.irregular = true;
  o.rotate = true;
  return cache[{kind, density}] = kind == 0 ? basin::make_sphere(o).mesh : basin::make_cad_part(o).mesh;
}

void set_counters(benchmark::State& state, const basin::Mesh& in, const basin::Mesh& out) {
  basin::SampleOptions so;
  so.samples = 100000;
  state.counters["hausdorff"] = basin::mesh_distance(in, out, so).hausdorff;
  state.counters["faces_out"] = static_cast<double>(out.n_faces());
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * in.n_faces()));
}

void BM_Basin(benchmark::State& state) {
  const basin::Mesh& in = input(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  basin::Mesh out;
  for (auto _ : state) {
    out = in;
    basin::DecimateOptions o;
    o.ratio = 0.1;
    basin::decimate(out, o);
  }
  set_counters(state, in, out);
}

void BM_Meshoptimizer(benchmark::State& state) {
  const basin::Mesh& in = input(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const basin::MeshArrays a = basin::to_arrays(in);
  std::vector<float> pos(a.positions.begin(), a.positions.end());
  std::vector<unsigned> idx(a.triangles.begin(), a.triangles.end()), dst(idx.size());
  size_t n = 0;
  for (auto _ : state) {
    float err = 0;
    n = meshopt_simplify(dst.data(), idx.data(), idx.size(), pos.data(), a.vertex_count(), 3 * sizeof(float),
                         idx.size() / 10, 1.0f, 0, &err);
  }
  basin::MeshArrays b;
  b.positions = a.positions;
  b.triangles.assign(dst.begin(), dst.begin() + static_cast<long>(n));
  set_counters(state, in, basin::from_arrays(b));
}

void BM_OpenMeshDecimater(benchmark::State& state) {
  const basin::Mesh& in = input(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  basin::Mesh out;
  for (auto _ : state) {
    out = in;
    OpenMesh::Decimater::DecimaterT<basin::Mesh> dec(out);
    OpenMesh::Decimater::ModQuadricT<basin::Mesh>::Handle quadric;
    OpenMesh::Decimater::ModNormalFlippingT<basin::Mesh>::Handle flipping;
    dec.add(quadric);
    dec.add(flipping);
    dec.initialize();
    dec.decimate_to_faces(0, in.n_faces() / 10);
    out.garbage_collection();
  }
  set_counters(state, in, out);
}

// {shape (0 sphere, 1 CAD part), density}: sphere 29 ~ 10k, 91 ~ 100k, 289 ~ 1M faces.
void Sizes(benchmark::internal::Benchmark* b) {
  for (int d : {29, 91, 289}) b->Args({0, d});
  b->Args({1, 60});
  b->Unit(benchmark::kMillisecond)->Iterations(1);
}

}  // namespace

BENCHMARK(BM_Basin)->Apply(Sizes);
BENCHMARK(BM_Meshoptimizer)->Apply(Sizes);
BENCHMARK(BM_OpenMeshDecimater)->Apply(Sizes);
BENCHMARK_MAIN();
