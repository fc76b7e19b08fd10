// Decimation speed and quality against the peers in the same binary: meshoptimizer's meshopt_simplify and
// OpenMesh's Decimater (ModQuadricT + ModNormalFlippingT), each taking the same mesh to the same face count.
// Counter "hausdorff": two-sided Hausdorff distance to the input over the input's bounding-box diagonal.
#include <benchmark/benchmark.h>

#include <fstream>
#include <map>

#include "basin/crease_merge.hpp"
#include "basin/decimate.hpp"
#include "basin/io.hpp"
#include "basin/metrics.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "peers.hpp"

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

using basin::bench::openmesh_decimate;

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
    // The copy is the harness's (each run needs the input afresh), not the decimator's work: meshoptimizer's
    // run below writes into a buffer it is handed, without a copy either.
    state.PauseTiming();
    out = in;
    state.ResumeTiming();
    basin::DecimateOptions o;
    o.ratio = 0.1;
    basin::decimate(out, o);
  }
  set_counters(state, in, out);
}

void BM_Meshoptimizer(benchmark::State& state) {
  const basin::Mesh& in = input(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const basin::bench::MeshoptInput mi = basin::bench::meshopt_input(in);
  std::vector<unsigned> dst;
  size_t n = 0;
  for (auto _ : state) n = basin::bench::meshopt_run(mi, in.n_faces() / 10, dst);
  set_counters(state, in, basin::bench::meshopt_output(in, mi, dst, n));
}

void BM_OpenMeshDecimater(benchmark::State& state) {
  const basin::Mesh& in = input(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  basin::Mesh out;
  for (auto _ : state) {
    state.PauseTiming();
    out = in;
    state.ResumeTiming();
    openmesh_decimate(out, in.n_faces() / 10);
  }
  set_counters(state, in, out);
}

// {shape (0 sphere, 1 CAD part), density}: sphere 29 ~ 10k, 91 ~ 100k, 289 ~ 1M faces.
void Sizes(benchmark::internal::Benchmark* b) {
  for (int d : {29, 91, 289}) b->Args({0, d});
  b->Args({1, 60});
  b->Unit(benchmark::kMillisecond)->Iterations(1);
}

// ---- quality on the shared meshes (issue 3's quality bars) ----

const char* const kShared[] = {"fandisk.obj",      "rocker-arm.obj",     "featuretype.off",
                               "chamfer-cube.off", "armadillo.obj",      "fertility.off",
                               "camelhead.off",    "stanford-bunny.obj", "nefertiti.obj"};

const basin::Mesh* shared(int i) {
  static std::map<int, basin::Mesh> cache;
  auto it = cache.find(i);
  if (it != cache.end()) return &it->second;
  const std::string path = std::string(BASIN_SHARED_MESHES) + "/" + kShared[i];
  if (!std::ifstream(path)) return nullptr;
  return &(cache[i] = basin::load_mesh(path).mesh);
}

basin::Mesh meshopt_to(const basin::Mesh& in, size_t faces) {
  const basin::bench::MeshoptInput mi = basin::bench::meshopt_input(in);
  std::vector<unsigned> dst;
  return basin::bench::meshopt_output(in, mi, dst, basin::bench::meshopt_run(mi, faces, dst));
}

// {shared mesh, percent of the faces kept}: basin (plain) and OpenMesh's Decimater to the same face count.
void BM_SharedPlain(benchmark::State& state) {
  const basin::Mesh* in = shared(static_cast<int>(state.range(0)));
  if (!in) {
    state.SkipWithError("shared mesh absent");
    return;
  }
  const size_t target = in->n_faces() * static_cast<size_t>(state.range(1)) / 100;
  basin::Mesh out;
  for (auto _ : state) {
    out = *in;
    basin::DecimateOptions o;
    o.target_faces = target;
    basin::decimate(out, o);
  }
  basin::Mesh om = *in;
  openmesh_decimate(om, target);
  basin::SampleOptions so;
  so.samples = 100000;
  state.counters["hausdorff"] = basin::mesh_distance(*in, out, so).hausdorff;
  state.counters["openmesh_hausdorff"] = basin::mesh_distance(*in, om, so).hausdorff;
  state.counters["faces_out"] = static_cast<double>(out.n_faces());
  state.counters["openmesh_faces"] = static_cast<double>(om.n_faces());
  state.SetLabel(kShared[state.range(0)]);
}

// {percent}: fandisk with preserve and the CLI's default segmentation (crease-merged), against meshoptimizer
// at the same face count.
void BM_FandiskPreserve(benchmark::State& state) {
  const basin::Mesh* in = shared(0);
  if (!in) {
    state.SkipWithError("fandisk absent");
    return;
  }
  basin::Mesh out;
  for (auto _ : state) {
    out = *in;
    basin::DecimateOptions o;
    o.ratio = static_cast<double>(state.range(0)) / 100.0;
    o.policy = basin::BoundaryPolicy::kPreserve;
    o.face_labels = basin::merge_smooth_boundaries(*in, basin::segment(*in).face_labels);
    basin::decimate(out, o);
  }
  const basin::Mesh mo = meshopt_to(*in, out.n_faces());
  basin::SampleOptions so;
  so.samples = 100000;
  state.counters["hausdorff"] = basin::mesh_distance(*in, out, so).hausdorff;
  state.counters["meshopt_hausdorff"] = basin::mesh_distance(*in, mo, so).hausdorff;
  state.counters["faces_out"] = static_cast<double>(out.n_faces());
  state.counters["meshopt_faces"] = static_cast<double>(mo.n_faces());
}

void SharedArgs(benchmark::internal::Benchmark* b) {
  for (int i = 0; i < static_cast<int>(sizeof(kShared) / sizeof(kShared[0])); ++i) {
    for (int percent : {10, 2}) b->Args({i, percent});
  }
  b->Unit(benchmark::kMillisecond)->Iterations(1);
}

}  // namespace

BENCHMARK(BM_Basin)->Apply(Sizes);
BENCHMARK(BM_Meshoptimizer)->Apply(Sizes);
BENCHMARK(BM_OpenMeshDecimater)->Apply(Sizes);
BENCHMARK(BM_SharedPlain)->Apply(SharedArgs);
BENCHMARK(BM_FandiskPreserve)->Arg(10)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(1);
BENCHMARK_MAIN();
