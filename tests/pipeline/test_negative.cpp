// Not a standing humanoid: a specific error from the stage that finds out, and no result.
#include "fixtures.h"

#include "core/error.h"
#include "datasets_gen/synthetic_body.h"
#include "pipeline/extract.h"

#include <gtest/gtest.h>

namespace bodyskel {
namespace {

using test::CapsuleField;

void expect_not_humanoid(const Mesh& mesh, const char* what) {
  try {
    extract_skeleton(mesh, test::tbb_engine());
    ADD_FAILURE() << what << ": extraction succeeded";
  } catch (const NotHumanoidError& e) {
    EXPECT_FALSE(e.stage().empty()) << what;
    EXPECT_NE(std::string(e.what()).find("not a standing humanoid"), std::string::npos) << e.what();
  }
}

TEST(NotHumanoid, Sphere) {
  const CapsuleField sphere({{Vec3::Zero(), Vec3::Zero(), 1.0f}});
  expect_not_humanoid(test::mesh_of(sphere, 0.05f), "sphere");
}

TEST(NotHumanoid, Box) {
  const test::BoxField box(Vec3(0.3f, 0.2f, 0.9f));
  expect_not_humanoid(test::mesh_of(box, 0.03f), "box");
}

TEST(NotHumanoid, LoneArm) {
  // An upper arm and forearm with a hand: one limb, standing on its end.
  const CapsuleField arm({{Vec3(0, 0, 0.05f), Vec3(0, 0, 0.3f), 0.04f},
                          {Vec3(0, 0, 0.3f), Vec3(0.02f, 0, 0.6f), 0.05f},
                          {Vec3(0, 0, -0.05f), Vec3(0, 0, 0.05f), 0.035f}});
  expect_not_humanoid(test::mesh_of(arm, 0.008f), "lone arm");
}

TEST(NotHumanoid, Quadruped) {
  // Body along y, four legs down to the floor, neck and head up front: y forward, z up.
  std::vector<CapsuleField::Capsule> parts = {{Vec3(0, -0.5f, 0.8f), Vec3(0, 0.5f, 0.8f), 0.25f},
                                              {Vec3(0, 0.6f, 0.9f), Vec3(0, 0.85f, 1.3f), 0.1f},
                                              {Vec3(0, 0.9f, 1.4f), Vec3(0, 1.1f, 1.4f), 0.13f}};
  for (float x : {-0.18f, 0.18f})
    for (float y : {-0.45f, 0.45f}) parts.push_back({Vec3(x, y, 0.06f), Vec3(x, y, 0.7f), 0.06f});
  expect_not_humanoid(test::mesh_of(CapsuleField(parts), 0.015f), "quadruped");
}

TEST(NotHumanoid, EmptyMesh) { expect_not_humanoid(Mesh{}, "empty mesh"); }

TEST(NotHumanoid, TwoBodiesSideBySide) {
  // Two people scanned together, one a step behind the other (0.1 of the stature between
  // them): read as one body, they gave joints between the two. The body alone extracts.
  const SyntheticBody body = generate_body(random_body_params(3, RandomBodyOptions{.pose = Pose::A}), GenOptions{});
  const Aabb box = bounds(body.mesh);
  const Vec3 size = box.hi - box.lo;
  const float stature = size.dot(body.up.vector().cwiseAbs()), depth = size.dot(body.forward.cwiseAbs());
  Mesh pair = body.mesh;
  const uint32_t n = pair.vertex_count();
  for (uint32_t v = 0; v < n; ++v) pair.positions.push_back(body.mesh.positions[v] + (depth + 0.1f * stature) * body.forward);
  for (const Tri& t : body.mesh.triangles) pair.triangles.push_back({t[0] + n, t[1] + n, t[2] + n});
  try {
    extract_skeleton(pair, test::tbb_engine());
    ADD_FAILURE() << "two bodies: extraction succeeded";
  } catch (const NotHumanoidError& e) {
    EXPECT_EQ(e.stage(), "pieces") << e.what();
  }
  EXPECT_NO_THROW(extract_skeleton(body.mesh, test::tbb_engine()));
}

}  // namespace
}  // namespace bodyskel
