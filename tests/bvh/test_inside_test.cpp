#include "algo/inside_test.h"
#include "bvh/shapes.h"

#include <gtest/gtest.h>

#include <functional>
#include <random>

namespace bodyskel {
namespace {

// A mesh with its BVH and inside test, kept together (both reference the mesh).
struct Scene {
  explicit Scene(Mesh m, InsideTestOptions o = {})
      : mesh(std::move(m)), bvh(mesh), test(mesh, bvh, o) {}
  Mesh mesh;
  TriangleBvh bvh;
  InsideTest test;
};

Vec3 random_in(std::mt19937& rng, const Aabb& box, float grow) {
  std::uniform_real_distribution<float> u(0, 1);
  const Vec3 lo = box.lo - Vec3::Constant(grow), hi = box.hi + Vec3::Constant(grow);
  return lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(hi - lo);
}

// Random points around the mesh: the fast test must give the reference's answer on all
// of them, and the analytic answer where `truth` is not empty (points far enough from
// the surface that tessellation does not matter).
void check_points(const Scene& s, const std::function<std::optional<bool>(const Vec3&)>& truth,
                  int n = 400) {
  std::mt19937 rng(5);
  const Aabb box = bounds(s.mesh);
  std::vector<Vec3> pts;
  int decided = 0, inside = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = random_in(rng, box, 0.15f * box.diagonal());
    pts.push_back(p);
    const bool in = s.test.inside(p);
    ASSERT_EQ(in, reference_inside(s.mesh, {}, p)) << p.transpose();
    if (auto t = truth(p)) {
      ASSERT_EQ(in, *t) << p.transpose();
      ++decided;
      inside += *t;
    }
  }
  EXPECT_GT(decided, n / 2);
  EXPECT_GT(inside, 0);
  const std::vector<uint8_t> many = s.test.inside_many(pts);
  for (size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(bool(many[i]), s.test.inside(pts[i]));
}

// True/false with a margin of `band` around the surface |f| = 0 (f < 0 inside).
std::optional<bool> banded(float f, float band) {
  if (std::abs(f) < band) return std::nullopt;
  return f < 0;
}

TEST(InsideTest, Sphere) {
  const Scene s(shapes::uv_sphere(Vec3(0.1f, -0.2f, 0.3f), 1.0f, 32, 48));
  check_points(
      s, [](const Vec3& p) { return banded((p - Vec3(0.1f, -0.2f, 0.3f)).norm() - 1, 0.02f); });
  EXPECT_EQ(s.test.component_count(), 1u);
}

TEST(InsideTest, Torus) {
  const Scene s(shapes::torus(1.0f, 0.3f, 96, 32));
  check_points(s, [](const Vec3& p) {
    const float q = std::hypot(std::hypot(p.x(), p.y()) - 1.0f, p.z());
    return banded(q - 0.3f, 0.02f);
  });
  EXPECT_FALSE(s.test.inside(Vec3::Zero()));  // the hole of the ring
}

TEST(InsideTest, AxisAlignedGridCube) {
  const Scene s(shapes::grid_cube(1.0f, 8));
  check_points(s, [](const Vec3& p) { return banded(p.cwiseAbs().maxCoeff() - 1, 1e-3f); });
  // Points on the grid's own coordinate planes.
  for (float x : {-0.75f, -0.25f, 0.0f, 0.5f})
    for (float y : {-0.5f, 0.0f, 0.25f}) EXPECT_TRUE(s.test.inside(Vec3(x, y, 0.5f)));
}

TEST(InsideTest, NestedSpheresTheShellBetweenIsInside) {
  const Scene s(shapes::merged(shapes::uv_sphere(Vec3::Zero(), 1.0f, 32, 48),
                               shapes::uv_sphere(Vec3::Zero(), 0.5f, 24, 32)));
  EXPECT_EQ(s.test.component_count(), 2u);
  EXPECT_TRUE(s.test.inside(Vec3(0.75f, 0, 0)));  // between: odd for the outer only
  EXPECT_TRUE(s.test.inside(Vec3(0, 0.1f, 0)));   // in both: even in total, odd for each
  EXPECT_FALSE(s.test.inside(Vec3(0, 0, 1.2f)));
  check_points(s, [](const Vec3& p) { return banded(p.norm() - 1, 0.02f); });
}

TEST(InsideTest, OverlappingSpheresUnion) {
  const Vec3 c(0.8f, 0, 0);
  const Scene s(shapes::merged(shapes::uv_sphere(Vec3::Zero(), 1.0f, 32, 48),
                               shapes::uv_sphere(c, 0.7f, 32, 48)));
  EXPECT_TRUE(s.test.inside(Vec3(0.5f, 0, 0)));   // in both
  EXPECT_TRUE(s.test.inside(Vec3(1.3f, 0, 0)));   // in the small one only
  EXPECT_TRUE(s.test.inside(Vec3(-0.5f, 0, 0)));  // in the big one only
  check_points(s, [&](const Vec3& p) {
    const float a = p.norm() - 1, b = (p - c).norm() - 0.7f;
    if (std::abs(a) < 0.02f || std::abs(b) < 0.02f) return std::optional<bool>{};
    return std::optional<bool>(a < 0 || b < 0);
  });
}

TEST(InsideTest, SphereWithAHoleStillHoldsItsCentre) {
  // A cap of half-angle ~37 degrees cut away: an open boundary, lines through the hole
  // abstain and the others outvote them.
  const Mesh holed = shapes::without(shapes::uv_sphere(Vec3::Zero(), 1.0f, 32, 48),
                                     [](const Vec3& c) { return c.z() > 0.8f; });
  const Scene s(holed);
  EXPECT_TRUE(s.test.inside(Vec3::Zero()));
  EXPECT_TRUE(reference_inside(s.mesh, {}, Vec3::Zero()));
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-0.5f, 0.5f);
  int inside = 0;
  for (int i = 0; i < 200; ++i) inside += s.test.inside(Vec3(u(rng), u(rng), u(rng) - 0.2f));
  EXPECT_EQ(inside, 200);
  EXPECT_FALSE(s.test.inside(Vec3(0, 0, 1.5f)));  // above the hole
  EXPECT_FALSE(s.test.inside(Vec3(1.5f, 0, 0)));
}

TEST(InsideTest, TwoOpenHalvesMeetingAtASeamHoldTheirInside) {
  // A sphere cut into two open hemispheres that are separate pieces (no shared vertex):
  // most lines through the centre leave through one piece forwards, the other backwards.
  const Mesh sphere = shapes::uv_sphere(Vec3::Zero(), 1.0f, 32, 48);
  const Scene s(shapes::merged(shapes::without(sphere, [](const Vec3& c) { return c.z() > 0; }),
                               shapes::without(sphere, [](const Vec3& c) { return c.z() <= 0; })));
  check_points(s, [](const Vec3& p) { return banded(p.norm() - 1, 0.02f); });
  for (float z : {-0.5f, 0.0f, 0.05f, 0.5f}) EXPECT_TRUE(s.test.inside(Vec3(0.1f, 0.0f, z))) << z;
}

TEST(InsideTest, OpenSheetHasNoInside) {
  const Scene s(shapes::sheet(1.0f, 16));
  std::mt19937 rng(2);
  const Aabb box{Vec3(-1.5f, -1.5f, -0.5f), Vec3(1.5f, 1.5f, 0.5f)};
  for (int i = 0; i < 500; ++i) {
    const Vec3 p = random_in(rng, box, 0);
    ASSERT_FALSE(s.test.inside(p)) << p.transpose();
    ASSERT_FALSE(reference_inside(s.mesh, {}, p));
  }
  // Even right next to it, and with many lines.
  const Scene many(shapes::sheet(1.0f, 16), InsideTestOptions{31});
  EXPECT_FALSE(many.test.inside(Vec3(0.1f, 0.2f, 1e-3f)));
  EXPECT_FALSE(many.test.inside(Vec3(0.1f, 0.2f, -1e-3f)));
}

TEST(InsideTest, OutsideFractionOfSegments) {
  const Scene s(shapes::uv_sphere(Vec3::Zero(), 1.0f, 32, 48));
  EXPECT_EQ(s.test.outside_fraction(Vec3::Zero(), Vec3(0, 0, 0.5f)), 0.0f);
  // Samples at x = 2i/15: i = 0..7 inside (x <= 0.93), i = 8..15 outside.
  EXPECT_EQ(s.test.outside_fraction(Vec3::Zero(), Vec3(2, 0, 0), 16), 0.5f);
  EXPECT_EQ(s.test.outside_fraction(Vec3(2, 0, 0), Vec3(3, 0, 0), 4), 1.0f);
  EXPECT_EQ(s.test.outside_fraction(Vec3(2, 0, 0), Vec3::Zero(), 1), 1.0f);  // a only
  EXPECT_THROW((void)s.test.outside_fraction(Vec3::Zero(), Vec3(1, 0, 0), 0),
               std::invalid_argument);
}

TEST(InsideTest, DirectionsAreSpreadAndOffTheAxes) {
  for (int n : {1, 3, 5, 7, 9, 11, 15}) {
    const auto dirs = inside_test_directions(n);
    ASSERT_EQ(dirs.size(), size_t(n));
    for (const Vec3& d : dirs) {
      EXPECT_NEAR(d.norm(), 1.0f, 1e-6f);
      EXPECT_GT(d.cwiseAbs().minCoeff(), 0.06f) << d.transpose();  // off the coordinate planes
    }
  }
  // 7 lines: no two within 40 degrees of each other (as lines: d ~ -d).
  const auto dirs = inside_test_directions(7);
  for (size_t i = 0; i < dirs.size(); ++i)
    for (size_t j = i + 1; j < dirs.size(); ++j)
      EXPECT_LT(std::abs(dirs[i].dot(dirs[j])), std::cos(40.0 * 3.14159265 / 180)) << i << " " << j;
}

TEST(InsideTest, RejectsBadSetup) {
  const Mesh a = shapes::uv_sphere(Vec3::Zero(), 1.0f, 8, 8), b = a;
  const TriangleBvh bvh(a);
  EXPECT_THROW((void)InsideTest(b, bvh), std::invalid_argument);
  EXPECT_THROW((void)InsideTest(a, bvh, InsideTestOptions{0}), std::invalid_argument);
  EXPECT_THROW((void)InsideTest(a, bvh, InsideTestOptions{65}), std::invalid_argument);
  const Mesh empty;
  const TriangleBvh none(empty);
  EXPECT_FALSE(InsideTest(empty, none).inside(Vec3::Zero()));
  EXPECT_FALSE(InsideTest(a, bvh).inside(Vec3(std::numeric_limits<float>::quiet_NaN(), 0, 0)));
}

}  // namespace
}  // namespace bodyskel
