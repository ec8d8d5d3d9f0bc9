// Cross-sections of hand-built meshes: loop metrics, gap closing, region merging, inner
// mode, filters, the plane-to-plane sweep and point_in_polygon.
#include "algo/cross_sections.h"
#include "algo/level_sets.h"
#include "cross_sections/test_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <initializer_list>
#include <utility>

namespace bodyskel {
namespace {

using namespace test_shapes;

// Horizontal planes z = first + k * step through `mesh`, TBB engine.
std::vector<PlaneSection> slice_z(const Mesh& mesh, LevelSpacing spacing, float scale,
                                  const CrossSectionOptions& opt = {}) {
  const auto engine = make_tbb_level_sets();
  const LevelSets sets = engine->compute(LevelSetQuery::slices(mesh, Vec3::UnitZ(), spacing));
  return build_cross_sections(sets, PlaneBasis::for_direction(Vec3::UnitZ()), scale, opt);
}

// The slice of a ring cylinder is the regular n-gon through its ring vertices (cuts on
// the diagonals lie on the n-gon's chords), so its area and circularity are known.
double ngon_area(double r, int n) { return 0.5 * n * r * r * std::sin(2 * kPi / n); }
double ngon_circularity(int n) { return kPi / (n * std::tan(kPi / n)); }

TEST(Fixtures, RingTubesAndVoxelsAreClosedAndOutward) {
  const Mesh cyl = cylinder(0.1f, 1.0f, 64, 7).mesh;
  EXPECT_TRUE(is_closed_manifold(cyl));
  EXPECT_NEAR(signed_volume(cyl), ngon_area(0.1, 64) * 1.0, 1e-6);
  const Mesh cap = capsule(0.1f, 0.5f, 32, 8, 10).mesh;
  EXPECT_TRUE(is_closed_manifold(cap));
  EXPECT_GT(signed_volume(cap), 0.0);
  const Mesh sphere = uv_sphere(0.5f, 32, 8, Vec3(1, 2, 3));
  EXPECT_TRUE(is_closed_manifold(sphere));
  EXPECT_NEAR(signed_volume(sphere), 4 * kPi / 3 * 0.125, 0.02 * 4 * kPi / 3 * 0.125);
  EXPECT_TRUE(bounds(sphere).lo.isApprox(Vec3(0.5f, 1.5f, 2.5f), 1e-6f));
  const Mesh cube = voxel_surface(2, 1, 1, [](int, int, int) { return true; }, 0.5f);
  EXPECT_TRUE(is_closed_manifold(cube));
  EXPECT_NEAR(signed_volume(cube), 0.25, 1e-6);
}

TEST(CrossSections, ClosedCylinderGivesOneRoundLoopPerPlane) {
  constexpr int n = 64;
  constexpr float r = 0.1f, cx = 0.3f, cy = -0.2f;
  // 7 ring bands, so planes fall at varying heights within a band.
  const Mesh mesh = cylinder(r, 1.0f, n, 7, true, cx, cy).mesh;
  const auto planes = slice_z(mesh, {0.05f, 0.1f, 10}, 1.0f);
  ASSERT_EQ(planes.size(), 10u);
  // Tessellation: the inscribed n-gon is short of pi r^2 by (2 pi / n)^2 / 6 relative.
  const double tess = std::pow(2 * kPi / n, 2) / 6;
  for (const PlaneSection& p : planes) {
    SCOPED_TRACE(p.value);
    ASSERT_EQ(p.loops.size(), 1u);
    ASSERT_EQ(p.regions.size(), 1u);
    EXPECT_EQ(p.kept_regions(), 1);
    const Loop& loop = p.loops[0];
    EXPECT_FALSE(loop.gap_closed);
    EXPECT_NEAR(loop.area, ngon_area(r, n), 1e-5 * ngon_area(r, n));
    EXPECT_NEAR(loop.area / (kPi * r * r), 1.0, 1.01 * tess);
    EXPECT_NEAR(loop.circularity, ngon_circularity(n), 1e-4);
    EXPECT_GT(loop.circularity, 0.99f);
    EXPECT_NEAR(loop.perimeter, 2 * n * r * std::sin(kPi / n), 1e-5);
    EXPECT_NEAR(loop.centroid.x(), cx, 1e-5);
    EXPECT_NEAR(loop.centroid.y(), cy, 1e-5);
    EXPECT_NEAR(loop.lo.x(), cx - r, 1e-5);
    EXPECT_NEAR(loop.hi.y(), cy + r, 1e-5);
    // Every listed triangle straddles the plane.
    ASSERT_EQ(loop.triangles.size(), loop.points.size());
    for (uint32_t t : loop.triangles) {
      float lo = 1e9f, hi = -1e9f;
      for (uint32_t v : mesh.triangles[t]) lo = std::min(lo, mesh.positions[v].z()), hi = std::max(hi, mesh.positions[v].z());
      EXPECT_LT(lo, p.value);
      EXPECT_GE(hi, p.value);
    }
    const Region& reg = p.regions[0];
    EXPECT_EQ(reg.loops, std::vector<uint32_t>{0});
    EXPECT_FLOAT_EQ(reg.area, loop.area);
  }
}

TEST(CrossSections, BoxGivesASquare) {
  // 3 x 3 x 5 cells of 0.1: a 0.3 x 0.3 column.
  const Mesh box = voxel_surface(3, 3, 5, [](int, int, int) { return true; }, 0.1f);
  const auto planes = slice_z(box, {0.025f, 0.1f, 5}, 0.5f);
  for (const PlaneSection& p : planes) {
    ASSERT_EQ(p.loops.size(), 1u);
    EXPECT_NEAR(p.loops[0].area, 0.09, 1e-6);
    EXPECT_NEAR(p.loops[0].perimeter, 1.2, 1e-5);
    EXPECT_NEAR(p.loops[0].circularity, kPi / 4, 1e-5);
    EXPECT_NEAR(p.loops[0].centroid.x(), 0.15, 1e-6);
    EXPECT_EQ(p.kept_regions(), 1);
  }
}

TEST(CrossSections, DisjointCylindersAreTwoRegions) {
  const Mesh mesh = merged(cylinder(0.1f, 1.0f, 48, 5, true, -0.3f, 0).mesh,
                           cylinder(0.1f, 1.0f, 48, 5, true, 0.3f, 0).mesh);
  for (const PlaneSection& p : slice_z(mesh, {0.05f, 0.1f, 10}, 1.0f)) {
    ASSERT_EQ(p.regions.size(), 2u);
    EXPECT_EQ(p.kept_regions(), 2);
    EXPECT_NEAR(std::abs(p.regions[0].centroid.x()), 0.3, 1e-5);
    EXPECT_NEAR(p.regions[0].centroid.x() + p.regions[1].centroid.x(), 0.0, 1e-5);
  }
}

TEST(CrossSections, IntersectingShellsMergeIntoOneRegion) {
  // Two closed cylinders that interpenetrate (a sleeve through an arm): loops overlap
  // without either containing the other.
  const Mesh mesh = merged(cylinder(0.1f, 1.0f, 48, 5, true, 0, 0).mesh,
                           cylinder(0.08f, 1.0f, 48, 5, true, 0.15f, 0).mesh);
  for (const PlaneSection& p : slice_z(mesh, {0.05f, 0.1f, 10}, 1.0f)) {
    ASSERT_EQ(p.loops.size(), 2u);
    ASSERT_EQ(p.regions.size(), 1u);
    const Region& reg = p.regions[0];
    ASSERT_EQ(reg.loops.size(), 2u);
    EXPECT_GT(p.loops[reg.loops[0]].area, p.loops[reg.loops[1]].area);  // largest first
    EXPECT_FLOAT_EQ(reg.area, p.loops[reg.loops[0]].area);
    EXPECT_NEAR(reg.centroid.x(), 0.0, 1e-5);  // of the largest loop
    EXPECT_NEAR(reg.lo.x(), -0.1, 1e-5);        // box of all loops
    EXPECT_NEAR(reg.hi.x(), 0.23, 1e-5);
  }
}

TEST(CrossSections, NestedShellsAreOneRegionAndInnerModeKeepsTheInnerLoop) {
  constexpr float r_out = 0.3f, r_in = 0.1f;
  const Mesh mesh = merged(cylinder(r_out, 1.0f, 64, 5).mesh, cylinder(r_in, 1.0f, 64, 5).mesh);
  const LevelSpacing spacing{0.05f, 0.1f, 10};
  for (const PlaneSection& p : slice_z(mesh, spacing, 1.0f)) {
    ASSERT_EQ(p.loops.size(), 2u);
    ASSERT_EQ(p.regions.size(), 1u);
    EXPECT_NEAR(p.regions[0].area, ngon_area(r_out, 64), 1e-6);
  }
  CrossSectionOptions inner;
  inner.inner = true;
  for (const PlaneSection& p : slice_z(mesh, spacing, 1.0f, inner)) {
    ASSERT_EQ(p.loops.size(), 2u);  // loops are all listed; the outer is in no region
    ASSERT_EQ(p.regions.size(), 1u);
    ASSERT_EQ(p.regions[0].loops.size(), 1u);
    EXPECT_NEAR(p.loops[p.regions[0].loops[0]].area, ngon_area(r_in, 64), 1e-6);
    EXPECT_NEAR(p.regions[0].area, ngon_area(r_in, 64), 1e-6);
  }
  // inner_below: only planes below it are read in inner mode.
  inner.inner_below = 0.5f;
  for (const PlaneSection& p : slice_z(mesh, spacing, 1.0f, inner)) {
    ASSERT_EQ(p.regions.size(), 1u);
    EXPECT_EQ(p.regions[0].loops.size(), p.value < 0.5f ? 1u : 2u) << p.value;
  }
}

TEST(CrossSections, InnerModeKeepsAShellAroundOnlyASpeck) {
  // The inner loop covers 1 % of the outer one, under inner_fill (2 %): a speck, so the
  // outer loop stays and the two form one region.
  const Mesh mesh = merged(cylinder(0.3f, 1.0f, 64, 5).mesh, cylinder(0.03f, 1.0f, 64, 5, true, 0.1f, 0).mesh);
  CrossSectionOptions inner;
  inner.inner = true;
  for (const PlaneSection& p : slice_z(mesh, {0.05f, 0.1f, 10}, 1.0f, inner)) {
    ASSERT_EQ(p.regions.size(), 1u);
    EXPECT_EQ(p.regions[0].loops.size(), 2u);
    EXPECT_NEAR(p.regions[0].area, ngon_area(0.3, 64), 1e-6);
  }
}

// Triangles of a ring tube's band i (between rings i and i+1), segments [j0, j1).
std::vector<uint32_t> band_triangles(const TubeMesh& t, uint32_t i, uint32_t j0, uint32_t j1) {
  std::vector<uint32_t> out;
  for (uint32_t j = j0; j < j1; ++j) out.push_back(2 * (i * t.segments + j)), out.push_back(2 * (i * t.segments + j) + 1);
  return out;
}

// The triangles of band i over segment ranges [j0, j1), each range taken from 0 to n.
std::vector<uint32_t> band_triangles(const TubeMesh& t, uint32_t i,
                                     std::initializer_list<std::pair<uint32_t, uint32_t>> ranges) {
  std::vector<uint32_t> out;
  for (const auto& [j0, j1] : ranges)
    for (uint32_t tri : band_triangles(t, i, j0, j1)) out.push_back(tri);
  return out;
}

// Band 5 torn on two opposite sides, 2 of 64 segments each (segments 0-1 and 32-33).
std::vector<uint32_t> opposite_tears(const TubeMesh& t) { return band_triangles(t, 5, {{0, 2}, {32, 34}}); }

Mesh without_triangles(Mesh m, std::vector<uint32_t> drop) {
  std::sort(drop.begin(), drop.end(), std::greater<>());
  for (uint32_t t : drop) m.triangles.erase(m.triangles.begin() + t);
  return m;
}

TEST(CrossSections, SmallHoleIsClosedOverTheGap) {
  // Open tube (no caps), r = 0.1, rings every 0.1; two segments of band 3 (z 0.3-0.4)
  // removed: a hole 2 segments (0.02) wide, under max_gap (0.04 of stature 1).
  constexpr int n = 64;
  const TubeMesh tube = cylinder(0.1f, 1.0f, n, 10, false);
  const Mesh mesh = without_triangles(tube.mesh, band_triangles(tube, 3, 10, 12));
  for (const PlaneSection& p : slice_z(mesh, {0.05f, 0.1f, 10}, 1.0f)) {
    SCOPED_TRACE(p.value);
    ASSERT_EQ(p.loops.size(), 1u);
    ASSERT_EQ(p.kept_regions(), 1);
    const bool through_hole = p.value > 0.3f && p.value < 0.4f;
    EXPECT_EQ(p.loops[0].gap_closed, through_hole);
    EXPECT_EQ(p.loops[0].points.size(), p.loops[0].triangles.size() + (through_hole ? 1 : 0));
    // The gap is bridged by a straight segment: at most the two missing chords' sliver.
    EXPECT_NEAR(p.loops[0].area, ngon_area(0.1, n), through_hole ? 0.01 * ngon_area(0.1, n) : 1e-6);
    EXPECT_GT(p.loops[0].circularity, 0.98f);
  }
}

TEST(CrossSections, ChainsSplitByTwoHolesAreJoined) {
  // Holes on opposite sides cut the loop into two open halves; they are joined end to
  // end (one of them reversed if need be) into one loop.
  constexpr int n = 64;
  const TubeMesh tube = cylinder(0.1f, 1.0f, n, 10, false);
  const auto planes = slice_z(without_triangles(tube.mesh, opposite_tears(tube)), {0.55f, 1.0f, 1}, 1.0f);
  ASSERT_EQ(planes[0].loops.size(), 1u);
  EXPECT_TRUE(planes[0].loops[0].gap_closed);
  EXPECT_NEAR(planes[0].loops[0].area, ngon_area(0.1, n), 0.02 * ngon_area(0.1, n));
  // The two bridged gaps run through no triangle.
  EXPECT_EQ(planes[0].loops[0].points.size(), planes[0].loops[0].triangles.size() + 2);
}

TEST(CrossSections, HalvesOfOppositeWindingAreJoinedEndToEnd) {
  // The tube of ChainsSplitByTwoHolesAreJoined with one half's triangles flipped: the two
  // halves' chains run the same way round in space only if one is reversed, and an
  // end-to-end join (kReversedJoinPenalty) still closes the section.
  constexpr int n = 64;
  const TubeMesh tube = cylinder(0.1f, 1.0f, n, 10, false);
  Mesh mesh = tube.mesh;
  for (uint32_t i = 0; i < 10; ++i)
    for (uint32_t t : band_triangles(tube, i, 2, 32)) std::swap(mesh.triangles[t][1], mesh.triangles[t][2]);
  const auto planes = slice_z(without_triangles(mesh, opposite_tears(tube)), {0.55f, 1.0f, 1}, 1.0f);
  ASSERT_EQ(planes[0].loops.size(), 1u);
  EXPECT_NEAR(planes[0].loops[0].area, ngon_area(0.1, n), 0.02 * ngon_area(0.1, n));
}

TEST(CrossSections, OverlappingShellsTornAtOneHeightAreNotJoinedAcross) {
  // Two open tubes one inside the other, 0.004 apart (a shirt over the skin), both torn
  // on opposite sides (2 of 64 segments, a gap of 0.02): each half's ends lie beside the
  // other shell's, 5 times nearer than across the tear. Joining those is a hairpin that
  // leaves a sliver of no area; each shell is closed over its own tears instead.
  constexpr int n = 64;
  const auto torn = [&](float r) {
    const TubeMesh tube = cylinder(r, 1.0f, n, 10, false);
    return without_triangles(tube.mesh, opposite_tears(tube));
  };
  const auto planes = slice_z(merged(torn(0.1f), torn(0.104f)), {0.55f, 1.0f, 1}, 1.0f);
  ASSERT_EQ(planes[0].loops.size(), 2u);
  std::vector<float> areas{planes[0].loops[0].area, planes[0].loops[1].area};
  std::sort(areas.begin(), areas.end());
  EXPECT_NEAR(areas[0], ngon_area(0.1, n), 0.02 * ngon_area(0.1, n));
  EXPECT_NEAR(areas[1], ngon_area(0.104, n), 0.02 * ngon_area(0.104, n));
  EXPECT_EQ(planes[0].kept_regions(), 1);  // nested: one region
}

TEST(CrossSections, TwoLimbsTornWhereTheyFaceEachOtherStayTwo) {
  // Two open tubes r = 0.1, 0.01 apart (two legs just below the crotch), each torn on the
  // side facing the other (2 of 64 segments, a gap of 0.02): the facing ends of the two
  // tears are 0.011 apart, nearer than each tear's own. A bridge between the legs would
  // turn by 90 degrees at both ends and make one section of both; each leg is closed over
  // its own tear instead.
  constexpr int n = 64;
  const auto leg = [&](float cx, uint32_t facing) {
    const TubeMesh tube = cylinder(0.1f, 1.0f, n, 10, false, cx);
    const uint32_t before = (facing + n - 1) % n;
    return without_triangles(tube.mesh, band_triangles(tube, 5, {{facing, facing + 1}, {before, before + 1}}));
  };
  // Segment j spans angles 2 pi j / n to 2 pi (j + 1) / n: the left tube faces +x
  // (segments 63 and 0), the right one -x (31 and 32).
  const auto planes = slice_z(merged(leg(-0.105f, 0), leg(0.105f, n / 2)), {0.55f, 1.0f, 1}, 1.0f);
  ASSERT_EQ(planes[0].loops.size(), 2u);
  for (const Loop& loop : planes[0].loops) {
    EXPECT_TRUE(loop.gap_closed);
    EXPECT_NEAR(loop.area, ngon_area(0.1, n), 0.02 * ngon_area(0.1, n));
  }
  EXPECT_EQ(planes[0].kept_regions(), 2);
}

TEST(CrossSections, ScrapsMostlyBridgedAreNoLoop) {
  // All of band 5 but two arcs of 2 segments each (0.02 long, 0.02 apart) removed, and
  // max_gap raised to 0.1 so that both the gap between the arcs and the one back to the
  // first (0.058) may be bridged: the loop would be two thirds bridge, a made-up crumb.
  constexpr int n = 64;
  const TubeMesh tube = cylinder(0.1f, 1.0f, n, 10, false);
  CrossSectionOptions wide;
  wide.max_gap = 0.1f;
  const Mesh scraps = without_triangles(tube.mesh, band_triangles(tube, 5, {{2, 4}, {6, n}}));
  EXPECT_TRUE(slice_z(scraps, {0.55f, 1.0f, 1}, 1.0f, wide)[0].loops.empty());
  // The same tear 2 segments wide leaves a loop that is mostly the tube's own outline.
  const Mesh torn = without_triangles(tube.mesh, band_triangles(tube, 5, 2, 4));
  EXPECT_EQ(slice_z(torn, {0.55f, 1.0f, 1}, 1.0f, wide)[0].loops.size(), 1u);
}

TEST(CrossSections, WideHoleClosesOnlyUnderMaxHole) {
  // 8 segments missing: a gap of 2 r sin(pi/8) = 0.077 > max_gap 0.04, but under max_hole
  // 0.10 and a quarter of the chain's length (0.55): the chain is closed on itself.
  const TubeMesh tube = cylinder(0.1f, 1.0f, 64, 10, false);
  const Mesh mesh = without_triangles(tube.mesh, band_triangles(tube, 3, 10, 18));
  const auto planes = slice_z(mesh, {0.35f, 0.1f, 2}, 1.0f);
  ASSERT_EQ(planes[0].loops.size(), 1u);  // through the hole
  EXPECT_TRUE(planes[0].loops[0].gap_closed);
  EXPECT_NEAR(planes[0].loops[0].area, 0.0314f, 0.002f);  // the circle less a sliver
  EXPECT_EQ(planes[1].loops.size(), 1u);  // above it
  CrossSectionOptions narrow;
  narrow.max_hole = 0.05f;
  EXPECT_TRUE(slice_z(mesh, {0.35f, 0.1f, 1}, 1.0f, narrow)[0].loops.empty());
  CrossSectionOptions wide;
  wide.max_gap = 0.1f;
  wide.max_hole = 0;
  EXPECT_EQ(slice_z(mesh, {0.35f, 0.1f, 1}, 1.0f, wide)[0].loops.size(), 1u);
}

TEST(CrossSections, OpenSheetsGiveNoLoops) {
  // A vertical strip 1 wide (x 0..1, y = 0, z 0..1) and a half cylinder (a cape).
  Mesh strip;
  constexpr int nx = 20, nz = 10;
  for (int k = 0; k <= nz; ++k)
    for (int i = 0; i <= nx; ++i) strip.positions.emplace_back(float(i) / nx, 0.0f, float(k) / nz);
  for (int k = 0; k < nz; ++k)
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = k * (nx + 1) + i, b = a + 1, c = a + nx + 1, d = c + 1;
      strip.triangles.push_back({a, b, d});
      strip.triangles.push_back({a, d, c});
    }
  for (const PlaneSection& p : slice_z(strip, {0.05f, 0.1f, 10}, 1.0f)) EXPECT_TRUE(p.loops.empty()) << p.value;

  const TubeMesh tube = cylinder(0.2f, 1.0f, 64, 10, false);
  std::vector<uint32_t> back;
  for (uint32_t i = 0; i < 10; ++i)
    for (uint32_t t : band_triangles(tube, i, 32, 64)) back.push_back(t);
  for (const PlaneSection& p : slice_z(without_triangles(tube.mesh, back), {0.05f, 0.1f, 10}, 1.0f))
    EXPECT_TRUE(p.loops.empty()) << p.value;
}

TEST(CrossSections, AreaFilterDropsATinyCylinder) {
  // stature 1: min_area 7.8e-6; the thin cylinder's section is pi 0.001^2 = 3.1e-6.
  const Mesh mesh = merged(cylinder(0.1f, 1.0f, 32, 5).mesh, cylinder(0.001f, 1.0f, 32, 5, true, 0.5f, 0).mesh);
  for (const PlaneSection& p : slice_z(mesh, {0.05f, 0.1f, 10}, 1.0f)) {
    ASSERT_EQ(p.regions.size(), 2u);
    EXPECT_EQ(p.kept_regions(), 1);
    for (const Region& r : p.regions) EXPECT_EQ(r.kept, r.area > 1e-3f) << r.area;
  }
  // Thresholds scale with stature^2: at stature 0.5 the thin one passes.
  for (const PlaneSection& p : slice_z(mesh, {0.05f, 0.1f, 10}, 0.5f)) EXPECT_EQ(p.kept_regions(), 2);
}

TEST(CrossSections, CircularityFilterDropsOnlySmallRaggedRegions) {
  // Two flat slabs: 0.002 x 0.1 (area 2e-4 under small_region_area 4e-4, circularity
  // 0.06) and 0.02 x 1 (area 0.02, circularity 0.25).
  auto slab = [](float w, float d, float x0) {
    Mesh m = voxel_surface(1, 1, 1, [](int, int, int) { return true; }, 1.0f);
    for (Vec3& p : m.positions) p = Vec3(x0 + w * p.x(), d * p.y(), p.z());
    return m;
  };
  const Mesh mesh = merged(slab(0.002f, 0.1f, 0), slab(0.02f, 1.0f, 0.5f));
  const auto planes = slice_z(mesh, {0.5f, 1.0f, 1}, 1.0f);
  ASSERT_EQ(planes[0].regions.size(), 2u);
  for (const Region& r : planes[0].regions) {
    const Loop& l = planes[0].loops[r.loops[0]];
    if (r.area < 1e-3f) {
      EXPECT_NEAR(l.circularity, 4 * kPi * 2e-4 / (0.204 * 0.204), 1e-3);
      EXPECT_FALSE(r.kept);
    } else {
      EXPECT_LT(l.circularity, 0.4f);
      EXPECT_TRUE(r.kept);
    }
  }
  CrossSectionOptions lax;
  lax.min_circularity = 0.05f;
  EXPECT_EQ(slice_z(mesh, {0.5f, 1.0f, 1}, 1.0f, lax)[0].kept_regions(), 2);
}

TEST(PlaneBasis, IsRightHandedAndKeepsCanonicalAxes) {
  const PlaneBasis z = PlaneBasis::for_direction(Vec3::UnitZ());
  EXPECT_TRUE(z.e1.isApprox(Vec3::UnitX()));
  EXPECT_TRUE(z.e2.isApprox(Vec3::UnitY()));
  const PlaneBasis x = PlaneBasis::for_direction(-Vec3::UnitX());
  EXPECT_TRUE(x.e1.isApprox(Vec3::UnitY()));
  // Every axis direction too: y slices once got a zero first axis.
  for (const Vec3& d :
       {Vec3(1, 2, 3), Vec3(-1, 0, 0.1f), Vec3(0, 0, -5), Vec3(0, 1, 0), Vec3(0, -2, 0), Vec3(1, 0, 0)}) {
    const PlaneBasis b = PlaneBasis::for_direction(d);
    EXPECT_NEAR(b.e1.norm(), 1, 1e-6);
    EXPECT_NEAR(b.e2.norm(), 1, 1e-6);
    EXPECT_NEAR(b.e1.dot(d), 0, 1e-6);
    EXPECT_NEAR(b.e2.dot(d), 0, 1e-6);
    EXPECT_TRUE(b.e1.cross(b.e2).isApprox(d.normalized(), 1e-5f));
  }
}

TEST(PointInPolygon, ConvexConcaveAndEitherWinding) {
  const std::vector<Vec2> square = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
  EXPECT_TRUE(point_in_polygon(square, {0.5f, 0.5f}));
  EXPECT_TRUE(point_in_polygon(square, {0.01f, 0.99f}));
  EXPECT_FALSE(point_in_polygon(square, {1.5f, 0.5f}));
  EXPECT_FALSE(point_in_polygon(square, {0.5f, -0.01f}));
  EXPECT_FALSE(point_in_polygon(square, {-3, 0.5f}));
  const std::vector<Vec2> cw(square.rbegin(), square.rend());
  EXPECT_TRUE(point_in_polygon(cw, {0.5f, 0.5f}));
  EXPECT_FALSE(point_in_polygon(cw, {2, 2}));
  // An L: the notch (upper right) is outside.
  const std::vector<Vec2> ell = {{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}};
  EXPECT_TRUE(point_in_polygon(ell, {0.5f, 1.5f}));
  EXPECT_TRUE(point_in_polygon(ell, {1.5f, 0.5f}));
  EXPECT_FALSE(point_in_polygon(ell, {1.5f, 1.5f}));
  // A ray through a vertex (y = 1 hits (2, 1) and (1, 1)) still counts one crossing.
  EXPECT_TRUE(point_in_polygon(ell, {0.5f, 1.0f}));
  EXPECT_FALSE(point_in_polygon(ell, {2.5f, 1.0f}));
  EXPECT_FALSE(point_in_polygon({}, {0, 0}));
  EXPECT_FALSE(point_in_polygon({{0, 0}, {1, 1}}, {0.5f, 0.5f}));  // degenerate
}

// "Trousers" from 0.1 cells, y 0..2 cells: legs x 0-2 and 4-6 for z 0-5, trunk x 0-6 for
// z 5-9, and an arm x 7-8 hanging from z 3 that joins the trunk through a bridge at
// x 6-7, z 8-9. Closed and manifold (no cells touch only along an edge).
bool trousers_cell(int x, int, int z) {
  if (x == 7) return z >= 3;                // arm
  if (x == 6) return z == 8;                // bridge (arm to trunk)
  if (z >= 5) return true;                  // trunk
  return x <= 1 || (x >= 4 && x <= 5);      // legs
}

TEST(Sweep, TrousersHaveTwoLegBirthsACrotchMergeAndAnArm) {
  const Mesh mesh = voxel_surface(8, 2, 9, trousers_cell, 0.1f);
  ASSERT_TRUE(is_closed_manifold(mesh));
  ASSERT_GT(signed_volume(mesh), 0.0);
  // Two planes per cell layer, at the layers' quarter heights: z = 0.025 + 0.05 k.
  const LevelSpacing spacing{0.025f, 0.05f, 18};
  const auto planes = slice_z(mesh, spacing, 0.9f);
  const Sweep sweep = sweep_components(planes, spacing.step);
  ASSERT_EQ(sweep.components.size(), 3u);
  ASSERT_EQ(sweep.region_component.size(), planes.size());
  // Births: both legs at plane 0, the arm's tip at z 0.3 (plane 6: z = 0.325).
  std::vector<uint32_t> legs, arms;
  for (uint32_t c = 0; c < 3; ++c) (sweep.components[c].birth_plane == 0 ? legs : arms).push_back(c);
  ASSERT_EQ(legs.size(), 2u);
  ASSERT_EQ(arms.size(), 1u);
  const SweepComponent& arm = sweep.components[arms[0]];
  EXPECT_EQ(arm.birth_plane, 6u);
  EXPECT_NEAR(arm.birth_centroid.x(), 0.75, 1e-5);
  EXPECT_NEAR(sweep.components[legs[0]].birth_centroid.x() + sweep.components[legs[1]].birth_centroid.x(), 0.6, 1e-5);
  // Crotch at z = 0.5: plane 10 (z = 0.525) is the first with one trunk region.
  const SweepComponent& l0 = sweep.components[legs[0]];
  const SweepComponent& l1 = sweep.components[legs[1]];
  ASSERT_TRUE((l0.merge_plane == 10 && l1.merge_plane == UINT32_MAX) ||
              (l1.merge_plane == 10 && l0.merge_plane == UINT32_MAX));
  const uint32_t trunk = l0.merge_plane == UINT32_MAX ? legs[0] : legs[1];
  const uint32_t other_leg = trunk == legs[0] ? legs[1] : legs[0];
  EXPECT_EQ(sweep.components[other_leg].merged_into, trunk);
  // The arm joins the trunk at the bridge (z 0.8: plane 16, z = 0.825).
  EXPECT_EQ(arm.merge_plane, 16u);
  EXPECT_EQ(arm.merged_into, trunk);
  for (uint32_t k = 0; k < planes.size(); ++k) {
    SCOPED_TRACE(k);
    const size_t expected = k < 6 ? 2 : k < 10 ? 3 : k < 16 ? 2 : 1;
    ASSERT_EQ(planes[k].kept_regions(), static_cast<int>(expected));
    ASSERT_EQ(sweep.region_component[k].size(), planes[k].regions.size());
    for (uint32_t c : sweep.region_component[k]) EXPECT_EQ(sweep.owner(c, k), c);  // the survivor at k
    EXPECT_EQ(sweep.owner(other_leg, k), k < 10 ? other_leg : trunk);
    EXPECT_EQ(sweep.owner(arms[0], k), k < 16 ? arms[0] : trunk);
  }
  // Volumes: regions' areas times the spacing, merged ones included: with two planes per
  // cell layer this is the cells' volume exactly (legs 20 + 20, trunk 48, arm 12, bridge
  // 2 cells of 1e-3).
  EXPECT_NEAR(sweep.components[trunk].volume, 102e-3, 1e-6);
  EXPECT_NEAR(arm.volume, 10 * 0.02 * 0.05, 1e-7);  // 10 planes of 2 cells' area before the merge
  EXPECT_NEAR(arm.max_area, 0.02, 1e-6);
  EXPECT_NEAR(sweep.components[trunk].max_area, 0.16, 1e-6);  // trunk + bridge + arm at the top
}

TEST(Sweep, UpsideDownTrousersAreOneComponentThatSplits) {
  // Legs upward: one birth, no merge; both leg regions belong to it.
  const Mesh mesh = voxel_surface(6, 2, 9, [](int x, int y, int z) { return trousers_cell(x, y, 8 - z); }, 0.1f);
  const LevelSpacing spacing{0.025f, 0.05f, 18};
  const auto planes = slice_z(mesh, spacing, 0.9f);
  const Sweep sweep = sweep_components(planes, spacing.step);
  ASSERT_EQ(sweep.components.size(), 1u);
  EXPECT_EQ(sweep.components[0].merge_plane, UINT32_MAX);
  EXPECT_EQ(planes.back().kept_regions(), 2);
  EXPECT_EQ(sweep.region_component.back(), (std::vector<uint32_t>{0, 0}));
}

TEST(Sweep, DroppedRegionsBelongToNoComponent) {
  const Mesh mesh = merged(cylinder(0.1f, 1.0f, 32, 5).mesh, cylinder(0.001f, 1.0f, 32, 5, true, 0.5f, 0).mesh);
  const auto planes = slice_z(mesh, {0.05f, 0.1f, 10}, 1.0f);
  const Sweep sweep = sweep_components(planes, 0.1f);
  ASSERT_EQ(sweep.components.size(), 1u);
  for (uint32_t k = 0; k < planes.size(); ++k)
    for (uint32_t j = 0; j < planes[k].regions.size(); ++j)
      EXPECT_EQ(sweep.region_component[k][j], planes[k].regions[j].kept ? 0u : UINT32_MAX);
}

// A plane of square regions [lo, hi]^2, one per pair (hand-built sections: loop, metrics,
// region).
PlaneSection squares_plane(std::initializer_list<std::pair<float, float>> squares) {
  PlaneSection plane;
  for (const auto& [lo, hi] : squares) {
    Loop loop;
    loop.points = {{lo, lo}, {hi, lo}, {hi, hi}, {lo, hi}};
    loop.area = (hi - lo) * (hi - lo);
    loop.perimeter = 4 * (hi - lo);
    loop.circularity = static_cast<float>(kPi / 4);
    loop.centroid = Vec2::Constant(0.5f * (lo + hi));
    loop.lo = Vec2::Constant(lo), loop.hi = Vec2::Constant(hi);
    Region region;
    region.loops = {static_cast<uint32_t>(plane.loops.size())};
    region.area = loop.area;
    region.centroid = loop.centroid;
    region.lo = loop.lo, region.hi = loop.hi;
    plane.loops.push_back(loop);
    plane.regions.push_back(region);
  }
  return plane;
}

TEST(Sweep, BridgesPastAPlaneThatLeavesOnlyCrumbs) {
  // A unit section on two planes, then a plane along a shell's rim that leaves a crumb in
  // a corner, then the section again, inside the first but off the crumb.
  std::vector<PlaneSection> planes{squares_plane({{0, 1}}), squares_plane({{0, 1}}), squares_plane({{0.9f, 0.95f}}),
                                   squares_plane({{0.2f, 0.8f}})};
  const Sweep bridged = sweep_components(planes, 0.1f, {.bridged_planes = 1});
  EXPECT_EQ(bridged.components.size(), 1u);
  EXPECT_EQ(bridged.region_component[3][0], 0u);
  // Without bridging the section after the crumb starts a component of its own.
  EXPECT_EQ(sweep_components(planes, 0.1f, {.bridged_planes = 0}).components.size(), 2u);
  // A component that goes on into plane 3 (the crumb grows into the second square) is not
  // linked from further down: the first square there is born on plane 3.
  planes[3] = squares_plane({{0.2f, 0.6f}, {0.85f, 0.99f}});
  const Sweep split = sweep_components(planes, 0.1f, {.bridged_planes = 1});
  ASSERT_EQ(split.components.size(), 2u);
  EXPECT_EQ(split.components[1].birth_plane, 3u);
  EXPECT_EQ(split.region_component[3], (std::vector<uint32_t>{1, 0}));
}

TEST(Sweep, SplitsStartComponentsOfTheirOwnWhereAsked) {
  // One section that goes on into two (an arm parting from the thigh its hand rests on),
  // which stay apart for a plane and join again above (the arm reaching the trunk).
  const std::vector<PlaneSection> planes{squares_plane({{0, 1}}), squares_plane({{0, 0.6f}, {0.7f, 0.9f}}),
                                         squares_plane({{0, 0.6f}, {0.7f, 0.9f}}), squares_plane({{0, 1}})};
  const Sweep joined = sweep_components(planes, 0.1f);
  ASSERT_EQ(joined.components.size(), 1u);
  EXPECT_EQ(joined.region_component[1], (std::vector<uint32_t>{0, 0}));
  EXPECT_NEAR(joined.components[0].volume, 0.1 * (1 + 2 * (0.36 + 0.04) + 1), 1e-6);

  const Sweep split = sweep_components(planes, 0.1f, {.splits = true});
  ASSERT_EQ(split.components.size(), 2u);
  const SweepComponent& arm = split.components[1];
  EXPECT_EQ(arm.split_from, 0u);
  EXPECT_EQ(split.components[0].split_from, UINT32_MAX);
  EXPECT_EQ(arm.birth_plane, 1u);
  EXPECT_NEAR(arm.birth_centroid.x(), 0.8f, 1e-6);
  // The larger section goes on as the component; the smaller continues its own.
  EXPECT_EQ(split.region_component[1], (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(split.region_component[2], (std::vector<uint32_t>{0, 1}));
  EXPECT_EQ(arm.merge_plane, 3u);
  EXPECT_EQ(arm.merged_into, 0u);
  EXPECT_NEAR(arm.max_area, 0.04f, 1e-6);
  EXPECT_NEAR(split.components[0].max_area, 1.0f, 1e-6);
  // Volumes: the arm's two sections are its own, and the whole comes back with the merge.
  EXPECT_NEAR(arm.volume, 0.1 * 2 * 0.04, 1e-7);
  EXPECT_NEAR(split.components[0].volume, joined.components[0].volume, 1e-6);
}

}  // namespace
}  // namespace bodyskel
