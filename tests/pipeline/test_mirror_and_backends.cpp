// Left and right follow the anatomy, not the file: a mirrored body swaps its left and right
// joints exactly. And the OpenCL and TBB level-set backends give the same result.
#include "fixtures.h"

#include "core/error.h"
#include "datasets_gen/synthetic_body.h"
#include "pipeline/extract.h"

#include <gtest/gtest.h>

namespace bodyskel {
namespace {

// Mirror across the plane x = 0, reversing the winding so the surface stays outward.
Mesh mirrored(const Mesh& m) {
  Mesh out = m;
  for (Vec3& p : out.positions) p.x() = -p.x();
  for (Tri& t : out.triangles) std::swap(t[1], t[2]);
  return out;
}

TEST(Mirror, LeftAndRightJointsSwap) {
  for (const char* name : {"mh_male", "ninja"}) {
    const Mesh mesh = test::load_real(name);
    const ExtractResult a = extract_skeleton(mesh, test::tbb_engine());
    const ExtractResult b = extract_skeleton(mirrored(mesh), test::tbb_engine());
    const float tol = 1e-3f * a.frame.stature;
    for (int j = 0; j < kJointCount; ++j) {
      const Joint joint = static_cast<Joint>(j);
      Vec3 expected = a.joints[mirror_joint(joint)];
      expected.x() = -expected.x();
      EXPECT_LT((b.joints[joint] - expected).norm(), tol) << name << " " << joint_name(joint);
    }
  }
}

// Runs in this executable only after the popen-free tests: touching OpenCL first is fine
// here, nothing in this file forks.
TEST(Backends, OpenClAndTbbGiveTheSameLabelsAndJoints) {
  std::unique_ptr<LevelSetEngine> opencl;
  try {
    opencl = make_opencl_level_sets();
  } catch (const BackendError& e) {
    FAIL() << "no OpenCL platform (scripts/setup.sh installs PoCL): " << e.what();
  }
  for (const char* name : {"mh_male", "q_adventurer", "ninja", "mh_female_skirt"}) {
    const Mesh mesh = test::load_real(name);
    const ExtractResult a = extract_skeleton(mesh, test::tbb_engine());
    const ExtractResult b = extract_skeleton(mesh, *opencl);
    EXPECT_EQ(a.segmentation.vertex_part, b.segmentation.vertex_part) << name;
    const float tol = 1e-4f * a.frame.stature;
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_LT((a.joints.position[j] - b.joints.position[j]).norm(), tol)
          << name << " " << joint_name(static_cast<Joint>(j));
  }
  // A body whose hands rest on its thighs and whose knees touch takes the second sweep,
  // with splits, on both backends alike.
  RandomBodyOptions touching{.pose = Pose::Down, .touch = Touch::HandsOnThighs, .knees_together = true};
  GenOptions gen;
  gen.target_triangles = 30000;
  const SyntheticBody body = generate_body(random_body_params(3, touching), gen);
  const ExtractResult a = extract_skeleton(body.mesh, test::tbb_engine());
  const ExtractResult b = extract_skeleton(body.mesh, *opencl);
  ASSERT_EQ(a.warnings.size(), 2u);  // the arms and the legs touch
  EXPECT_EQ(a.warnings, b.warnings);
  EXPECT_EQ(a.segmentation.vertex_part, b.segmentation.vertex_part);
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_LT((a.joints.position[j] - b.joints.position[j]).norm(), 1e-4f * a.frame.stature)
        << joint_name(static_cast<Joint>(j));
}

}  // namespace
}  // namespace bodyskel
