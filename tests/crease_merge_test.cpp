// merge_smooth_boundaries: boundaries snapped onto creases, regions merged across smooth boundaries.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "basin/crease_merge.hpp"
#include "basin/error.hpp"
#include "basin/segment.hpp"
#include "basin/shapes.hpp"
#include "test_helpers.hpp"

namespace basin {
namespace {

using test::distinct;
using test::irregular;

// Length of region boundary that is not on a crease (30 degrees, the default), and crease length off the boundaries.
std::pair<double, double> misfit(const Mesh& m, const std::vector<int32_t>& labels) {
  double off_crease = 0, off_boundary = 0;
  for (auto e : m.edges()) {
    if (m.is_boundary(e)) continue;
    const auto f0 = m.face_handle(m.halfedge_handle(e, 0)), f1 = m.face_handle(m.halfedge_handle(e, 1));
    const bool crease = (m.calc_face_normal(f0) | m.calc_face_normal(f1)) < std::cos(30.0 * M_PI / 180.0);
    const bool boundary = labels[f0.idx()] != labels[f1.idx()];
    if (boundary && !crease) off_crease += m.calc_edge_length(e);
    if (crease && !boundary) off_boundary += m.calc_edge_length(e);
  }
  return {off_crease, off_boundary};
}

// A cube whose six side labels are spoilt along the creases (faces beside an edge carry the neighbouring
// side's label): the snap puts every boundary back on the cube's edges, and no side merges into another.
TEST(CreaseMerge, SnapsJaggedBoundariesOntoCreases) {
  const Shape s = make_cube(irregular(12, 5));
  std::vector<int32_t> labels(s.face_patch.begin(), s.face_patch.end());
  // Spoil: every third face touching a crease takes the label of the face across the crease.
  const Mesh& m = s.mesh;
  int spoilt = 0;
  for (auto f : m.faces()) {
    if (f.idx() % 3) continue;
    for (auto h : m.fh_range(f)) {
      const auto g = m.opposite_face_handle(h);
      if (s.face_patch[g.idx()] != s.face_patch[f.idx()]) {
        labels[f.idx()] = s.face_patch[g.idx()];
        ++spoilt;
        break;
      }
    }
  }
  ASSERT_GT(spoilt, 20);
  ASSERT_GT(misfit(m, labels).first, 0.5);
  CreaseMergeReport r;
  const std::vector<int32_t> out = merge_smooth_boundaries(m, labels, {}, &r);
  EXPECT_EQ(r.regions_before, 6u);
  EXPECT_EQ(r.regions_after, 6u);
  EXPECT_EQ(distinct(out), 6u);
  const auto [off_crease, off_boundary] = misfit(m, out);
  EXPECT_DOUBLE_EQ(off_crease, 0.0);
  EXPECT_DOUBLE_EQ(off_boundary, 0.0);
  // Each output region is one of the cube's sides, exactly.
  for (auto f : m.faces()) {
    for (auto g : m.ff_range(f)) {
      EXPECT_EQ(out[f.idx()] == out[g.idx()], s.face_patch[f.idx()] == s.face_patch[g.idx()]);
    }
  }
}

// Regions split by a smooth boundary merge; those split by creases stay apart.
TEST(CreaseMerge, MergesAcrossSmoothBoundariesOnly) {
  const Shape torus = make_torus(irregular(24, 2));  // two patches, split along smooth equators
  std::vector<int32_t> tl(torus.face_patch.begin(), torus.face_patch.end());
  EXPECT_EQ(distinct(merge_smooth_boundaries(torus.mesh, tl)), 1u);
  CreaseMergeOptions none;
  none.min_crease_fraction = 0;
  EXPECT_EQ(distinct(merge_smooth_boundaries(torus.mesh, tl, none)), 2u);

  const Shape cyl = make_cylinder(irregular(16, 4));  // side and two caps, split by creases
  std::vector<int32_t> cl(cyl.face_patch.begin(), cyl.face_patch.end());
  EXPECT_EQ(distinct(merge_smooth_boundaries(cyl.mesh, cl)), 3u);
  // The cylinder's side split in two halves by a smooth cut: the halves merge, the caps stay.
  for (auto f : cyl.mesh.faces()) {
    if (cyl.face_patch[f.idx()] == 0 && cyl.mesh.calc_face_centroid(f)[0] > 0) cl[f.idx()] = 7;
  }
  ASSERT_EQ(distinct(cl), 4u);
  EXPECT_EQ(distinct(merge_smooth_boundaries(cyl.mesh, cl)), 3u);
}

// On the default segmentation of the generated CAD part, every region boundary ends up on a crease.
TEST(CreaseMerge, CadPartBoundariesAreCreases) {
  const Shape s = make_cad_part(irregular(24, 3));
  const Segmentation seg = segment(s.mesh);
  CreaseMergeReport r;
  const std::vector<int32_t> out = merge_smooth_boundaries(s.mesh, seg.face_labels, {}, &r);
  std::printf("cad part: %zu regions -> %zu, boundary off creases %.4f -> %.4f\n", r.regions_before,
              r.regions_after, misfit(s.mesh, seg.face_labels).first, misfit(s.mesh, out).first);
  EXPECT_EQ(r.regions_before, 11u);  // the part's 11 faces (top, 4 chamfers, 4 sides, bottom, hole)
  EXPECT_EQ(r.regions_after, 11u);   // all split by creases of 45 degrees or more: none merges
  EXPECT_DOUBLE_EQ(misfit(s.mesh, out).first, 0.0);
  EXPECT_EQ(out, merge_smooth_boundaries(s.mesh, seg.face_labels));  // deterministic
}

TEST(CreaseMerge, BadInputIsRefused) {
  const Shape s = make_cube(irregular(4, 1));
  std::vector<int32_t> labels(s.face_patch.begin(), s.face_patch.end());
  EXPECT_THROW(merge_smooth_boundaries(s.mesh, {1, 2, 3}), MeshError);
  CreaseMergeOptions o;
  o.min_crease_fraction = 1.5;
  EXPECT_THROW(merge_smooth_boundaries(s.mesh, labels, o), OptionError);
  o.min_crease_fraction = 0.5;
  o.crease_angle_deg = 0;
  EXPECT_THROW(merge_smooth_boundaries(s.mesh, labels, o), OptionError);
  // Labels are any integers; the output numbers regions 0.. by smallest face index.
  for (auto& l : labels) l = 1000 - 7 * l;
  const std::vector<int32_t> out = merge_smooth_boundaries(s.mesh, labels);
  EXPECT_EQ(out[0], 0);
  EXPECT_EQ(*std::max_element(out.begin(), out.end()), 5);
}

}  // namespace
}  // namespace basin
