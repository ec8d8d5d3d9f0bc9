// find_ground_plane on boxes standing on grids: a fused floor is found, with its normal
// towards the body; a body alone, a cube's face, a plane through the middle and a
// separate sheet are not ground.
#include <gtest/gtest.h>

#include "algo/ground_plane.h"
#include "support/mesh_pieces.h"

#include <Eigen/Geometry>

#include <cmath>

namespace bodyskel {
namespace {

using test::add_box;

// The square [-1, 1]^2 at height z, 20 x 20 quads facing +z (-z with `flip`).
uint32_t add_floor(Mesh& m, float z, bool flip = false) {
  return test::add_grid(m, 20, [z](float u, float v) { return Vec3(2 * u - 1, 2 * v - 1, z); }, flip);
}

// A body-sized box standing at the origin on the floor grid, welded to it by a triangle
// at one of its bottom corners (a scan joins the soles to the floor).
Mesh body_on_floor(bool flip) {
  Mesh m;
  add_box(m, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));
  const uint32_t floor = add_floor(m, 0, flip);
  const uint32_t centre = floor + 10 * 21 + 10;  // the grid vertex at (0, 0): the box's corner 0
  m.triangles.push_back({0, centre + 21, centre + 22});
  return m;
}

// body_on_floor with the floor's heights off by up to 5 mm (its vertices follow the box's 8).
Mesh noisy_body_on_floor() {
  Mesh m = body_on_floor(false);
  for (uint32_t v = 8; v < 8 + 21 * 21; ++v) m.positions[v].z() = 0.005f * std::sin(37.0f * static_cast<float>(v));
  return m;
}

TEST(GroundPlane, FloorFusedToTheBodyIsFoundWithItsNormalTowardsIt) {
  for (bool flip : {false, true}) {
    const Mesh m = body_on_floor(flip);
    const std::optional<GroundPlane> g = find_ground_plane(m);
    ASSERT_TRUE(g.has_value()) << flip;
    EXPECT_NEAR(g->normal.z(), 1.0f, 1e-5f);
    EXPECT_NEAR(g->offset, 0.0f, 1e-5f);
    // The floor's 800 triangles, the weld and the box's bottom face (on the floor, as
    // soles are); the rest meets them at the bottom face's rim.
    EXPECT_EQ(g->triangles, 803u);
    for (uint32_t t = 0; t < 12; ++t) EXPECT_EQ(g->on_plane[t], t < 2 ? 1 : 0) << t;  // bottom face first
    EXPECT_NEAR(g->share, (4.0 + 0.12) / (4.0 + 2.76), 1e-3);
    GroundPlaneOptions more;
    more.min_share = 0.7f;
    EXPECT_FALSE(find_ground_plane(m, more).has_value());
  }
}

TEST(GroundPlane, NoneUnderABodyAloneOrOnACubesFace) {
  Mesh body;
  add_box(body, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));
  EXPECT_FALSE(find_ground_plane(body).has_value());  // its largest face holds 26 %, met all round
  Mesh cube;
  add_box(cube, Vec3(0, 0, 0), Vec3(1, 1, 1));  // each face a sixth, the rest on one side
  EXPECT_FALSE(find_ground_plane(cube).has_value());
  EXPECT_FALSE(find_ground_plane(Mesh{}).has_value());
}

TEST(GroundPlane, NoneThroughTheMiddle) {
  Mesh middle = body_on_floor(false);
  add_box(middle, Vec3(0, 0, -1.8f), Vec3(0.4f, 0.3f, -0.01f));  // the same below the sheet
  EXPECT_FALSE(find_ground_plane(middle).has_value());
}

TEST(GroundPlane, FloorOfItsOwnIsFoundWithNothingOfTheBody) {
  // 5 cm under the box: nothing rises from it, and the box's bottom face is off it.
  Mesh apart;
  add_box(apart, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));
  add_floor(apart, -0.05f);
  const std::optional<GroundPlane> g = find_ground_plane(apart);
  ASSERT_TRUE(g.has_value());
  EXPECT_EQ(g->triangles, 800u);
  for (uint32_t t = 0; t < 12; ++t) EXPECT_EQ(g->on_plane[t], 0) << t;
}

TEST(GroundPlane, NoisyFloorIsFound) {
  // The floor's heights off by up to 5 mm (a scanner's noise; the tolerance is ~6.7 mm
  // here), its triangles tilted by up to ~6 degrees: the plane is found level, and the
  // floor triangles that miss it count for no side.
  Mesh m = noisy_body_on_floor();
  const std::optional<GroundPlane> g = find_ground_plane(m);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->normal.z(), 1.0f, 1e-3f);
  EXPECT_GT(g->triangles, 700u);
}

TEST(GroundPlane, TurnedNoisyFloorIsFoundWhole) {
  // The noisy floor turned 35 degrees: averaged normals, cut by their direction cell,
  // leaned the plane by tenths of a degree and a third of the floor was left (measured on
  // a 2.5 m floor); the fitted plane takes it all.
  Mesh m = noisy_body_on_floor();
  const Eigen::Matrix3f turn = Eigen::AngleAxisf(0.61f, Vec3(1, 0.2f, 0.7f).normalized()).toRotationMatrix();
  for (Vec3& p : m.positions) p = turn * p;
  const std::optional<GroundPlane> g = find_ground_plane(m);
  ASSERT_TRUE(g.has_value());
  EXPECT_GT(g->normal.dot(turn * Vec3::UnitZ()), std::cos(0.5f * static_cast<float>(M_PI) / 180));
  uint32_t floor_on = 0;
  for (uint32_t t = 12; t < 12 + 800; ++t) floor_on += g->on_plane[t];
  EXPECT_EQ(floor_on, 800u);
}

TEST(GroundPlane, CoarsePlatformUnderAFineBodyIsSampled) {
  // A body of 3200 small triangles (the four sides of a 0.4 x 0.3 x 1.8 box, 20 x 20 quads
  // each) on a platform box of 12: a sample of 16 strides over ~200 triangles at a time,
  // and the platform's top of two would fall between them; every triangle larger than a
  // stride's worth of area is sampled too.
  Mesh m;
  auto side = [&](const Vec3& corner, const Vec3& along, float width) {
    test::add_grid(m, 20, [&](float u, float v) { return Vec3(corner + u * width * along + v * 1.8f * Vec3::UnitZ()); });
  };
  side(Vec3(0, 0, 0), Vec3::UnitX(), 0.4f);
  side(Vec3(0.4f, 0, 0), Vec3::UnitY(), 0.3f);
  side(Vec3(0.4f, 0.3f, 0), -Vec3::UnitX(), 0.4f);
  side(Vec3(0, 0.3f, 0), -Vec3::UnitY(), 0.3f);
  add_box(m, Vec3(-0.4f, -0.45f, -0.15f), Vec3(0.8f, 0.75f, 0));
  GroundPlaneOptions opt;
  opt.sample = 16;
  const std::optional<GroundPlane> g = find_ground_plane(m, opt);
  ASSERT_TRUE(g.has_value());
  EXPECT_NEAR(g->normal.z(), 1.0f, 1e-4f);
  EXPECT_NEAR(g->offset, 0.0f, 1e-4f);
  EXPECT_NEAR(g->beneath, 0.15f, 1e-4f);
}

}  // namespace
}  // namespace bodyskel
