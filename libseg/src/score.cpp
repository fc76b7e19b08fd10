#include "basin/score.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <utility>

#include "basin/error.hpp"
#include "basin/topology.hpp"

namespace basin {

namespace {

// Labels renumbered 0..n-1 in order of value, so the tables below are dense.
std::vector<int32_t> dense_labels(const std::vector<int32_t>& labels, int32_t& count) {
  std::vector<int32_t> values(labels);
  std::sort(values.begin(), values.end());
  values.erase(std::unique(values.begin(), values.end()), values.end());
  count = static_cast<int32_t>(values.size());
  std::vector<int32_t> out(labels.size());
  for (size_t f = 0; f < labels.size(); ++f) {
    out[f] = static_cast<int32_t>(std::lower_bound(values.begin(), values.end(), labels[f]) - values.begin());
  }
  return out;
}

// Every metric is a function of the contingency table n_ij (area labelled i by S1 and j by S2) and its
// margins a_i, b_j: the table has one cell per overlapping pair, so scoring is O(F log F) in the faces.
struct Contingency {
  std::map<std::pair<int32_t, int32_t>, double> cell;
  std::vector<double> row, col;  // a_i (pred), b_j (ref)
  double total = 0, self_pairs = 0;  // sum of areas, sum of squared areas
};

// Sum over cells of n_ij (margin - n_ij) / margin, margin the cell's row (or column) sum: the area-weighted
// total of E(S1, S2, f) over faces f (every face of cell ij has the same E).
double refinement_error(const Contingency& c, bool rows) {
  double sum = 0;
  for (const auto& [key, n] : c.cell) {
    const double m = rows ? c.row[key.first] : c.col[key.second];
    if (m > 0) sum += n * (m - n) / m;
  }
  return sum;
}

// D_H(S1 => S2) of Chen et al.: for each region of S2 (columns when `over_columns`), its area outside the
// region of S1 that overlaps it most.
double directed_hamming(const Contingency& c, bool over_columns) {
  const size_t n = over_columns ? c.col.size() : c.row.size();
  std::vector<double> best(n, 0.0);
  for (const auto& [key, v] : c.cell) {
    const int32_t r = over_columns ? key.second : key.first;
    best[r] = std::max(best[r], v);
  }
  double sum = 0;
  for (size_t r = 0; r < n; ++r) sum += (over_columns ? c.col[r] : c.row[r]) - best[r];
  return sum;
}

}  // namespace

SegmentationScore score_segmentation(const std::vector<int32_t>& pred, const std::vector<int32_t>& ref,
                                     const std::vector<double>& face_area) {
  if (pred.empty()) throw OptionError("score: the segmentation has no faces");
  if (pred.size() != ref.size()) {
    throw OptionError("score: " + std::to_string(pred.size()) + " predicted labels but " +
                      std::to_string(ref.size()) + " reference labels");
  }
  if (!face_area.empty() && face_area.size() != pred.size()) {
    throw OptionError("score: " + std::to_string(face_area.size()) + " face areas for " +
                      std::to_string(pred.size()) + " faces");
  }
  int32_t np = 0, nr = 0;
  const std::vector<int32_t> p = dense_labels(pred, np), r = dense_labels(ref, nr);
  Contingency c;
  c.row.assign(np, 0.0);
  c.col.assign(nr, 0.0);
  for (size_t f = 0; f < p.size(); ++f) {
    const double a = face_area.empty() ? 1.0 : face_area[f];
    if (!(a >= 0) || !std::isfinite(a)) throw OptionError("score: face areas must be finite and >= 0");
    c.cell[{p[f], r[f]}] += a;
    c.row[p[f]] += a;
    c.col[r[f]] += a;
    c.total += a;
    c.self_pairs += a * a;
  }
  if (!(c.total > 0)) throw OptionError("score: the faces have no area");

  SegmentationScore s;
  // Rand index over unordered pairs of distinct faces, each pair weighted by the product of the two areas.
  // The weight of pairs together in S1 is (sum a_i^2 - sum w_f^2) / 2, in both (sum n_ij^2 - sum w_f^2) / 2,
  // so pairs together in exactly one weigh (sum a_i^2 + sum b_j^2 - 2 sum n_ij^2) / 2: the self pairs cancel.
  double sa = 0, sb = 0, sn = 0;
  for (double a : c.row) sa += a * a;
  for (double b : c.col) sb += b * b;
  for (const auto& kv : c.cell) sn += kv.second * kv.second;
  const double pairs = (c.total * c.total - c.self_pairs) / 2;
  s.rand_index_error = pairs > 0 ? std::max(0.0, (sa + sb - 2 * sn) / 2) / pairs : 0.0;

  s.hamming_rm = directed_hamming(c, true) / c.total;
  s.hamming_rf = directed_hamming(c, false) / c.total;
  s.hamming = (s.hamming_rm + s.hamming_rf) / 2;

  // E(pred, ref, f) uses pred's region (rows); E(ref, pred, f) the reference's (columns).
  const double e_pred = refinement_error(c, true), e_ref = refinement_error(c, false);
  s.gce = std::min(e_pred, e_ref) / c.total;
  double local = 0;
  for (const auto& [key, n] : c.cell) {
    const double a = c.row[key.first], b = c.col[key.second];
    local += n * std::min((a - n) / a, (b - n) / b);
  }
  s.lce = local / c.total;
  return s;
}

SegmentationScore score_segmentation(const std::vector<int32_t>& pred,
                                     const std::vector<std::vector<int32_t>>& refs,
                                     const std::vector<double>& face_area) {
  if (refs.empty()) throw OptionError("score: no reference segmentation");
  SegmentationScore mean;
  for (const auto& ref : refs) {
    const SegmentationScore s = score_segmentation(pred, ref, face_area);
    mean.rand_index_error += s.rand_index_error;
    mean.hamming += s.hamming;
    mean.hamming_rm += s.hamming_rm;
    mean.hamming_rf += s.hamming_rf;
    mean.gce += s.gce;
    mean.lce += s.lce;
  }
  const double n = static_cast<double>(refs.size());
  for (double* x : {&mean.rand_index_error, &mean.hamming, &mean.hamming_rm, &mean.hamming_rf, &mean.gce,
                    &mean.lce}) {
    *x /= n;
  }
  return mean;
}

CreaseAgreement crease_agreement(const Topology& topo, const std::vector<int32_t>& face_labels, double sharp_deg,
                                 double bent_deg) {
  if (face_labels.size() != static_cast<size_t>(topo.face_count)) {
    throw OptionError("crease_agreement: " + std::to_string(face_labels.size()) + " labels for " +
                      std::to_string(topo.face_count) + " faces");
  }
  for (double a : {sharp_deg, bent_deg}) {
    if (!(a >= 0 && a <= 180)) throw OptionError("crease_agreement: an angle is outside [0, 180] degrees");
  }
  const double sharp = sharp_deg * M_PI / 180, bent = bent_deg * M_PI / 180;
  double sharp_len = 0, sharp_cut = 0, boundary_len = 0, boundary_bent = 0;
  for (int32_t e = 0; e < topo.edge_count; ++e) {
    const int32_t f0 = topo.edge_face[2 * e], f1 = topo.edge_face[2 * e + 1];
    if (f0 < 0 || f1 < 0) continue;
    const Vec3 d = topo.position[topo.edge_vertex[2 * e]] - topo.position[topo.edge_vertex[2 * e + 1]];
    const double len = d.norm(), angle = topo.edge_angle(e);
    const bool cut = face_labels[f0] != face_labels[f1];
    if (angle > sharp) {
      sharp_len += len;
      if (cut) sharp_cut += len;
    }
    if (cut) {
      boundary_len += len;
      if (angle > bent) boundary_bent += len;
    }
  }
  CreaseAgreement out;
  out.sharp_deg = sharp_deg;
  out.bent_deg = bent_deg;
  out.sharp_length = sharp_len;
  out.boundary_length = boundary_len;
  if (sharp_len > 0) out.crease_recall = sharp_cut / sharp_len;
  if (boundary_len > 0) out.boundary_precision = boundary_bent / boundary_len;
  return out;
}

}  // namespace basin
