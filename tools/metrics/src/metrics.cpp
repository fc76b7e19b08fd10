// Metrics between meshes: surface sampling, and the distances built on the core's closest-point hierarchy
// (basin/internal/bvh.hpp), with a segment hierarchy of the same kind for distances to feature curves.
#include "basin/metrics.hpp"

#include "basin/detail/bvh.hpp"
#include "basin/internal/chords.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>

#include "basin/error.hpp"

namespace basin {

namespace {

using detail::ClosestPoint;
using detail::FlatTriangles;
using detail::SegmentBvh;
using detail::TriangleBvh;
using detail::build_hierarchy;
using detail::flatten;
using detail::load3;
using detail::traverse;

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Sampling
// --------------------------------------------------------------------------------------------------

// Uniform double in [0, 1) from 53 random bits: unlike std::uniform_real_distribution, the same on every
// standard library.
double unit(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

Vec3 unit_normal(const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = OpenMesh::cross(b - a, c - a);
  const double len = n.norm();
  return len > 0 ? n / len : Vec3(0, 0, 0);
}

// Per face handle index: the unit normal from the corner positions (the stored normals may be stale).
std::vector<Vec3> face_normals(const Mesh& mesh) {
  std::vector<Vec3> normals(mesh.n_faces(), Vec3(0, 0, 0));
  for (Mesh::FaceHandle f : mesh.faces()) {
    auto h = mesh.halfedge_handle(f);
    const Vec3& a = mesh.point(mesh.from_vertex_handle(h));
    const Vec3& b = mesh.point(mesh.to_vertex_handle(h));
    const Vec3& c = mesh.point(mesh.to_vertex_handle(mesh.next_halfedge_handle(h)));
    normals[f.idx()] = unit_normal(a, b, c);
  }
  return normals;
}

SurfaceSamples sample_flat(const FlatTriangles& t, size_t count, uint32_t seed, const char* what) {
  if (count == 0) throw OptionError("metrics: the sample count must be >= 1");
  const size_t n = t.ids.size();
  std::vector<double> cumulative(n);
  double total = 0;
  for (size_t f = 0; f < n; ++f) {
    const double* c = &t.corners[9 * f];
    total += 0.5 * OpenMesh::cross(load3(c + 3) - load3(c), load3(c + 6) - load3(c)).norm();
    cumulative[f] = total;
  }
  if (!(total > 0) || !std::isfinite(total)) {
    throw MeshError(std::string("metrics: the ") + what + " mesh has no face of positive area");
  }
  // Jittered strata: sample k lies at (k + u) / count of the cumulative area, so every face gets its share of
  // samples (to within one) and the walk over faces is one linear merge.
  std::mt19937_64 rng(seed);
  SurfaceSamples s;
  s.points.resize(count);
  s.faces.resize(count);
  size_t f = 0;
  for (size_t k = 0; k < count; ++k) {
    const double at = (static_cast<double>(k) + unit(rng)) / static_cast<double>(count) * total;
    while (f + 1 < n && cumulative[f] <= at) ++f;
    const double* c = &t.corners[9 * f];
    // Uniform point in the triangle: sqrt of one variate picks the distance from the first corner.
    const double r1 = std::sqrt(unit(rng)), r2 = unit(rng);
    s.points[k] = load3(c) * (1 - r1) + load3(c + 3) * (r1 * (1 - r2)) + load3(c + 6) * (r1 * r2);
    s.faces[k] = t.ids[f];
  }
  return s;
}

// Distances from each sample to the hierarchy; with the hit faces if `hits` is given. The samples come in
// face order, so the previous answer plus the step between the two samples bounds the next distance (triangle
// inequality) and prunes most of the tree. Blocks of samples start afresh, so they run on any number of
// threads with the same result.
std::vector<double> distances(const SurfaceSamples& s, const TriangleBvh& bvh, std::vector<int32_t>* hits) {
  constexpr int64_t kBlock = 4096;
  const int64_t n = static_cast<int64_t>(s.points.size());
  std::vector<double> d(s.points.size());
  if (hits) hits->resize(s.points.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (int64_t block = 0; block < (n + kBlock - 1) / kBlock; ++block) {
    double prev_d = kInf;
    Vec3 prev_p(0, 0, 0);
    for (int64_t i = block * kBlock; i < std::min(n, (block + 1) * kBlock); ++i) {
      const Vec3& p = s.points[i];
      ClosestPoint c;
      if (std::isfinite(prev_d)) {
        const double bound = (prev_d + (p - prev_p).norm()) * (1 + 1e-12) + 1e-300;
        c = bvh.closest_within(p, bound);
      }
      if (c.index < 0) c = bvh.closest(p);  // the bound lost to rounding, or the block's first sample
      d[i] = c.distance;
      if (hits) (*hits)[i] = c.index;
      prev_d = c.distance;
      prev_p = p;
    }
  }
  return d;
}

OneSided summarise(const std::vector<double>& d, double diagonal) {
  OneSided o;
  double sum = 0, sum2 = 0;
  for (double x : d) {
    o.max = std::max(o.max, x);
    sum += x;
    sum2 += x * x;
  }
  const double n = static_cast<double>(d.size());
  o.max /= diagonal;
  o.mean = sum / n / diagonal;
  o.rms = std::sqrt(sum2 / n) / diagonal;
  return o;
}

double diagonal_of(const FlatTriangles& t) {
  double lo[3] = {kInf, kInf, kInf}, hi[3] = {-kInf, -kInf, -kInf};
  for (size_t i = 0; i < t.corners.size(); ++i) {
    lo[i % 3] = std::min(lo[i % 3], t.corners[i]);
    hi[i % 3] = std::max(hi[i % 3], t.corners[i]);
  }
  if (t.corners.empty()) return 0;
  return std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                   (hi[2] - lo[2]) * (hi[2] - lo[2]));
}

SurfaceComparison compare(const Mesh& reference, const Mesh& other, const SampleOptions& options,
                          bool want_back, bool want_normals) {
  const FlatTriangles ref = flatten(reference), oth = flatten(other);
  if (ref.ids.empty()) throw MeshError("metrics: the reference mesh has no face");
  if (oth.ids.empty()) throw MeshError("metrics: the other mesh has no face");
  const double diagonal = diagonal_of(ref);
  if (!(diagonal > 0)) throw MeshError("metrics: the reference mesh has a zero bounding-box diagonal");
  SurfaceComparison out;
  out.distance.diagonal = diagonal;
  out.distance.samples = options.samples;

  const SurfaceSamples s_ref = sample_flat(ref, options.samples, options.seed, "reference");
  const TriangleBvh bvh_other(other);
  std::vector<int32_t> hits;
  const std::vector<double> d_fwd = distances(s_ref, bvh_other, want_normals ? &hits : nullptr);
  out.distance.forward = summarise(d_fwd, diagonal);

  if (want_back) {
    // A different seed for the other side, so two identical meshes are not sampled at identical points.
    const SurfaceSamples s_oth = sample_flat(oth, options.samples, options.seed ^ 0x9e3779b9u, "other");
    const TriangleBvh bvh_ref(reference);
    const std::vector<double> d_bwd = distances(s_oth, bvh_ref, nullptr);
    out.distance.backward = summarise(d_bwd, diagonal);
    DistanceReport& r = out.distance;
    r.hausdorff = std::max(r.forward.max, r.backward.max);
    r.mean = 0.5 * (r.forward.mean + r.backward.mean);  // equal sample counts: the mean over all samples
    r.rms = std::sqrt(0.5 * (r.forward.rms * r.forward.rms + r.backward.rms * r.backward.rms));
  }

  if (want_normals) {
    const std::vector<Vec3> n_ref = face_normals(reference), n_oth = face_normals(other);
    std::vector<double> angle(hits.size());
    double sum = 0;
    for (size_t i = 0; i < hits.size(); ++i) {
      const double dot = std::clamp(OpenMesh::dot(n_ref[s_ref.faces[i]], n_oth[hits[i]]), -1.0, 1.0);
      angle[i] = std::acos(dot) * (180.0 / M_PI);
      sum += angle[i];
    }
    NormalDeviation& nd = out.normals;
    nd.samples = angle.size();
    nd.mean_deg = sum / static_cast<double>(angle.size());
    nd.max_deg = *std::max_element(angle.begin(), angle.end());
    const size_t k = std::min(angle.size() - 1, static_cast<size_t>(std::ceil(0.95 * angle.size())) - 1);
    std::nth_element(angle.begin(), angle.begin() + k, angle.end());
    nd.p95_deg = angle[k];
  }
  return out;
}

}  // namespace

namespace detail {

// ---- Segment hierarchy
// ------------------------------------------------------------------------------------------

SegmentBvh::SegmentBvh(const std::vector<Segment3>& segments) {
  if (segments.empty()) throw MeshError("metrics: cannot build a hierarchy over no segments");
  ends_.reserve(6 * segments.size());
  for (const Segment3& s : segments)
    ends_.insert(ends_.end(), {s.a[0], s.a[1], s.a[2], s.b[0], s.b[1], s.b[2]});
  ids_.resize(segments.size());
  std::iota(ids_.begin(), ids_.end(), 0);
  nodes_ = build_hierarchy(ends_, ids_, 2);
}

ClosestPoint SegmentBvh::closest_within(const Vec3& p, double bound) const {
  return traverse(nodes_, ids_, p, bound * bound, [this](int32_t i, const Vec3& q) {
    return closest_point_on_segment(q, load3(&ends_[6 * i]), load3(&ends_[6 * i + 3]));
  });
}

ClosestPoint SegmentBvh::closest(const Vec3& p) const {
  return closest_within(p, kInf);
}

}  // namespace detail

// ---- Surface distance
// -------------------------------------------------------------------------------------------

SurfaceSamples sample_surface(const Mesh& mesh, size_t count, uint32_t seed) {
  return sample_flat(flatten(mesh), count, seed, "sampled");
}

DistanceReport mesh_distance(const Mesh& reference, const Mesh& other, const SampleOptions& options) {
  return compare(reference, other, options, true, false).distance;
}

NormalDeviation normal_deviation(const Mesh& reference, const Mesh& other, const SampleOptions& options) {
  return compare(reference, other, options, false, true).normals;
}

namespace {

// Barycentric weights of p (a point on or near triangle a, b, c) by the areas of the sub-triangles in its
// plane; a degenerate triangle gives its first corner.
void barycentric(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c, double w[3]) {
  const Vec3 v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0 | v0, d01 = v0 | v1, d11 = v1 | v1, d20 = v2 | v0, d21 = v2 | v1;
  const double den = d00 * d11 - d01 * d01;
  if (!(den > 0)) {
    w[0] = 1, w[1] = w[2] = 0;
    return;
  }
  w[1] = std::clamp((d11 * d20 - d01 * d21) / den, 0.0, 1.0);
  w[2] = std::clamp((d00 * d21 - d01 * d20) / den, 0.0, 1.0 - w[1]);
  w[0] = 1 - w[1] - w[2];
}

const AttributeChannel& channel_of(const Mesh& mesh, const CornerAttributes& a, const std::string& name,
                                   const char* which) {
  const AttributeChannel* c = a.channel(name);
  if (!c) throw OptionError(std::string("attribute_error: the ") + which + " mesh has no " + name);
  if (a.corners.size() != 3 * mesh.n_faces()) {
    throw OptionError(std::string("attribute_error: the ") + which + " mesh's attributes do not fit its faces");
  }
  for (int32_t w : a.corners) {
    if (w < 0 || static_cast<size_t>(w) >= a.wedge_count()) {
      throw OptionError(std::string("attribute_error: the ") + which + " mesh has a wedge out of range");
    }
  }
  return *c;
}

// The channel's value at barycentric weights w of face f.
void value_at(const Mesh& mesh, const CornerAttributes& a, const AttributeChannel& c, int32_t f, const double w[3],
              double* out) {
  (void)mesh;
  for (int i = 0; i < c.width; ++i) out[i] = 0;
  for (int k = 0; k < 3; ++k) {
    const float* x = a.wedge(a.corners[3 * static_cast<size_t>(f) + k]) + c.offset;
    for (int i = 0; i < c.width; ++i) out[i] += w[k] * x[i];
  }
}

void corners_of(const Mesh& mesh, int32_t f, Vec3 p[3]) {
  int k = 0;
  for (auto v : mesh.fv_range(Mesh::FaceHandle(f))) p[k++] = mesh.point(v);
}

}  // namespace

AttributeError attribute_error(const Mesh& reference, const CornerAttributes& ra, const Mesh& other,
                               const CornerAttributes& oa, const std::string& channel,
                               const SampleOptions& options) {
  const AttributeChannel& rc = channel_of(reference, ra, channel, "reference");
  const AttributeChannel& oc = channel_of(other, oa, channel, "other");
  if (rc.width != oc.width) throw OptionError("attribute_error: " + channel + " has different widths");
  const detail::TriangleBvh bvh(reference);
  const SurfaceSamples samples = sample_surface(other, options.samples, options.seed);
  std::vector<double> diff(samples.points.size());
  const long n = static_cast<long>(samples.points.size());
  // How many faces a sample's neighbourhood search may visit (a bound for slivers and coarse outputs).
  constexpr size_t kMaxFaces = 256;
#ifdef _OPENMP
#pragma omp parallel
#endif
  {
    std::vector<int32_t> seen, queue;
#ifdef _OPENMP
#pragma omp for schedule(dynamic, 1024)
#endif
    for (long i = 0; i < n; ++i) {
      const Vec3& p = samples.points[i];
      Vec3 t[3];
      double w[3], a[4], b[4];
      corners_of(other, samples.faces[i], t);
      barycentric(p, t[0], t[1], t[2], w);
      value_at(other, oa, oc, samples.faces[i], w, a);
      const detail::ClosestPoint c = bvh.closest(p);
      // The sample stands for the input around its closest point as far as its own distance from it: where
      // that reaches over a seam (the closest point on the seam itself, or a seam moved by no more than the
      // output's error there), both sides' values are the input's, and the difference is to the nearest.
      auto difference_at = [&](int32_t f, const Vec3& q) {
        corners_of(reference, f, t);
        barycentric(q, t[0], t[1], t[2], w);
        value_at(reference, ra, rc, f, w, b);
        double d2 = 0;
        for (int k = 0; k < rc.width; ++k) d2 += (a[k] - b[k]) * (a[k] - b[k]);
        return std::sqrt(d2);
      };
      auto around = [&](const detail::ClosestPoint& start, double best) {
        best = std::min(best, difference_at(start.index, start.point));
        const double reach = 2 * start.distance * (1 + 1e-9) + 1e-12 * (1 + p.norm());
        seen.clear();
        queue.clear();
        queue.push_back(start.index);
        seen.push_back(start.index);
        for (size_t qi = 0; qi < queue.size() && best > 0 && queue.size() < kMaxFaces; ++qi) {
          for (auto g : reference.ff_range(Mesh::FaceHandle(queue[qi]))) {
            if (std::find(seen.begin(), seen.end(), g.idx()) != seen.end()) continue;
            seen.push_back(g.idx());
            corners_of(reference, g.idx(), t);
            const Vec3 q = detail::closest_point_on_triangle(p, t[0], t[1], t[2]);
            if ((q - p).norm() > reach) continue;
            best = std::min(best, difference_at(g.idx(), q));
            queue.push_back(g.idx());
          }
        }
        return best;
      };
      // The sample's face normal, before `t` is reused for the reference's faces.
      const Vec3 facing = OpenMesh::cross(t[1] - t[0], t[2] - t[0]);
      double best = around(c, std::numeric_limits<double>::infinity());
      // The closest point is not always on the surface the sample came from: where the output moved off
      // the input by its error, another part can be nearer (a button beside the casing an output face of
      // the casing stands for, the other side of a thin shell). The input surface facing the sample's
      // way (within 60 degrees) is searched too, and the nearer values count: an output that is its
      // input moved along its normals by 0.5% of the diagonal, with the input's values, had a 95th
      // percentile of 0.92 texture widths on a controller of 29 parts, and has 0.002 now.
      const double fn = facing.norm();
      if (best > 0 && fn > 0) {
        const detail::ClosestPoint cf = bvh.closest_facing(p, facing / fn, 0.5);
        if (cf.index >= 0 && cf.index != c.index) best = around(cf, best);
      }
      diff[i] = best;
    }
  }
  AttributeError e;
  e.samples = diff.size();
  if (diff.empty()) return e;
  double sum = 0;
  for (double d : diff) sum += d, e.max = std::max(e.max, d);
  e.mean = sum / static_cast<double>(diff.size());
  const size_t k95 = std::min(diff.size() - 1, static_cast<size_t>(0.95 * static_cast<double>(diff.size())));
  std::nth_element(diff.begin(), diff.begin() + static_cast<long>(k95), diff.end());
  e.p95 = diff[k95];
  return e;
}

SurfaceComparison compare_surfaces(const Mesh& reference, const Mesh& other, const SampleOptions& options) {
  return compare(reference, other, options, true, true);
}

// ---- Feature curves
// ---------------------------------------------------------------------------------------------

namespace {
Segment3 edge_segment(const Mesh& mesh, Mesh::EdgeHandle e) {
  const auto h = mesh.halfedge_handle(e, 0);
  return {mesh.point(mesh.from_vertex_handle(h)), mesh.point(mesh.to_vertex_handle(h))};
}
}  // namespace

std::vector<Segment3> label_boundary_segments(const Mesh& mesh, const std::vector<int>& face_labels) {
  if (face_labels.size() != mesh.n_faces()) {
    throw MeshError("metrics: " + std::to_string(face_labels.size()) + " face labels for a mesh of " +
                    std::to_string(mesh.n_faces()) + " faces");
  }
  std::vector<Segment3> out;
  for (Mesh::EdgeHandle e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const auto f0 = mesh.face_handle(mesh.halfedge_handle(e, 0)),
               f1 = mesh.face_handle(mesh.halfedge_handle(e, 1));
    if (face_labels[f0.idx()] != face_labels[f1.idx()]) out.push_back(edge_segment(mesh, e));
  }
  return out;
}

static_assert(BoundaryVertexNeeds::kMaxChordEdges == detail::kMaxChordEdges, "one chord limit for both");

BoundaryVertexNeeds boundary_vertex_needs(const Mesh& mesh, const std::vector<int>& face_labels,
                                          double tolerance) {
  if (face_labels.size() != mesh.n_faces()) {
    throw MeshError("metrics: " + std::to_string(face_labels.size()) + " face labels for a mesh of " +
                    std::to_string(mesh.n_faces()) + " faces");
  }
  if (!(tolerance >= 0)) throw OptionError("metrics: the boundary tolerance must be >= 0");
  std::vector<uint32_t> degree(mesh.n_vertices(), 0);  // boundary edges at each vertex
  auto on_boundary = [&](Mesh::HalfedgeHandle h) {
    const auto e = mesh.edge_handle(h);
    return !mesh.is_boundary(e) &&
           face_labels[mesh.face_handle(h).idx()] != face_labels[mesh.opposite_face_handle(h).idx()];
  };
  for (Mesh::EdgeHandle e : mesh.edges()) {
    const auto h = mesh.halfedge_handle(e, 0);
    if (!on_boundary(h)) continue;
    ++degree[mesh.from_vertex_handle(h).idx()];
    ++degree[mesh.to_vertex_handle(h).idx()];
  }
  BoundaryVertexNeeds needs;
  for (uint32_t d : degree) {
    needs.boundary_vertices += d > 0 ? 1 : 0;
    needs.junctions += d > 0 && d != 2 ? 1 : 0;
  }
  auto junction = [&](Mesh::VertexHandle v) { return degree[v.idx()] != 2; };
  needs.needed = detail::curve_vertices_needed(mesh, on_boundary, junction, tolerance);
  return needs;
}

std::vector<Segment3> sharp_edge_segments(const Mesh& mesh, double angle_deg) {
  if (!(angle_deg >= 0 && angle_deg <= 180))
    throw OptionError("metrics: the sharp-edge angle must be in [0, 180]");
  const std::vector<Vec3> normals = face_normals(mesh);
  const double cos_limit = std::cos(angle_deg * M_PI / 180.0);
  std::vector<Segment3> out;
  for (Mesh::EdgeHandle e : mesh.edges()) {
    if (mesh.is_boundary(e)) continue;
    const Vec3& n0 = normals[mesh.face_handle(mesh.halfedge_handle(e, 0)).idx()];
    const Vec3& n1 = normals[mesh.face_handle(mesh.halfedge_handle(e, 1)).idx()];
    if (n0.sqrnorm() == 0 || n1.sqrnorm() == 0) continue;  // a degenerate face has no angle
    if (OpenMesh::dot(n0, n1) < cos_limit) out.push_back(edge_segment(mesh, e));
  }
  return out;
}

std::vector<Segment3> mesh_edge_segments(const Mesh& mesh) {
  std::vector<Segment3> out;
  out.reserve(mesh.n_edges());
  for (Mesh::EdgeHandle e : mesh.edges()) out.push_back(edge_segment(mesh, e));
  return out;
}

BoundaryKeeping boundary_keeping(const std::vector<Segment3>& reference, const std::vector<Segment3>& output,
                                 double tolerance, double sample_spacing) {
  if (!(tolerance >= 0)) throw OptionError("metrics: the boundary tolerance must be >= 0");
  if (!(sample_spacing > 0) || !std::isfinite(sample_spacing)) {
    throw OptionError("metrics: the boundary sample spacing must be > 0");
  }
  BoundaryKeeping r;
  for (const Segment3& s : reference) r.length += (s.b - s.a).norm();
  if (!(r.length > 0)) {
    r.kept_fraction = 1;
    return r;
  }
  if (output.empty()) {
    r.hausdorff = kInf;
    return r;
  }
  const SegmentBvh bvh(output);
  double kept = 0;
  double prev_d = kInf;
  Vec3 prev_p(0, 0, 0);
  for (const Segment3& s : reference) {
    const double len = (s.b - s.a).norm();
    if (!(len > 0)) continue;
    const size_t n = std::max<size_t>(1, static_cast<size_t>(std::ceil(len / sample_spacing)));
    const double w = len / static_cast<double>(n);
    for (size_t i = 0; i < n; ++i) {
      const Vec3 p = s.a + (s.b - s.a) * ((static_cast<double>(i) + 0.5) / static_cast<double>(n));
      ClosestPoint c;
      if (std::isfinite(prev_d))
        c = bvh.closest_within(p, (prev_d + (p - prev_p).norm()) * (1 + 1e-12) + 1e-300);
      if (c.index < 0) c = bvh.closest(p);
      if (c.distance <= tolerance) kept += w;
      r.hausdorff = std::max(r.hausdorff, c.distance);
      prev_d = c.distance;
      prev_p = p;
    }
  }
  r.kept_fraction = std::min(1.0, kept / r.length);
  return r;
}

}  // namespace basin
