// Fuzz target for the NRRD volume reader (basin::read_nrrd, attached data), followed, for a small volume, by
// what the CLI does with one: marching cubes at an iso-value between the samples' extremes, the curvature
// from the volume, and the mesh build. basin::Error is an expected answer; anything else is a finding.
#include <algorithm>
#include <cmath>
#include <cstdint>

#include "basin/error.hpp"
#include "basin/volume.hpp"
#include "fuzz_common.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace basin;
  const std::string& path = fuzz::scratch_path("nrrd");
  if (!fuzz::write_scratch(path, data, size)) return 0;
  Volume v;
  try {
    v = read_nrrd(path);
  } catch (const Error&) {
    return 0;
  }
  if (v.values.size() != v.size()) fuzz::invariant_failed("read_nrrd returned the wrong number of samples");
  if (v.size() > 32 * 32 * 32) return 0;
  float lo = INFINITY, hi = -INFINITY;
  for (float x : v.values) {
    if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
  }
  IsosurfaceOptions iso;
  iso.iso = lo <= hi ? 0.5 * (static_cast<double>(lo) + hi) : 0.0;
  iso.inside = (data[size - 1] & 1) ? Inside::kBelow : Inside::kAbove;
  try {
    const VolumeSurface s = volume_surface(v, iso);
    if (s.curvature.total.size() != s.mesh.n_vertices()) fuzz::invariant_failed("one curvature per vertex");
  } catch (const Error&) {
  }
  return 0;
}
