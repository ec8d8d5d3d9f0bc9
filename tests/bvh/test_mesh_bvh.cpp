#include "algo/mesh_bvh.h"
#include "algo/triangle_queries.h"
#include "bvh/shapes.h"
#include "core/error.h"

#include <gtest/gtest.h>
#include <tbb/task_arena.h>

#include <cstring>
#include <optional>
#include <random>

namespace bodyskel {
namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

Vec3 random_unit(std::mt19937& rng) {
  std::normal_distribution<float> g;
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

Vec3 random_in(std::mt19937& rng, const Aabb& box, float grow) {
  std::uniform_real_distribution<float> u(0, 1);
  const Vec3 lo = box.lo - Vec3::Constant(grow), hi = box.hi + Vec3::Constant(grow);
  return lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
}

// Independent check of the primitive: Moller-Trumbore in double.
struct MtHit {
  double t, u, v;
};
std::optional<MtHit> moller_trumbore(const Vec3& o, const Vec3& d, const Vec3& p0, const Vec3& p1,
                                     const Vec3& p2) {
  const Vec3d e1 = (p1 - p0).cast<double>(), e2 = (p2 - p0).cast<double>(), dd = d.cast<double>();
  const Vec3d pv = dd.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-12) return std::nullopt;
  const Vec3d tv = (o - p0).cast<double>();
  const Vec3d qv = tv.cross(e1);
  return MtHit{e2.dot(qv) / det, tv.dot(pv) / det, dd.dot(qv) / det};
}

TEST(WatertightRay, AgreesWithMollerTrumboreAwayFromEdges) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> u(-1, 1);
  int hits = 0, checked = 0;
  for (int i = 0; i < 20000; ++i) {
    const Vec3 p0(u(rng), u(rng), u(rng)), p1(u(rng), u(rng), u(rng)), p2(u(rng), u(rng), u(rng));
    const Vec3 o = 2 * Vec3(u(rng), u(rng), u(rng));
    const Vec3 target = (p0 + p1 + p2) / 3 + 0.5f * Vec3(u(rng), u(rng), u(rng));
    const Vec3 d = (target - o) * (0.5f + std::abs(u(rng)));  // not unit
    const auto mt = moller_trumbore(o, d, p0, p1, p2);
    const auto w = WatertightRay(o, d).intersect(p0, p1, p2, 0.0, kInf);
    if (!mt) continue;
    const double margin = std::min({mt->u, mt->v, 1 - mt->u - mt->v, mt->t});
    if (std::abs(margin) < 1e-4) continue;  // too close to an edge to call
    ++checked;
    ASSERT_EQ(margin > 0, w.has_value()) << i;
    if (w) {
      ++hits;
      EXPECT_NEAR(w->t, mt->t, 1e-4 * (1 + mt->t));
      EXPECT_NEAR(w->u, mt->u, 1e-4);
      EXPECT_NEAR(w->v, mt->v, 1e-4);
    }
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(checked, 10000);
}

TEST(WatertightRay, RespectsTheTRange) {
  const Vec3 p0(-1, -1, 0), p1(1, -1, 0), p2(0, 1, 0);
  const WatertightRay ray(Vec3(0, 0, 2), Vec3(0, 0, -1));
  EXPECT_TRUE(ray.intersect(p0, p1, p2, 0, 2.0).has_value());
  EXPECT_FALSE(ray.intersect(p0, p1, p2, 0, 1.9).has_value());
  EXPECT_FALSE(ray.intersect(p0, p1, p2, 2.1, kInf).has_value());
  const WatertightRay back(Vec3(0, 0, 2), Vec3(0, 0, 1));
  EXPECT_FALSE(back.intersect(p0, p1, p2, 0, kInf).has_value());
  ASSERT_TRUE(back.intersect(p0, p1, p2, -kInf, kInf).has_value());
  EXPECT_DOUBLE_EQ(back.intersect(p0, p1, p2, -kInf, kInf)->t, -2.0);
}

// Rays through the vertices, edges and diagonals of a grid sheet, straight down and
// slanted (chosen so the projected coordinates are exact and edge functions exactly
// zero): each must cross the sheet exactly once.
TEST(WatertightRay, SharedEdgesAndVerticesCountOnce) {
  const Mesh m = shapes::sheet(1.0f, 8);
  const TriangleBvh bvh(m);
  const Vec3 dirs[] = {{0, 0, -1}, {-1, -1, -4}, {1, 0, -2}, {0, -1, -1}, {1, -1, -1}};
  std::vector<TriangleBvh::Hit> hits, ref;
  int rays = 0;
  for (const Vec3& d : dirs)
    for (int i = -15; i <= 15; ++i)
      for (int j = -15; j <= 15; ++j) {
        const Vec3 on(i / 16.0f, j / 16.0f, 0);  // vertices, edge midpoints, quad centres
        const Vec3 a = on - d, b = on + d;       // crosses z = 0 at `on`, at t = 1/2
        bvh.all_hits(a, b, hits);
        reference_all_hits(m, a, b, ref);
        ASSERT_EQ(hits.size(), 1u) << "dir " << d.transpose() << " at " << on.transpose();
        ASSERT_EQ(ref.size(), 1u);
        EXPECT_EQ(hits[0].triangle, ref[0].triangle);
        EXPECT_FLOAT_EQ(hits[0].t, 0.5f);
        ++rays;
      }
  EXPECT_EQ(rays, 5 * 31 * 31);
}

// Whole lines along the axes through an axis-aligned grid cube, on grid lines and
// vertices: two crossings each; rays from the inside: one.
TEST(WatertightRay, AxisAlignedLinesThroughGridCube) {
  const Mesh m = shapes::grid_cube(1.0f, 4);
  const TriangleBvh bvh(m);
  std::vector<TriangleBvh::Hit> hits;
  for (int axis = 0; axis < 3; ++axis)
    for (int i = -7; i <= 7; ++i)
      for (int j = -7; j <= 7; ++j) {
        Vec3 p = Vec3::Zero(), d = Vec3::Zero();
        p[(axis + 1) % 3] = i / 8.0f;
        p[(axis + 2) % 3] = j / 8.0f;
        d[axis] = 1;
        hits.clear();
        bvh.ray_hits(p, d, -kInf, kInf, hits);
        ASSERT_EQ(hits.size(), 2u) << p.transpose() << " axis " << axis;
        hits.clear();
        bvh.ray_hits(p, d, 0, kInf, hits);
        ASSERT_EQ(hits.size(), 1u);
        EXPECT_FLOAT_EQ(hits[0].t, 1.0f);
        // The segment ending exactly on the face (on a vertex or edge there) still hits.
        EXPECT_TRUE(bvh.segment_crosses_surface(p, p + d));
        EXPECT_FALSE(bvh.segment_crosses_surface(p, p + 0.999f * d));
      }
}

TEST(WatertightRay, PoleFanOfUvSphereCountsOnce) {
  const Mesh m = shapes::uv_sphere(Vec3::Zero(), 1.0f, 12, 16);
  const TriangleBvh bvh(m);
  std::vector<TriangleBvh::Hit> hits;
  bvh.ray_hits(Vec3::Zero(), Vec3(0, 0, 1), -kInf, kInf, hits);
  EXPECT_EQ(hits.size(), 2u);
  hits.clear();
  bvh.ray_hits(Vec3(0, 0, 0.5f), Vec3(0, 0, 3), 0, kInf, hits);  // up through the pole
  ASSERT_EQ(hits.size(), 1u);
  EXPECT_NEAR(hits[0].t, 1.0f / 6.0f, 1e-6);
}

struct Case {
  const char* name;
  Mesh mesh;
};

std::vector<Case> reference_cases() {
  std::vector<Case> cases;
  cases.push_back({"sphere", shapes::uv_sphere(Vec3::Zero(), 1.0f, 24, 32)});
  cases.push_back({"torus", shapes::torus(1.0f, 0.3f, 48, 16)});
  cases.push_back({"grid_cube", shapes::grid_cube(1.0f, 6)});
  cases.push_back({"nested", shapes::merged(shapes::uv_sphere(Vec3::Zero(), 1.0f, 16, 24),
                                            shapes::uv_sphere(Vec3::Zero(), 0.5f, 12, 16))});
  cases.push_back(
      {"overlapping", shapes::merged(shapes::uv_sphere(Vec3::Zero(), 1.0f, 16, 24),
                                     shapes::uv_sphere(Vec3(0.8f, 0, 0), 0.7f, 16, 24))});
  // Triangle soup: overlapping, intersecting, all sizes.
  Mesh soup;
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1), s(0.001f, 0.5f);
  for (int t = 0; t < 3000; ++t) {
    const Vec3 c(u(rng), u(rng), u(rng));
    const float r = s(rng);
    for (int k = 0; k < 3; ++k) soup.positions.push_back(c + r * Vec3(u(rng), u(rng), u(rng)));
    soup.triangles.push_back({uint32_t(3 * t), uint32_t(3 * t + 1), uint32_t(3 * t + 2)});
  }
  cases.push_back({"soup", std::move(soup)});
  return cases;
}

void expect_same(const std::optional<TriangleBvh::Hit>& a,
                 const std::optional<TriangleBvh::Hit>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (!a) return;
  EXPECT_EQ(a->triangle, b->triangle);
  EXPECT_EQ(a->t, b->t);
  EXPECT_EQ(a->u, b->u);
  EXPECT_EQ(a->v, b->v);
}

// Queries in and around `box` (default: the mesh's bounds).
void check_against_reference(const Mesh& m, const TriangleBvh& bvh, uint32_t seed,
                             const std::optional<Aabb>& region = {}) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0, 1);
  const Aabb box = region ? *region : bounds(m);
  const float diag = box.diagonal();
  std::vector<TriangleBvh::Hit> hits, ref;
  int found = 0;
  for (int i = 0; i < 300; ++i) {
    const Vec3 o = random_in(rng, box, 0.3f * diag);
    // Half the rays aimed into the mesh's box, so thin shapes get hits too.
    const Vec3 aim = i % 2 ? random_in(rng, box, 0) - o : random_unit(rng);
    const Vec3 d = aim.normalized() * (0.1f + 2 * u(rng));
    const float t_max = i % 3 == 0 ? kInf : u(rng) * diag;
    const auto h = bvh.first_hit(o, d, t_max);
    expect_same(h, reference_first_hit(m, o, d, t_max));
    found += h.has_value();

    const Vec3 a = random_in(rng, box, 0.1f * diag), b = random_in(rng, box, 0.1f * diag);
    bvh.all_hits(a, b, hits);
    reference_all_hits(m, a, b, ref);
    ASSERT_EQ(hits.size(), ref.size());
    for (size_t k = 0; k < hits.size(); ++k) {
      EXPECT_EQ(hits[k].triangle, ref[k].triangle);
      EXPECT_EQ(hits[k].t, ref[k].t);
      if (k) {
        EXPECT_LE(hits[k - 1].t, hits[k].t);
      }
    }
    EXPECT_EQ(bvh.segment_crosses_surface(a, b), !ref.empty());

    const Vec3 p = random_in(rng, box, 0.2f * diag);
    const auto n = bvh.nearest(p), rn = reference_nearest(m, p);
    EXPECT_EQ(n.triangle, rn.triangle);
    EXPECT_EQ(n.distance, rn.distance);
    EXPECT_EQ(n.point, rn.point);
  }
  EXPECT_GT(found, 30);
}

constexpr BvhSplit kSplits[] = {BvhSplit::Sah, BvhSplit::Median, BvhSplit::Morton};

TEST(TriangleBvh, MatchesBruteForceReference) {
  for (const Case& c : reference_cases()) {
    SCOPED_TRACE(c.name);
    for (BvhSplit split : kSplits) {
      BvhOptions o;
      o.split = split;
      check_against_reference(c.mesh, TriangleBvh(c.mesh, o), 11);
    }
    for (BvhSplit split : {BvhSplit::Sah, BvhSplit::Morton}) {
      BvhOptions big;
      big.split = split;
      big.max_leaf_triangles = 16;
      big.sah_bins = 3;
      check_against_reference(c.mesh, TriangleBvh(c.mesh, big), 12);
    }
  }
}

// Every triangle in exactly one leaf, leaves within the size limit, boxes nested and
// holding their triangles.
void check_structure(const Mesh& m, const TriangleBvh& bvh, int max_leaf) {
  const auto& nodes = bvh.nodes();
  const auto& ids = bvh.leaf_triangles();
  ASSERT_EQ(ids.size(), m.triangles.size());
  std::vector<int> seen(m.triangles.size(), 0);
  auto contains = [](const TriangleBvh::Node& outer, const TriangleBvh::Node& inner) {
    for (int k = 0; k < 3; ++k)
      if (inner.lo[k] < outer.lo[k] || inner.hi[k] > outer.hi[k]) return false;
    return true;
  };
  for (uint32_t i = 0; i < nodes.size(); ++i) {
    const auto& n = nodes[i];
    if (n.count == 0) {
      ASSERT_LT(n.index, nodes.size());
      ASSERT_GT(n.index, i + 1);
      EXPECT_TRUE(contains(n, nodes[i + 1]));
      EXPECT_TRUE(contains(n, nodes[n.index]));
      continue;
    }
    EXPECT_LE(n.count, uint32_t(max_leaf));
    ASSERT_LE(n.index + n.count, ids.size());
    for (uint32_t k = n.index; k < n.index + n.count; ++k) {
      ++seen[ids[k]];
      for (uint32_t v : m.triangles[ids[k]])
        for (int a = 0; a < 3; ++a) {
          EXPECT_LE(n.lo[a], m.positions[v][a]);
          EXPECT_GE(n.hi[a], m.positions[v][a]);
        }
    }
  }
  for (int s : seen) ASSERT_EQ(s, 1);
  const auto st = bvh.stats();
  EXPECT_EQ(st.nodes, nodes.size());
  EXPECT_EQ(st.nodes, 2 * st.leaves - 1);
}

TEST(TriangleBvh, StructureIsValid) {
  const Mesh m = shapes::torus(1.0f, 0.3f, 96, 32);
  for (BvhSplit split : kSplits)
    for (int leaf : {1, 4, 16}) {
      BvhOptions o;
      o.split = split;
      o.max_leaf_triangles = leaf;
      check_structure(m, TriangleBvh(m, o), leaf);
    }
}

TEST(TriangleBvh, SahTreeIsCheaperThanMedian) {
  const Mesh m = shapes::merged(shapes::uv_sphere(Vec3::Zero(), 1.0f, 64, 128),
                                shapes::torus(3.0f, 0.2f, 256, 16));
  BvhOptions sah, median;
  sah.split = BvhSplit::Sah;
  median.split = BvhSplit::Median;
  const double sah_cost = TriangleBvh(m, sah).stats().sah_cost;
  const double median_cost = TriangleBvh(m, median).stats().sah_cost;
  EXPECT_LT(sah_cost, median_cost);
}

// Big enough for the parallel paths (tasks and parallel binning): the tree must be the
// same on one thread as on all.
TEST(TriangleBvh, ParallelBuildEqualsSerialBuild) {
  const Mesh m = shapes::uv_sphere(Vec3(0.1f, 0.2f, 0.3f), 1.0f, 300, 400);
  ASSERT_GT(m.triangle_count(), 200000u);
  for (BvhSplit split : kSplits) {
    BvhOptions o;
    o.split = split;
    const TriangleBvh parallel(m, o);
    tbb::task_arena one(1);
    std::optional<TriangleBvh> serial;
    one.execute([&] { serial.emplace(m, o); });
    ASSERT_EQ(parallel.nodes().size(), serial->nodes().size());
    EXPECT_EQ(0, std::memcmp(parallel.nodes().data(), serial->nodes().data(),
                             parallel.nodes().size() * sizeof(TriangleBvh::Node)));
    EXPECT_EQ(parallel.leaf_triangles(), serial->leaf_triangles());
    check_structure(m, parallel, o.max_leaf_triangles);
  }
}

// Triangles the Morton grid over the whole box cannot tell apart: a small dense sphere
// far from one outlier (in one cell: coded again on their own box), a pile of
// coincident triangles (split at the middle), and a chain of triangles at x = 2^-k, each
// nearer the others than the last, which only a split at the middle past the depth limit
// keeps from a tree as deep as the chain.
// Expected traversal cost of the nodes inside `region`, relative to its area: low for a
// tree over the triangles there, about their count for a list of boxes each as big as
// the region.
double cost_inside(const TriangleBvh& bvh, const Aabb& region) {
  auto half_area = [](const float* lo, const float* hi) {
    const Vec3 e(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]);
    return double(e.x()) * e.y() + double(e.y()) * e.z() + double(e.z()) * e.x();
  };
  const float rlo[3] = {region.lo.x(), region.lo.y(), region.lo.z()};
  const float rhi[3] = {region.hi.x(), region.hi.y(), region.hi.z()};
  double cost = 0;
  for (const TriangleBvh::Node& n : bvh.nodes()) {
    bool inside = true;
    for (int k = 0; k < 3; ++k) inside = inside && n.lo[k] >= rlo[k] && n.hi[k] <= rhi[k];
    if (inside) cost += half_area(n.lo, n.hi) / half_area(rlo, rhi) * (n.count ? n.count : 1);
  }
  return cost;
}

TEST(TriangleBvh, MortonBuildOfCrowdedCentroids) {
  // Shuffled, so that the triangle order says nothing about where they are.
  Mesh outlier = shapes::uv_sphere(Vec3(0.5f, 0.5f, 0.5f), 1e-2f, 24, 32);
  std::mt19937 rng(5);
  std::shuffle(outlier.triangles.begin(), outlier.triangles.end(), rng);
  const Aabb sphere = bounds(outlier);
  const uint32_t far = outlier.vertex_count();
  outlier.positions.insert(outlier.positions.end(), {Vec3(100, 100, 100), Vec3(101, 100, 100), Vec3(100, 101, 100)});
  outlier.triangles.push_back({far, far + 1, far + 2});

  Mesh pile;
  pile.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  for (int i = 0; i < 500; ++i) pile.triangles.push_back({0, 1, 2});

  Mesh chain;
  for (uint32_t k = 0; k < 120; ++k) {
    const float x = std::ldexp(1.0f, -int(k)), s = x / 8;
    chain.positions.insert(chain.positions.end(), {Vec3(x, 0, 0), Vec3(x, s, 0), Vec3(x, 0, s)});
    chain.triangles.push_back({3 * k, 3 * k + 1, 3 * k + 2});
  }

  BvhOptions o;
  o.split = BvhSplit::Morton;
  for (const Mesh* m : {&outlier, &pile, &chain}) {
    const TriangleBvh bvh(*m, o);
    check_structure(*m, bvh, o.max_leaf_triangles);
    EXPECT_LE(bvh.stats().max_depth, 100u);
  }
  // The sphere far from the outlier gets a spatial tree of its own, as good as the
  // median build's, not a list split in triangle order.
  const TriangleBvh bvh(outlier, o);
  BvhOptions median;
  median.split = BvhSplit::Median;
  const Aabb around{sphere.lo - Vec3::Constant(2e-4f), sphere.hi + Vec3::Constant(2e-4f)};  // boxes: +1e-4
  EXPECT_LT(cost_inside(bvh, around), 1.5 * cost_inside(TriangleBvh(outlier, median), around));
  check_against_reference(outlier, bvh, 13, sphere);
  // The chain runs into the depth limit: past it, splits by count.
  EXPECT_GT(TriangleBvh(chain, o).stats().max_depth, 64u);
}

TEST(TriangleBvh, NearestOnSphereIsRadialDistance) {
  const Mesh m = shapes::uv_sphere(Vec3::Zero(), 1.0f, 64, 128);
  const TriangleBvh bvh(m);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> r(0.2f, 2.0f);
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = random_unit(rng) * r(rng);
    const auto n = bvh.nearest(p);
    EXPECT_NEAR(n.distance, std::abs(p.norm() - 1.0f), 2e-3f);  // chord sag ~ 1.2e-3
    EXPECT_NEAR((n.point - p).norm(), n.distance, 1e-6f);
  }
}

TEST(TriangleBvh, DegenerateQueries) {
  const Mesh m = shapes::uv_sphere(Vec3::Zero(), 1.0f, 8, 8);
  const TriangleBvh bvh(m);
  EXPECT_FALSE(bvh.first_hit(Vec3::Zero(), Vec3::Zero(), kInf));
  EXPECT_FALSE(bvh.first_hit(Vec3::Zero(), Vec3(1, 0, 0), -1));
  EXPECT_FALSE(bvh.segment_crosses_surface(Vec3(2, 0, 0), Vec3(2, 0, 0)));
  std::vector<TriangleBvh::Hit> hits{{1, 2, 3, 4}};
  bvh.all_hits(Vec3(3, 0, 0), Vec3(3, 1, 0), hits);  // clears what was there
  EXPECT_TRUE(hits.empty());
  const float nan = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(bvh.first_hit(Vec3(nan, 0, 0), Vec3(1, 0, 0), kInf));
  EXPECT_FALSE(bvh.first_hit(Vec3::Zero(), Vec3(0, kInf, 0), kInf));
  EXPECT_FALSE(bvh.segment_crosses_surface(Vec3::Zero(), Vec3(nan, 5, 0)));
  EXPECT_EQ(bvh.nearest(Vec3(0, nan, 0)).triangle, UINT32_MAX);
  const auto h = bvh.first_hit(Vec3(0, 0, 0.1f), Vec3(1e-30f, 0, 0), kInf);  // tiny dir
  ASSERT_TRUE(h);
  EXPECT_GT(h->t, 5e29f);
}

TEST(TriangleBvh, EmptyMesh) {
  const Mesh m;
  const TriangleBvh bvh(m);
  EXPECT_FALSE(bvh.first_hit(Vec3::Zero(), Vec3(1, 0, 0), kInf));
  EXPECT_FALSE(bvh.segment_crosses_surface(Vec3::Zero(), Vec3(1, 0, 0)));
  const auto n = bvh.nearest(Vec3(1, 2, 3));
  EXPECT_EQ(n.triangle, UINT32_MAX);
  EXPECT_EQ(n.distance, kInf);
  EXPECT_EQ(bvh.stats().nodes, 0u);
}

TEST(TriangleBvh, RejectsBadInput) {
  Mesh m = shapes::uv_sphere(Vec3::Zero(), 1.0f, 4, 4);
  m.meta.source_path = "bad.obj";
  Mesh out_of_range = m;
  out_of_range.triangles[2][1] = m.vertex_count();
  try {
    TriangleBvh bvh(out_of_range);
    FAIL() << "no throw";
  } catch (const InputError& e) {
    EXPECT_EQ(e.path(), "bad.obj");
    EXPECT_NE(std::string(e.what()).find("triangle 2"), std::string::npos) << e.what();
  }
  Mesh nan = m;
  nan.positions[1].y() = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW((void)TriangleBvh(nan), InputError);
  BvhOptions o;
  o.max_leaf_triangles = 0;
  EXPECT_THROW((void)TriangleBvh(m, o), std::invalid_argument);
  o = {};
  o.sah_bins = 65;
  EXPECT_THROW((void)TriangleBvh(m, o), std::invalid_argument);
}

TEST(ClosestPointOnTriangle, RegionsAndDegenerates) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, -1, 1), a, b, c), a);
  EXPECT_EQ(closest_point_on_triangle(Vec3(2, -1, 0), a, b, c), b);
  EXPECT_EQ(closest_point_on_triangle(Vec3(-1, 3, 0), a, b, c), c);
  EXPECT_TRUE(closest_point_on_triangle(Vec3(0.5f, -2, 0), a, b, c).isApprox(Vec3(0.5f, 0, 0)));
  EXPECT_TRUE(closest_point_on_triangle(Vec3(1, 1, 0), a, b, c).isApprox(Vec3(0.5f, 0.5f, 0)));
  EXPECT_TRUE(
      closest_point_on_triangle(Vec3(0.2f, 0.3f, 5), a, b, c).isApprox(Vec3(0.2f, 0.3f, 0)));
  // Collinear and point-like triangles give finite points on them.
  const Vec3 q = closest_point_on_triangle(Vec3(0.5f, 1, 0), a, b, Vec3(2, 0, 0));
  EXPECT_TRUE(q.isApprox(Vec3(0.5f, 0, 0))) << q.transpose();
  EXPECT_EQ(closest_point_on_triangle(Vec3(3, 3, 3), a, a, a), a);
  const Vec3 r = closest_point_on_triangle(Vec3(0.5f, 1, 0), a, a, b);
  EXPECT_TRUE(r.isApprox(Vec3(0.5f, 0, 0))) << r.transpose();
}

}  // namespace
}  // namespace bodyskel
