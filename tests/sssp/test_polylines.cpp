#include "algo/polylines.h"
#include "core/error.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <random>

#if __has_include("io/mesh_io.h")
#include "io/mesh_io.h"
#define BODYSKEL_HAVE_MESH_IO 1
#endif
#include <filesystem>

#if __has_include("algo/level_sets.h")
#include "algo/level_sets.h"
#define BODYSKEL_HAVE_LEVEL_SETS 1
#endif

namespace bodyskel {
namespace {

struct Seg {
  Vec3 a, b;
  uint64_t ka, kb;
  uint32_t triangle;
};

LevelSets make_sets(const std::vector<std::vector<Seg>>& levels) {
  LevelSets s;
  s.spacing = {0.0f, 1.0f, static_cast<uint32_t>(levels.size())};
  s.level_offsets.push_back(0);
  for (uint32_t k = 0; k < levels.size(); ++k) {
    for (const Seg& g : levels[k]) s.segments.push_back({g.a, g.b, g.ka, g.kb, k, g.triangle});
    s.level_offsets.push_back(static_cast<uint32_t>(s.segments.size()));
  }
  return s;
}

// Point on "edge" i of a hand-made loop.
Vec3 P(int i) { return Vec3(static_cast<float>(i), static_cast<float>(i * i % 7), 0.0f); }

// A chain of segments through edges keys[0] -> keys[1] -> ..., with point P(key).
std::vector<Seg> chain(const std::vector<int>& keys, uint32_t first_triangle) {
  std::vector<Seg> out;
  for (size_t i = 0; i + 1 < keys.size(); ++i)
    out.push_back({P(keys[i]), P(keys[i + 1]), uint64_t(keys[i]), uint64_t(keys[i + 1]),
                   first_triangle + static_cast<uint32_t>(i)});
  return out;
}

struct Check {
  size_t closed = 0, open = 0, flipped = 0;
};

// Verifier: every input segment of every level is used by exactly one polyline segment
// (same triangle, same two points, in either direction), consecutive segments share a
// point, counts match closed/open, polylines are ordered by smallest triangle. Counts
// the segments that were used reversed.
Check verify(const LevelSets& sets, const std::vector<std::vector<Polyline>>& out) {
  Check c;
  EXPECT_EQ(out.size(), sets.spacing.count);
  for (uint32_t k = 0; k < out.size(); ++k) {
    const auto segs = sets.level(k);
    std::multimap<uint32_t, uint32_t> by_triangle;
    for (uint32_t i = 0; i < segs.size(); ++i) by_triangle.emplace(segs[i].triangle, i);
    std::vector<uint8_t> used(segs.size(), 0);
    size_t total = 0;
    uint32_t last_min = 0;
    for (const Polyline& pl : out[k]) {
      EXPECT_EQ(pl.level, k);
      const size_t n = pl.points.size();
      EXPECT_GE(n, pl.closed ? 3u : 2u);
      EXPECT_EQ(pl.triangles.size(), pl.closed ? n : n - 1);
      (pl.closed ? c.closed : c.open)++;
      const uint32_t min_tri = *std::min_element(pl.triangles.begin(), pl.triangles.end());
      EXPECT_GE(min_tri, last_min) << "level " << k << " not ordered by smallest triangle";
      last_min = min_tri;
      for (size_t i = 0; i < pl.triangles.size(); ++i) {
        const Vec3& p = pl.points[i];
        const Vec3& q = pl.points[(i + 1) % n];
        bool found = false;
        auto [lo, hi] = by_triangle.equal_range(pl.triangles[i]);
        for (auto it = lo; it != hi && !found; ++it) {
          const LevelSegment& s = segs[it->second];
          if (used[it->second]) continue;
          const bool fwd = s.a == p && s.b == q, rev = s.a == q && s.b == p;
          if (fwd || rev) {
            used[it->second] = 1;
            found = true;
            c.flipped += rev;
          }
        }
        EXPECT_TRUE(found) << "level " << k << ": polyline segment " << i << " (triangle " << pl.triangles[i]
                           << ") matches no unused input segment";
        ++total;
      }
    }
    EXPECT_EQ(total, segs.size()) << "level " << k << ": segments lost or duplicated";
  }
  return c;
}

TEST(ChainPolylines, SquareLoopFromShuffledSegments) {
  std::vector<Seg> loop = chain({1, 2, 3, 4, 1}, 10);  // triangles 10..13
  std::swap(loop[0], loop[2]);  // input order: triangles 12, 11, 10, 13
  const LevelSets sets = make_sets({loop});
  const auto out = chain_polylines(sets);
  ASSERT_EQ(out.size(), 1u);
  ASSERT_EQ(out[0].size(), 1u);
  const Polyline& pl = out[0][0];
  EXPECT_TRUE(pl.closed);
  // Started from the first input segment (3 -> 4), in its direction.
  EXPECT_EQ(pl.points, (std::vector<Vec3>{P(3), P(4), P(1), P(2)}));
  EXPECT_EQ(pl.triangles, (std::vector<uint32_t>{12, 13, 10, 11}));
  const Check c = verify(sets, out);
  EXPECT_EQ(c.flipped, 0u);
}

TEST(ChainPolylines, TwoLoopsOrderedBySmallestTriangle) {
  std::vector<Seg> level0 = chain({20, 21, 22, 20}, 50);  // triangles 50..52
  const auto small = chain({1, 2, 3, 4, 5, 1}, 7);        // triangles 7..11
  level0.insert(level0.end(), small.begin(), small.end());
  const LevelSets sets = make_sets({level0, chain({8, 9, 10, 8}, 3), {}});
  const auto out = chain_polylines(sets);
  ASSERT_EQ(out.size(), 3u);
  ASSERT_EQ(out[0].size(), 2u);
  EXPECT_EQ(out[0][0].points.size(), 5u);  // the loop with triangle 7 first
  EXPECT_EQ(out[0][1].points.size(), 3u);
  EXPECT_EQ(out[1].size(), 1u);
  EXPECT_TRUE(out[2].empty());
  const Check c = verify(sets, out);
  EXPECT_EQ(c.closed, 3u);
  EXPECT_EQ(c.open, 0u);
}

TEST(ChainPolylines, OpenChainStartedInTheMiddle) {
  std::vector<Seg> segs = chain({1, 2, 3, 4}, 0);  // 1 -> 2 -> 3 -> 4, ends 1 and 4 unique
  std::rotate(segs.begin(), segs.begin() + 1, segs.end());  // input starts with 2 -> 3
  const LevelSets sets = make_sets({segs});
  const auto out = chain_polylines(sets);
  ASSERT_EQ(out[0].size(), 1u);
  const Polyline& pl = out[0][0];
  EXPECT_FALSE(pl.closed);
  EXPECT_EQ(pl.points, (std::vector<Vec3>{P(1), P(2), P(3), P(4)}));
  EXPECT_EQ(pl.triangles, (std::vector<uint32_t>{0, 1, 2}));
}

TEST(ChainPolylines, ReversedSegmentIsFlippedToFollow) {
  std::vector<Seg> loop = chain({1, 2, 3, 4, 5, 1}, 0);
  std::swap(loop[2].a, loop[2].b);  // 3 -> 4 stored as 4 -> 3
  std::swap(loop[2].ka, loop[2].kb);
  std::vector<Seg> open = chain({11, 12, 13}, 10);
  std::swap(open[0].a, open[0].b);  // the start segment itself reversed: the chain follows it
  std::swap(open[0].ka, open[0].kb);
  const LevelSets sets = make_sets({loop, open});
  const auto out = chain_polylines(sets);
  ASSERT_EQ(out[0].size(), 1u);
  EXPECT_TRUE(out[0][0].closed);
  EXPECT_EQ(out[0][0].points, (std::vector<Vec3>{P(1), P(2), P(3), P(4), P(5)}));
  ASSERT_EQ(out[1].size(), 1u);
  EXPECT_EQ(out[1][0].points, (std::vector<Vec3>{P(13), P(12), P(11)}));
  const Check c = verify(sets, out);
  EXPECT_EQ(c.flipped, 2u);  // 4 -> 3 in the loop, 12 -> 13 in the open chain
}

TEST(ChainPolylines, NonManifoldKeyBreaksEveryChainThere) {
  // Three segments end at key 5 (a fin: three triangles on one edge), and a loop passes
  // through key 9 twice (four ends: a bow tie). Neither may join, loop or crash, and the
  // result must not depend on the input order.
  std::vector<Seg> segs = {{P(1), P(5), 1, 5, 0}, {P(5), P(2), 5, 2, 1}, {P(5), P(3), 5, 3, 2},
                           {P(9), P(6), 9, 6, 3}, {P(6), P(7), 6, 7, 4}, {P(7), P(9), 7, 9, 5},
                           {P(9), P(8), 9, 8, 6}, {P(8), P(9), 8, 9, 7}};
  const LevelSets sets = make_sets({segs});
  const auto out = chain_polylines(sets);
  const Check c = verify(sets, out);
  EXPECT_EQ(c.closed, 0u);
  EXPECT_EQ(c.open, 5u);  // three single segments at key 5; 9-6-7-9 and 9-8-9 open at 9
  std::mt19937 rng(3);
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<Seg> shuffled = segs;
    std::shuffle(shuffled.begin(), shuffled.end(), rng);
    const auto again = chain_polylines(make_sets({shuffled}));
    verify(make_sets({shuffled}), again);
    ASSERT_EQ(again[0].size(), out[0].size());
    for (size_t i = 0; i < out[0].size(); ++i) EXPECT_EQ(again[0][i].triangles.size(), out[0][i].triangles.size());
  }
}

TEST(ChainPolylines, DegenerateSegmentWithOneKeyStaysOpen) {
  const LevelSets sets = make_sets({{{P(1), P(2), 4, 4, 0}}});
  const auto out = chain_polylines(sets);
  ASSERT_EQ(out[0].size(), 1u);
  EXPECT_FALSE(out[0][0].closed);
  EXPECT_EQ(out[0][0].points.size(), 2u);
}

TEST(ChainPolylines, EmptyAndMalformed) {
  EXPECT_TRUE(chain_polylines(LevelSets{}).empty());
  LevelSets none;
  none.spacing.count = 2;
  none.level_offsets = {0, 0, 0};
  const auto out = chain_polylines(none);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[0].empty() && out[1].empty());
  LevelSets bad = make_sets({chain({1, 2, 3}, 0)});
  bad.level_offsets = {0, 5};
  EXPECT_THROW(chain_polylines(bad), Error);
  bad.level_offsets = {0};
  EXPECT_THROW(chain_polylines(bad), Error);
  none.spacing.count = 3;
  EXPECT_THROW(chain_polylines(none), Error);
}

TEST(ChainPolylines, ManyRandomLoopsAcrossLevels) {
  // 200 levels, each with a random number of loops of random length, segments shuffled:
  // exercises the hash table at many sizes.
  std::mt19937 rng(11);
  std::vector<std::vector<Seg>> levels(200);
  std::vector<size_t> loops(200);
  int key = 1;
  uint32_t tri = 0;
  for (size_t k = 0; k < levels.size(); ++k) {
    loops[k] = rng() % 6;
    for (size_t l = 0; l < loops[k]; ++l) {
      const int len = 3 + static_cast<int>(rng() % 300);
      std::vector<int> keys(len);
      std::iota(keys.begin(), keys.end(), key);
      keys.push_back(key);
      key += len;
      const auto segs = chain(keys, tri);
      tri += static_cast<uint32_t>(len);
      levels[k].insert(levels[k].end(), segs.begin(), segs.end());
    }
    std::shuffle(levels[k].begin(), levels[k].end(), rng);
  }
  const LevelSets sets = make_sets(levels);
  const auto out = chain_polylines(sets);
  for (size_t k = 0; k < levels.size(); ++k) EXPECT_EQ(out[k].size(), loops[k]) << "level " << k;
  const Check c = verify(sets, out);
  EXPECT_EQ(c.open, 0u);
  EXPECT_EQ(c.flipped, 0u);
}

#ifdef BODYSKEL_HAVE_LEVEL_SETS
// Signed area of a closed polyline projected on the xy plane (> 0: counter-clockwise
// seen from +z).
double xy_area(const Polyline& pl) {
  double a = 0.0;
  for (size_t i = 0; i < pl.points.size(); ++i) {
    const Vec3& p = pl.points[i];
    const Vec3& q = pl.points[(i + 1) % pl.points.size()];
    a += double(p.x()) * q.y() - double(q.x()) * p.y();
  }
  return 0.5 * a;
}

TEST(ChainPolylines, SlicedSphereGivesOneCounterClockwiseLoopPerLevel) {
  const Mesh sphere = test::uv_sphere(60, 80);
  const LevelSpacing spacing{-0.97f, 0.0325f, 60};  // strictly inside (-1, 1)
  const LevelSets sets = make_tbb_level_sets()->compute(LevelSetQuery::slices(sphere, Vec3::UnitZ(), spacing));
  const auto out = chain_polylines(sets);
  ASSERT_EQ(out.size(), spacing.count);
  for (uint32_t k = 0; k < spacing.count; ++k) {
    ASSERT_EQ(out[k].size(), 1u) << "level " << k;
    EXPECT_TRUE(out[k][0].closed);
    EXPECT_GT(xy_area(out[k][0]), 0.0) << "level " << k << " runs clockwise";
  }
  const Check c = verify(sets, out);
  EXPECT_EQ(c.flipped, 0u);
}

TEST(ChainPolylines, SlicedTorusGivesTwoLoopsThroughTheHole) {
  const Mesh t = test::torus(96, 32, 2.0f, 0.5f);
  // Planes x = c: two tube sections for |c| < 1.5, one bean-shaped loop for 1.5 < |c| < 2.5.
  const LevelSpacing spacing{-2.45f, 0.1f, 50};
  const LevelSets sets = make_tbb_level_sets()->compute(LevelSetQuery::slices(t, Vec3::UnitX(), spacing));
  const auto out = chain_polylines(sets);
  for (uint32_t k = 0; k < spacing.count; ++k) {
    const float c = std::abs(spacing.value(k));
    if (c < 1.4f) {
      EXPECT_EQ(out[k].size(), 2u) << "x = " << spacing.value(k);
    } else if (c > 1.6f) {
      EXPECT_EQ(out[k].size(), 1u) << "x = " << spacing.value(k);
    }
    for (const Polyline& pl : out[k]) EXPECT_TRUE(pl.closed);
  }
  verify(sets, out);
}

TEST(ChainPolylines, SlicedOpenSheetGivesOneOpenChainPerLevel) {
  const Mesh grid = test::jittered_grid(50, 40, 5, 0.2f);
  const LevelSpacing spacing{2.5f, 1.0f, 44};  // x = 2.5 .. 45.5, inside the sheet
  const LevelSets sets = make_tbb_level_sets()->compute(LevelSetQuery::slices(grid, Vec3::UnitX(), spacing));
  const auto out = chain_polylines(sets);
  for (uint32_t k = 0; k < spacing.count; ++k) {
    ASSERT_EQ(out[k].size(), 1u) << "level " << k;
    EXPECT_FALSE(out[k][0].closed);
    // From one border of the sheet to the other (y ~ 0 to y ~ 39).
    const float y0 = out[k][0].points.front().y(), y1 = out[k][0].points.back().y();
    EXPECT_GT(std::abs(y1 - y0), 37.0f);
  }
  verify(sets, out);
}

TEST(ChainPolylines, SlicedMoebiusStripFlipsAcrossTheSeam) {
  const Mesh strip = test::moebius(120, 9);
  const LevelSpacing spacing{-2.3f, 0.1f, 47};
  const LevelSets sets = make_tbb_level_sets()->compute(LevelSetQuery::slices(strip, Vec3::UnitX(), spacing));
  const auto out = chain_polylines(sets);
  const Check c = verify(sets, out);
  EXPECT_GT(c.flipped, 0u);  // the seam (u = 0, x ~ 2) is crossed by some levels
  EXPECT_GT(c.open, 0u);     // the strip has a boundary
}

#ifdef BODYSKEL_HAVE_MESH_IO
TEST(ChainPolylines, SlicedRealModelUsesEverySegmentOnce) {
  const std::filesystem::path path = std::filesystem::path(BODYSKEL_SHARED_DIR) / "datasets/real/mh_male/mesh.obj";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
  const Mesh m = load_mesh(path.string());
  const Aabb box = bounds(m);
  const uint32_t count = 100;
  const float step = box.extent().y() / (count + 1);
  const LevelSpacing spacing{box.lo.y() + step, step, count};  // y is up in this model
  const LevelSets sets = make_tbb_level_sets()->compute(LevelSetQuery::slices(m, Vec3::UnitY(), spacing));
  const auto out = chain_polylines(sets);
  const Check c = verify(sets, out);
  // The welded MakeHuman body is closed and consistently oriented: one loop (head) to
  // several (legs, arms, fingers) a level, all closed, none flipped.
  EXPECT_GE(c.closed, count);
  EXPECT_EQ(c.open, 0u);
  EXPECT_EQ(c.flipped, 0u);
}
#endif
#endif

}  // namespace
}  // namespace bodyskel
