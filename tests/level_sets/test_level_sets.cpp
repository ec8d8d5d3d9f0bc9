// Level sets: the OpenCL kernels and the TBB twin against the single-thread reference,
// and the reference against the contract in core/level_sets.h.
#include "algo/level_sets.h"
#include "core/error.h"
#include "host/level_set_plan.h"
#include "host/opencl_context.h"
#include "io/mesh_io.h"
#include "level_sets/test_meshes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <thread>
#include <unordered_map>

namespace bodyskel {
namespace {

using test_meshes::closed_cylinder;
using test_meshes::random_mesh;
using test_meshes::torus;
using test_meshes::uv_sphere;

// The OpenCL engine, or null (with the reason) where this machine has no OpenCL.
const LevelSetEngine* opencl_engine(std::string* why) {
  static std::unique_ptr<LevelSetEngine> engine;
  static std::string error;
  static bool tried = false;
  if (!tried) {
    tried = true;
    try {
      engine = make_opencl_level_sets();
    } catch (const BackendError& e) {
      error = e.what();
    }
  }
  *why = error;
  return engine.get();
}

LevelSpacing spacing_over(const Mesh& m, const Vec3& dir, uint32_t count) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const Vec3& p : m.positions) {
    lo = std::min(lo, p.dot(dir));
    hi = std::max(hi, p.dot(dir));
  }
  const float step = (hi - lo) / float(count + 1);
  return {lo + step, step, count};
}

bool same_bits(const Vec3& a, const Vec3& b) { return std::memcmp(a.data(), b.data(), sizeof(Vec3)) == 0; }

// Same cuts in the same order; points within tol per coordinate. Returns how many end
// points were bit-identical.
size_t expect_same(const LevelSets& want, const LevelSets& got, float tol) {
  EXPECT_EQ(want.level_offsets, got.level_offsets);
  EXPECT_EQ(want.segments.size(), got.segments.size());
  if (want.segments.size() != got.segments.size()) return 0;
  size_t mismatches = 0, identical = 0;
  float worst = 0;
  for (size_t i = 0; i < want.segments.size(); ++i) {
    const LevelSegment &w = want.segments[i], &g = got.segments[i];
    if (w.level != g.level || w.triangle != g.triangle || w.edge_a != g.edge_a ||
        w.edge_b != g.edge_b) {
      if (mismatches++ == 0)
        ADD_FAILURE() << "segment " << i << ": want level " << w.level << " triangle "
                      << w.triangle << ", got level " << g.level << " triangle " << g.triangle;
      continue;
    }
    worst = std::max({worst, (w.a - g.a).cwiseAbs().maxCoeff(), (w.b - g.b).cwiseAbs().maxCoeff()});
    identical += same_bits(w.a, g.a) + same_bits(w.b, g.b);
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_LE(worst, tol);
  return identical;
}

float scalar_at(const LevelSetQuery& q, uint32_t v) {
  return q.use_field ? q.field[v] : q.mesh->positions[v].dot(q.direction);
}

// The result obeys core/level_sets.h: grouping, the cut rule, edges, points on edges at
// the level value, and every cut (triangle, level) present once.
void check_contract(const LevelSetQuery& q, const LevelSets& r) {
  const Mesh& m = *q.mesh;
  ASSERT_EQ(r.level_offsets.size(), q.spacing.count + 1);
  ASSERT_EQ(r.level_offsets.front(), 0u);
  ASSERT_EQ(r.level_offsets.back(), r.segments.size());
  std::vector<uint32_t> items(q.triangles.begin(), q.triangles.end());
  if (items.empty())
    for (uint32_t t = 0; t < m.triangle_count(); ++t) items.push_back(t);
  std::sort(items.begin(), items.end());
  items.erase(std::unique(items.begin(), items.end()), items.end());
  const float diag = bounds(m).diagonal();
  for (uint32_t k = 0; k < q.spacing.count; ++k) {
    const float v = q.spacing.value(k);
    std::vector<uint32_t> cut;
    for (uint32_t t : items) {
      const Tri& tri = m.triangles[t];
      const float s0 = scalar_at(q, tri[0]), s1 = scalar_at(q, tri[1]), s2 = scalar_at(q, tri[2]);
      if (!std::isfinite(s0) || !std::isfinite(s1) || !std::isfinite(s2)) continue;
      if (std::min({s0, s1, s2}) < v && v <= std::max({s0, s1, s2})) cut.push_back(t);
    }
    const auto level = r.level(k);
    ASSERT_EQ(level.size(), cut.size()) << "level " << k;
    for (size_t i = 0; i < level.size(); ++i) {
      const LevelSegment& s = level[i];
      ASSERT_EQ(s.level, k);
      ASSERT_EQ(s.triangle, cut[i]);
      const Tri& tri = m.triangles[s.triangle];
      std::vector<uint64_t> crossing;
      for (int c = 0; c < 3; ++c) {
        const uint32_t a = tri[c], b = tri[(c + 1) % 3];
        if ((scalar_at(q, a) >= v) != (scalar_at(q, b) >= v)) crossing.push_back(edge_key(a, b));
      }
      ASSERT_EQ(crossing.size(), 2u);
      EXPECT_NE(s.edge_a, s.edge_b);
      EXPECT_TRUE(s.edge_a == crossing[0] || s.edge_a == crossing[1]);
      EXPECT_TRUE(s.edge_b == crossing[0] || s.edge_b == crossing[1]);
      for (const auto& [p, key] : {std::pair{s.a, s.edge_a}, std::pair{s.b, s.edge_b}}) {
        const uint32_t lo = uint32_t(key >> 32), hi = uint32_t(key);
        const Vec3 pl = m.positions[lo], ph = m.positions[hi];
        // On the segment between the edge's ends ...
        const float f = (p - pl).dot(ph - pl) / (ph - pl).squaredNorm();
        EXPECT_GE(f, -1e-6f);
        EXPECT_LE(f, 1 + 1e-6f);
        EXPECT_LE((pl + f * (ph - pl) - p).norm(), 1e-5f * diag);
        // ... where the linear scalar reaches the level value.
        const float sl = scalar_at(q, lo), sh = scalar_at(q, hi);
        EXPECT_NEAR(sl + f * (sh - sl), v, 1e-4f * (std::abs(sh - sl) + std::abs(v)));
      }
    }
  }
}

// Chains each level's segments into closed loops by edge key (edge_b of one segment is
// edge_a of the next) and returns each loop's signed area projected along `up`
// (positive: counter-clockwise seen from +up). Also checks that consecutive segments
// meet at bit-identical points.
std::vector<double> loop_areas(const LevelSets& r, const Vec3& up = Vec3::UnitZ()) {
  std::vector<double> areas;
  for (uint32_t k = 0; k < r.spacing.count; ++k) {
    const auto level = r.level(k);
    std::unordered_map<uint64_t, size_t> by_start;
    for (size_t i = 0; i < level.size(); ++i)
      EXPECT_TRUE(by_start.emplace(level[i].edge_a, i).second) << "edge starts two segments";
    std::vector<bool> used(level.size(), false);
    for (size_t start = 0; start < level.size(); ++start) {
      if (used[start]) continue;
      double area = 0;
      size_t cur = start;
      do {
        used[cur] = true;
        const LevelSegment& s = level[cur];
        area += 0.5 * up.cast<double>().dot(s.a.cast<double>().cross(s.b.cast<double>()));
        const auto next = by_start.find(s.edge_b);
        if (next == by_start.end()) {
          ADD_FAILURE() << "open loop at level " << k;
          return areas;
        }
        EXPECT_TRUE(same_bits(s.b, level[next->second].a)) << "shared edge point differs";
        cur = next->second;
      } while (cur != start);
      areas.push_back(area);
    }
  }
  return areas;
}

Mesh load_real(const char* name) {
  return load_mesh(std::string(BODYSKEL_SHARED_DIR) + "/datasets/real/" + name + "/mesh.obj");
}

TEST(LevelSetsTestMeshes, AreClosedAndOutward) {
  for (const Mesh& m : {uv_sphere(12, 24), closed_cylinder(5, 16, 1, 2), torus(24, 12, 2, 0.5f)})
    EXPECT_GT(test_meshes::signed_volume6(m), 0);
}

// --- the reference against the contract ---------------------------------------------

TEST(LevelSetsReference, SphereSlicesFollowContract) {
  const Mesh m = uv_sphere(20, 40);
  const LevelSetQuery q = LevelSetQuery::slices(m, Vec3::UnitZ(), spacing_over(m, Vec3::UnitZ(), 17));
  check_contract(q, reference_level_sets(q));
}

TEST(LevelSetsReference, TiesOnGridFollowContract) {
  // Coordinates and levels are multiples of 1/4: many vertices sit exactly on a level.
  const Mesh m = random_mesh(300, 1500, 7, 4);
  const LevelSetQuery q = LevelSetQuery::slices(m, Vec3(0, 1, 0), {-1.0f, 0.25f, 9});
  const LevelSets r = reference_level_sets(q);
  EXPECT_GT(r.segments.size(), 0u);
  check_contract(q, r);
}

TEST(LevelSetsReference, FieldWithSubsetFollowsContract) {
  const Mesh m = random_mesh(200, 800, 3);
  std::vector<float> field(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) field[v] = (m.positions[v] - Vec3(0.3f, 0, 0)).norm();
  std::vector<uint32_t> subset;
  for (uint32_t t = 0; t < m.triangle_count(); t += 3) subset.push_back(t);
  const LevelSetQuery q = LevelSetQuery::isolines(m, field, {0.1f, 0.1f, 15}, subset);
  check_contract(q, reference_level_sets(q));
}

// --- orientation -------------------------------------------------------------------

TEST(LevelSetsOrientation, SphereAndCylinderLoopsAreCounterClockwiseFromAbove) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  const auto tbb = make_tbb_level_sets();
  const Mesh sphere = uv_sphere(30, 50);
  // Levels between the cylinder's rings and exactly on them (the ring heights are exact
  // multiples of 0.25: vertices on the level count as above).
  const Mesh cylinder = closed_cylinder(8, 32, 1.0f, 2.0f);
  for (const auto& [mesh, spacing] :
       {std::pair{&sphere, spacing_over(sphere, Vec3::UnitZ(), 23)},
        std::pair{&cylinder, LevelSpacing{0.125f, 0.125f, 15}}}) {
    const LevelSetQuery q = LevelSetQuery::slices(*mesh, Vec3::UnitZ(), spacing);
    std::vector<LevelSets> results = {reference_level_sets(q), tbb->compute(q)};
    if (cl) results.push_back(cl->compute(q));
    for (const LevelSets& r : results) {
      const std::vector<double> areas = loop_areas(r);
      EXPECT_EQ(areas.size(), spacing.count);  // one loop per level
      for (double a : areas) EXPECT_GT(a, 0.0);
    }
    // Slicing along -z: the scalar grows downwards, so from above the loops turn clockwise.
    const LevelSetQuery down =
        LevelSetQuery::slices(*mesh, -Vec3::UnitZ(), spacing_over(*mesh, -Vec3::UnitZ(), 11));
    for (double a : loop_areas(tbb->compute(down))) EXPECT_LT(a, 0.0);
  }
}

TEST(LevelSetsOrientation, TorusHasOuterCounterClockwiseAndInnerClockwiseLoops) {
  const Mesh m = torus(64, 32, 2.0f, 0.5f);
  const LevelSetQuery q = LevelSetQuery::slices(m, Vec3::UnitZ(), {-0.3f, 0.1f, 7});
  const std::vector<double> areas = loop_areas(make_tbb_level_sets()->compute(q));
  ASSERT_EQ(areas.size(), 14u);
  EXPECT_EQ(std::count_if(areas.begin(), areas.end(), [](double a) { return a > 0; }), 7);
  double total = 0;
  for (double a : areas) total += a;
  EXPECT_GT(total, 0.0);  // annulus: outer (positive) larger than the hole (negative)
}

// b - a runs along g x n (g: the scalar's gradient, n: the winding normal) for a linear
// field g . p on random triangles, on every backend.
TEST(LevelSetsOrientation, SegmentsRunAlongGradientCrossNormal) {
  const Mesh m = random_mesh(400, 3000, 11);
  const Vec3 g = Vec3(0.3f, -0.5f, 0.8f);
  std::vector<float> field(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) field[v] = m.positions[v].dot(g);
  const LevelSetQuery q = LevelSetQuery::isolines(m, field, {-1.0f, 0.05f, 40});
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  std::vector<LevelSets> results = {reference_level_sets(q), make_tbb_level_sets()->compute(q)};
  if (cl) results.push_back(cl->compute(q));
  for (const LevelSets& r : results) {
    size_t checked = 0;
    for (const LevelSegment& s : r.segments) {
      const Tri& t = m.triangles[s.triangle];
      const Vec3 n = (m.positions[t[1]] - m.positions[t[0]]).cross(m.positions[t[2]] - m.positions[t[0]]);
      const Vec3 want = g.cross(n), d = s.b - s.a;
      if (d.norm() < 1e-4f || want.norm() < 1e-4f) continue;  // too short to tell
      ++checked;
      EXPECT_GT(d.dot(want) / (d.norm() * want.norm()), 0.9f) << "triangle " << s.triangle;
    }
    EXPECT_GT(checked, r.segments.size() / 2);
  }
}

// --- backends against the reference ----------------------------------------------

struct Case {
  std::string name;
  Mesh mesh;
};

std::vector<Case> agreement_cases() {
  std::vector<Case> cases;
  cases.push_back({"sphere", uv_sphere(60, 120)});
  cases.push_back({"torus", torus(96, 48, 2.0f, 0.6f)});
  cases.push_back({"random", random_mesh(5000, 20000, 1)});
  cases.push_back({"grid ties", random_mesh(3000, 12000, 2, 8)});
  return cases;
}

void expect_backends_agree(const LevelSetQuery& q, const LevelSetEngine* cl, const std::string& what) {
  SCOPED_TRACE(what);
  const LevelSets ref = reference_level_sets(q);
  const float tol = 1e-5f * bounds(*q.mesh).diagonal();
  const size_t tbb_same = expect_same(ref, make_tbb_level_sets()->compute(q), tol);
  // The twin runs the same C++ code as the reference on the same host: same bits.
  EXPECT_EQ(tbb_same, 2 * ref.segments.size());
  if (cl) {
    const size_t cl_same = expect_same(ref, cl->compute(q), tol);
    testing::Test::RecordProperty(what + " opencl bit-identical points",
                   std::to_string(cl_same) + " of " + std::to_string(2 * ref.segments.size()));
  }
}

TEST(LevelSetsBackends, SlicesAgreeWithReference) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  for (const Case& c : agreement_cases()) {
    for (const Vec3& dir : {Vec3(Vec3::UnitZ()), Vec3(0.2f, 0.9f, -0.4f)}) {
      expect_backends_agree(LevelSetQuery::slices(c.mesh, dir, spacing_over(c.mesh, dir, 100)), cl,
                            c.name + " slices");
    }
  }
  // Levels that are exact multiples of the grid: decisions on ties must match.
  const Mesh grid = random_mesh(3000, 12000, 5, 8);
  expect_backends_agree(LevelSetQuery::slices(grid, Vec3::UnitX(), {-1.0f, 0.125f, 17}), cl,
                        "grid ties on levels");
}

TEST(LevelSetsBackends, IsolinesAgreeWithReference) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  for (const Case& c : agreement_cases()) {
    std::vector<float> field(c.mesh.vertex_count());
    for (uint32_t v = 0; v < c.mesh.vertex_count(); ++v)
      field[v] = (c.mesh.positions[v] - Vec3(0.5f, 0.2f, 0.1f)).norm();
    const float hi = *std::max_element(field.begin(), field.end());
    expect_backends_agree(LevelSetQuery::isolines(c.mesh, field, {0.0f, hi / 50, 50}), cl,
                          c.name + " isolines");
  }
}

TEST(LevelSetsBackends, RealModelAgreesWithReference) {
  const Mesh m = load_real("mh_male");
  ASSERT_GT(m.triangle_count(), 26000u);
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  const Vec3 up = Vec3::UnitY();  // the model's up axis
  const LevelSetQuery q = LevelSetQuery::slices(m, up, spacing_over(m, up, 200));
  const LevelSets ref = reference_level_sets(q);
  check_contract(q, ref);
  // Closed after welding: every slice is closed loops; the outer ones (legs, torso, arms,
  // head) turn counter-clockwise seen from above and hold most of the area.
  const std::vector<double> areas = loop_areas(ref, up);
  ASSERT_GE(areas.size(), 200u);
  double positive = 0, negative = 0;
  for (double a : areas) (a > 0 ? positive : negative) += std::abs(a);
  EXPECT_GT(positive, 20 * negative);
  expect_backends_agree(q, cl, "mh_male slices");
  std::vector<float> field(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) field[v] = (m.positions[v] - m.positions[0]).norm();
  const float hi = *std::max_element(field.begin(), field.end());
  expect_backends_agree(LevelSetQuery::isolines(m, field, {0.0f, hi / 50, 50}), cl, "mh_male isolines");
}

// --- edge cases --------------------------------------------------------------------

TEST(LevelSetsEdgeCases, EmptyQueries) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  const auto tbb = make_tbb_level_sets();
  const Mesh sphere = uv_sphere(10, 20);
  const Mesh empty;
  std::vector<LevelSetQuery> queries = {
      LevelSetQuery::slices(sphere, Vec3::UnitZ(), {0.0f, 0.1f, 0}),      // no levels
      LevelSetQuery::slices(empty, Vec3::UnitZ(), {0.0f, 0.1f, 5}),       // no triangles
      LevelSetQuery::slices(sphere, Vec3::UnitZ(), {5.0f, 0.1f, 8}),      // all above the mesh
      LevelSetQuery::slices(sphere, Vec3::UnitZ(), {-1.0f, 1.0f, 1}),     // only the south pole
  };
  for (const LevelSetQuery& q : queries) {
    std::vector<LevelSets> results = {reference_level_sets(q), tbb->compute(q)};
    if (cl) results.push_back(cl->compute(q));
    for (const LevelSets& r : results) {
      EXPECT_TRUE(r.segments.empty());
      EXPECT_EQ(r.level_offsets, std::vector<uint32_t>(q.spacing.count + 1, 0));
    }
  }
}

TEST(LevelSetsEdgeCases, SubsetIsTheFilteredFullResultInAnyOrder) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  const auto tbb = make_tbb_level_sets();
  std::vector<const LevelSetEngine*> engines = {tbb.get()};
  if (cl) engines.push_back(cl);
  const Mesh m = uv_sphere(80, 160);
  std::vector<float> field(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) field[v] = m.positions[v].x() + 2.0f;
  const LevelSpacing sp{1.05f, 0.1f, 19};
  const LevelSets full = reference_level_sets(LevelSetQuery::isolines(m, field, sp));
  // A large subset (OpenCL bins the vertices) and a small one (it searches per triangle).
  for (const float above : {0.2f, 0.9f}) {
    std::vector<uint32_t> subset;
    for (uint32_t t = 0; t < m.triangle_count(); ++t)
      if (m.positions[m.triangles[t][0]].z() > above) subset.push_back(t);
    EXPECT_EQ(plan_level_sets(LevelSetQuery::isolines(m, field, sp, subset)).use_bins,
              above < 0.5f);
    std::vector<uint32_t> shuffled = subset;
    std::reverse(shuffled.begin(), shuffled.end());
    shuffled.insert(shuffled.end(), subset.begin(), subset.begin() + 10);  // repeats
    std::vector<bool> in(m.triangle_count(), false);
    for (uint32_t t : subset) in[t] = true;
    size_t kept = 0;
    for (const LevelSegment& s : full.segments) kept += in[s.triangle];
    ASSERT_GT(kept, 0u);
    ASSERT_LT(kept, full.segments.size());
    for (const auto& tris : {subset, shuffled}) {
      const LevelSetQuery q = LevelSetQuery::isolines(m, field, sp, tris);
      std::vector<LevelSets> results = {reference_level_sets(q)};
      for (const LevelSetEngine* e : engines) results.push_back(e->compute(q));
      for (const LevelSets& r : results) {
        ASSERT_EQ(r.segments.size(), kept);
        size_t j = 0;
        for (const LevelSegment& s : full.segments) {
          if (!in[s.triangle]) continue;
          const LevelSegment& g = r.segments[j++];
          EXPECT_EQ(g.triangle, s.triangle);
          EXPECT_EQ(g.level, s.level);
          EXPECT_EQ(g.edge_a, s.edge_a);
        }
      }
    }
  }
}

TEST(LevelSetsEdgeCases, InfiniteFieldValuesRemoveTheirTriangles) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  const Mesh m = uv_sphere(40, 80);
  std::vector<float> field(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) field[v] = m.positions[v].z();
  std::vector<float> holed = field;
  for (uint32_t v = 0; v < m.vertex_count(); ++v)
    if (m.positions[v].x() > 0.3f) holed[v] = std::numeric_limits<float>::infinity();
  holed[5] = std::numeric_limits<float>::quiet_NaN();  // also outside
  const LevelSpacing sp{-0.95f, 0.1f, 20};
  const LevelSets full = reference_level_sets(LevelSetQuery::isolines(m, field, sp));
  const LevelSetQuery q = LevelSetQuery::isolines(m, holed, sp);
  const LevelSets ref = reference_level_sets(q);
  size_t expected = 0;
  for (const LevelSegment& s : full.segments) {
    const Tri& t = m.triangles[s.triangle];
    expected += std::isfinite(holed[t[0]]) && std::isfinite(holed[t[1]]) && std::isfinite(holed[t[2]]);
  }
  ASSERT_LT(expected, full.segments.size());
  EXPECT_EQ(ref.segments.size(), expected);
  check_contract(q, ref);
  expect_backends_agree(q, cl, "holed field");
}

TEST(LevelSetsEdgeCases, BadQueriesThrow) {
  const auto tbb = make_tbb_level_sets();
  const Mesh m = uv_sphere(8, 16);
  const std::vector<float> short_field(3, 0.0f);
  const std::vector<uint32_t> out_of_range = {0, m.triangle_count()};
  LevelSetQuery no_mesh;
  std::vector<LevelSetQuery> bad = {
      no_mesh,
      LevelSetQuery::isolines(m, short_field, {0.0f, 0.1f, 4}),
      LevelSetQuery::slices(m, Vec3::UnitZ(), {0.0f, 0.0f, 4}),
      LevelSetQuery::slices(m, Vec3::UnitZ(), {0.0f, -1.0f, 4}),
      LevelSetQuery::slices(m, Vec3::UnitZ(), {0.0f, 0.1f, LevelSetLimits::kMaxLevels + 1}),
      LevelSetQuery::slices(m, Vec3(std::nanf(""), 0, 1), {0.0f, 0.1f, 4}),
  };
  bad.push_back(LevelSetQuery::slices(m, Vec3::UnitZ(), {0.0f, 0.1f, 4}));
  bad.back().triangles = out_of_range;
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  for (const LevelSetQuery& q : bad) {
    EXPECT_THROW(reference_level_sets(q), std::invalid_argument);
    EXPECT_THROW(tbb->compute(q), std::invalid_argument);
    if (cl) {
      EXPECT_THROW(cl->compute(q), std::invalid_argument);
    }
  }
}

TEST(LevelSetsEdgeCases, ManyLevelsUseFewerChunks) {
  // 1.5M levels (about 1500 of them within the mesh): a chunks x levels table as for few
  // levels would be too large, so the plan uses fewer chunks than the mesh size asks
  // for; results must not change.
  const Mesh m = uv_sphere(60, 120);
  const LevelSetQuery q = LevelSetQuery::slices(m, Vec3::UnitZ(), {-1000.0f, 1.3e-3f, 1500000});
  const LevelSetPlan plan = plan_level_sets(q);
  EXPECT_LT(plan.chunks, m.triangle_count() / LevelSetLimits::kMinChunkItems);
  EXPECT_LE(uint64_t(plan.chunks) * plan.stride, LevelSetLimits::kMaxTableEntries);
  std::string why;
  expect_backends_agree(q, opencl_engine(&why), "1.5M levels");
}

TEST(LevelSetsEdgeCases, DenseAndCollidingLevels) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  // Thousands of levels per triangle: beyond what one packed range word holds.
  const Mesh coarse = uv_sphere(6, 8);
  const LevelSetQuery dense = LevelSetQuery::slices(coarse, Vec3::UnitZ(), {-1.0f, 1e-4f, 20000});
  check_contract(dense, reference_level_sets(dense));
  expect_backends_agree(dense, cl, "dense levels");
  // Steps far below the float spacing at the level values: runs of consecutive levels
  // round to the same value, so estimates from 1 / step are many levels off.
  const Mesh m = uv_sphere(20, 40);
  std::vector<float> field(m.vertex_count());
  for (uint32_t v = 0; v < m.vertex_count(); ++v) field[v] = 1000.0f + 0.01f * m.positions[v].z();
  const LevelSetQuery colliding = LevelSetQuery::isolines(m, field, {999.99f, 1e-6f, 20000});
  const LevelSets ref = reference_level_sets(colliding);
  EXPECT_GT(ref.segments.size(), 0u);
  check_contract(colliding, ref);
  expect_backends_agree(colliding, cl, "colliding levels");
}

// --- threads, factory, context -----------------------------------------------------

TEST(LevelSetsThreads, ConcurrentComputeOnOneEngine) {
  std::string why;
  const LevelSetEngine* cl = opencl_engine(&why);
  const auto tbb = make_tbb_level_sets();
  const Mesh m = uv_sphere(100, 200);
  std::vector<LevelSetQuery> queries;
  for (int i = 0; i < 6; ++i) {
    const Vec3 dir = Vec3(0.1f * i, 1.0f, 0.3f).normalized();
    queries.push_back(LevelSetQuery::slices(m, dir, spacing_over(m, dir, 40 + 10 * i)));
  }
  std::vector<const LevelSetEngine*> engines = {tbb.get()};
  if (cl) engines.push_back(cl);
  for (const LevelSetEngine* e : engines) {
    SCOPED_TRACE(e->name());
    std::vector<LevelSets> serial;
    for (const auto& q : queries) serial.push_back(e->compute(q));
    std::vector<LevelSets> parallel(queries.size() * 3);
    std::vector<std::thread> threads;
    for (size_t i = 0; i < parallel.size(); ++i)
      threads.emplace_back([&, i] { parallel[i] = e->compute(queries[i % queries.size()]); });
    for (auto& t : threads) t.join();
    for (size_t i = 0; i < parallel.size(); ++i) {
      const LevelSets& want = serial[i % queries.size()];
      ASSERT_EQ(parallel[i].segments.size(), want.segments.size());
      EXPECT_EQ(std::memcmp(parallel[i].segments.data(), want.segments.data(),
                            want.segments.size() * sizeof(LevelSegment)),
                0);
    }
  }
}

TEST(LevelSetsFactory, PicksTheRequestedBackend) {
  EXPECT_EQ(make_level_set_engine(Backend::Tbb)->backend(), Backend::Tbb);
  EXPECT_EQ(make_tbb_level_sets()->name(), "tbb");
  std::string notice;
  const auto e = make_level_set_engine(Backend::OpenCL, [&](const std::string& s) { notice = s; });
  std::string why;
  if (opencl_engine(&why)) {
    EXPECT_EQ(e->backend(), Backend::OpenCL);
    EXPECT_TRUE(notice.empty());
    EXPECT_EQ(e->name().rfind("opencl: ", 0), 0u);
  } else {
    EXPECT_EQ(e->backend(), Backend::Tbb);
    EXPECT_NE(notice.find("TBB"), std::string::npos);
  }
}

// make_opencl_level_sets(min_triangles): a query cutting fewer triangles runs on the twin,
// the rest on the kernels, each with its backend's result; 0 sends everything to the
// kernels. bodyskel's engine (make_level_set_engine) routes at its option's count.
TEST(LevelSetsFactory, OpenClSendsQueriesUnderItsMinimumToTheTwin) {
  std::string why;
  if (!opencl_engine(&why)) GTEST_SKIP() << "no OpenCL: " << why;
  const Mesh m = uv_sphere(60, 120);
  const uint32_t n = m.triangle_count();
  std::vector<float> field(m.vertex_count());
  for (size_t v = 0; v < field.size(); ++v) field[v] = m.positions[v].x() + 0.5f * m.positions[v].z();
  std::vector<uint32_t> quarter;
  for (uint32_t t = 0; t < n; t += 4) quarter.push_back(t);
  const LevelSpacing s = spacing_over(m, Vec3::UnitZ(), 40);
  const LevelSetQuery whole = LevelSetQuery::slices(m, Vec3::UnitZ(), s);
  const LevelSetQuery part = LevelSetQuery::isolines(m, field, {-1.0f, 0.05f, 40}, quarter);

  const auto routed = make_opencl_level_sets(n / 2);
  EXPECT_EQ(routed->backend(), Backend::OpenCL);
  EXPECT_EQ(routed->backend_for(whole), Backend::OpenCL);
  EXPECT_EQ(routed->backend_for(part), Backend::Tbb);
  EXPECT_NE(routed->name().find("; queries under " + std::to_string(n / 2) + " triangles on tbb"), std::string::npos)
      << routed->name();
  const float tol = 1e-5f * bounds(m).diagonal();
  const auto tbb = make_tbb_level_sets();
  // The twin's result to the bit; the kernels' to the backends' tolerance.
  const LevelSets want_part = tbb->compute(part), got_part = routed->compute(part);
  EXPECT_EQ(expect_same(want_part, got_part, 0.0f), 2 * want_part.segments.size());
  expect_same(tbb->compute(whole), routed->compute(whole), tol);

  const auto kernels = make_opencl_level_sets();
  EXPECT_EQ(kernels->backend_for(part), Backend::OpenCL);
  EXPECT_EQ(kernels->name().find("queries under"), std::string::npos);

  const auto bodyskel_engine = make_level_set_engine(Backend::OpenCL);
  const uint32_t below = LevelSetEngineOptions{}.opencl_min_triangles;
  ASSERT_GT(below, n);  // the sphere is a small query for it
  EXPECT_EQ(bodyskel_engine->backend_for(whole), Backend::Tbb);
  EXPECT_EQ(make_level_set_engine(Backend::OpenCL, {}, LevelSetEngineOptions{0})->backend_for(whole),
            Backend::OpenCL);
}

TEST(OpenClContext, UnknownDeviceNameThrowsWithTheChoices) {
  std::string why;
  if (!opencl_engine(&why)) GTEST_SKIP() << "no OpenCL: " << why;
  try {
    OpenClContext ctx(OpenClOptions{"no such device 42"});
    FAIL() << "expected BackendError";
  } catch (const BackendError& e) {
    EXPECT_NE(std::string(e.what()).find("available:"), std::string::npos) << e.what();
  }
}

TEST(OpenClContext, SharedContextIsBuiltOnce) {
  std::string why;
  if (!opencl_engine(&why)) GTEST_SKIP() << "no OpenCL: " << why;
  EXPECT_EQ(OpenClContext::shared().get(), OpenClContext::shared().get());
  EXPECT_EQ(OpenClContext::shared()->build_options().find("fast-relaxed"), std::string::npos);
}

}  // namespace
}  // namespace bodyskel
