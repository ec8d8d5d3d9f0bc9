#include "export/skin_weights.h"
#include "export/vertex_clustering.h"

#include "capsule_body.h"
#include "core/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace bodyskel {
namespace {

using testing::CapsuleBody;
using testing::make_capsule_body;
using testing::rig_input;

const CapsuleBody& small_body() {
  static const CapsuleBody b = make_capsule_body({.cell = 0.02f});
  return b;
}
const CapsuleBody& touching_body() {
  static const CapsuleBody b = make_capsule_body({.cell = 0.015f, .hands_touch_thighs = true});
  return b;
}

// Full weight vector (per Joint) of vertex v.
std::array<float, kJointCount> dense(const SkinWeights& w, uint32_t v) {
  std::array<float, kJointCount> d{};
  for (int k = 0; k < 4; ++k) d[w.joint[v][k]] += w.weight[v][k];
  return d;
}

void expect_valid(const SkinWeights& w, const CapsuleBody& body) {
  ASSERT_EQ(w.joint.size(), body.mesh.vertex_count());
  ASSERT_EQ(w.weight.size(), body.mesh.vertex_count());
  int bad = 0;
  for (uint32_t v = 0; v < body.mesh.vertex_count() && bad < 5; ++v) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      const float x = w.weight[v][k];
      sum += x;
      if (x < 0 || (k > 0 && x > w.weight[v][k - 1])) ++bad;
      if (x > 0 && !part_allows_joint(body.part[v], static_cast<Joint>(w.joint[v][k]))) {
        ADD_FAILURE() << "vertex " << v << " of " << part_name(static_cast<Part>(body.part[v]))
                      << " weighted to " << joint_name(static_cast<Joint>(w.joint[v][k]));
        ++bad;
      }
      if (x == 0 && w.joint[v][k] != 0) ++bad;
    }
    if (std::abs(sum - 1.0f) > 1e-6f) {
      ADD_FAILURE() << "vertex " << v << " weights sum to " << sum;
      ++bad;
    }
  }
  EXPECT_EQ(bad, 0);
}

TEST(SkinWeightTables, PartsAllowTheirOwnChainOnly) {
  EXPECT_EQ(skeleton_bones().size(), 20u);
  EXPECT_TRUE(is_influence_joint(Joint::Pelvis));
  EXPECT_TRUE(is_influence_joint(Joint::LeftWrist));
  EXPECT_FALSE(is_influence_joint(Joint::LeftHand));
  EXPECT_FALSE(is_influence_joint(Joint::HeadTop));
  const uint8_t arm = static_cast<uint8_t>(Part::LeftArm), leg = static_cast<uint8_t>(Part::RightLeg),
                torso = static_cast<uint8_t>(Part::Torso);
  for (Joint j : {Joint::Chest, Joint::LeftShoulder, Joint::LeftElbow, Joint::LeftWrist})
    EXPECT_TRUE(part_allows_joint(arm, j)) << joint_name(j);
  for (Joint j : {Joint::Pelvis, Joint::LeftHip, Joint::RightElbow, Joint::Neck, Joint::LeftHand})
    EXPECT_FALSE(part_allows_joint(arm, j)) << joint_name(j);
  for (Joint j : {Joint::Pelvis, Joint::RightHip, Joint::RightKnee, Joint::RightAnkle})
    EXPECT_TRUE(part_allows_joint(leg, j)) << joint_name(j);
  for (Joint j : {Joint::Chest, Joint::LeftHip, Joint::RightWrist, Joint::RightFoot})
    EXPECT_FALSE(part_allows_joint(leg, j)) << joint_name(j);
  for (Joint j : {Joint::Pelvis, Joint::Chest, Joint::Neck, Joint::Head, Joint::LeftShoulder, Joint::RightHip})
    EXPECT_TRUE(part_allows_joint(torso, j)) << joint_name(j);
  for (Joint j : {Joint::LeftElbow, Joint::RightKnee}) EXPECT_FALSE(part_allows_joint(torso, j));
  // A limb vertex's nearest bone is one of its own chain's.
  for (const Bone& b : part_bones(arm)) EXPECT_TRUE(part_allows_joint(arm, b.head));
  EXPECT_EQ(part_bones(kNoPart).size(), 20u);
}

TEST(SkinWeights, NormalisedAtMostFourAndRestrictedToTheParts) {
  const CapsuleBody& body = small_body();
  expect_valid(compute_skin_weights(rig_input(body)), body);
  expect_valid(compute_rigid_skin_weights(rig_input(body)), body);
}

TEST(SkinWeights, HandsPressedOnThighsDoNotBleed) {
  const CapsuleBody& body = touching_body();
  // The fixture really merges hand and thigh: some triangle joins an arm and a leg vertex.
  bool joined = false;
  for (const Tri& t : body.mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<Part>(body.part[t[k]]), b = static_cast<Part>(body.part[t[(k + 1) % 3]]);
      joined |= a == Part::LeftArm && b == Part::LeftLeg;
    }
  ASSERT_TRUE(joined);
  const SkinWeights w = compute_skin_weights(rig_input(body));
  expect_valid(w, body);
  // The thigh under the hand follows the hip, the hand follows the wrist.
  const Vec3 hand = body.joints[Joint::LeftHand];
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    if ((body.mesh.positions[v] - hand).norm() > 0.06f) continue;
    const auto d = dense(w, v);
    if (body.part[v] == static_cast<uint8_t>(Part::LeftLeg)) {
      EXPECT_GT(d[static_cast<int>(Joint::LeftHip)], 0.5f);
    } else if (body.part[v] == static_cast<uint8_t>(Part::LeftArm)) {
      EXPECT_GT(d[static_cast<int>(Joint::LeftWrist)], 0.5f);
    }
  }
}

TEST(SkinWeights, AgreesWithRigidBindingAwayFromJointsAndBlendsAtThem) {
  const CapsuleBody& body = small_body();
  const RigInput rig = rig_input(body);
  const SkinWeights heat = compute_skin_weights(rig);
  const SkinWeights rigid = compute_rigid_skin_weights(rig);
  // Mid-forearm: the elbow's bone dominates as in the rigid binding.
  const Vec3 mid = 0.5f * (body.joints[Joint::LeftElbow] + body.joints[Joint::LeftWrist]);
  int mid_count = 0, mid_agree = 0;
  // Around the elbow, heat blends the upper arm (shoulder) and forearm (elbow) smoothly.
  int blended = 0;
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    const Vec3& p = body.mesh.positions[v];
    if ((p - mid).norm() < 0.07f) {
      ++mid_count;
      mid_agree += heat.joint[v][0] == rigid.joint[v][0];
      EXPECT_EQ(rigid.joint[v][0], static_cast<uint8_t>(Joint::LeftElbow));
    }
    if ((p - body.joints[Joint::LeftElbow]).norm() < 0.06f) {
      const auto d = dense(heat, v);
      blended += d[static_cast<int>(Joint::LeftElbow)] > 0.2f && d[static_cast<int>(Joint::LeftShoulder)] > 0.2f;
    }
  }
  ASSERT_GT(mid_count, 10);
  EXPECT_EQ(mid_agree, mid_count);
  EXPECT_GT(blended, 5);
  // Over the whole body, the dominant joint matches the rigid one for most vertices.
  int agree = 0;
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) agree += heat.joint[v][0] == rigid.joint[v][0];
  EXPECT_GT(agree, 0.75 * body.mesh.vertex_count());
}

TEST(SkinWeights, CoarseSolveMatchesTheFullSolve) {
  const CapsuleBody body = make_capsule_body({.cell = 0.01f});
  const RigInput rig = rig_input(body);
  ASSERT_GT(body.mesh.vertex_count(), 20000u);
  SkinWeightOptions full;
  full.max_solve_vertices = body.mesh.vertex_count();
  SkinWeightOptions coarse;
  coarse.max_solve_vertices = 1000;
  coarse.coarse_vertices = 6000;
  const SkinWeights a = compute_skin_weights(rig, full);
  const SkinWeights b = compute_skin_weights(rig, coarse);
  expect_valid(b, body);
  double l1 = 0;
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    const auto da = dense(a, v), db = dense(b, v);
    for (int j = 0; j < kJointCount; ++j) l1 += std::abs(da[j] - db[j]);
  }
  l1 /= body.mesh.vertex_count();
  EXPECT_LT(l1, 0.1) << "mean L1 distance of the weight vectors";
}

TEST(SkinWeights, UnreferencedVertexFollowsItsNearestBone) {
  CapsuleBody body = small_body();
  body.mesh.positions.push_back(body.joints[Joint::RightKnee] + Vec3(0, -0.1f, 0));
  body.part.push_back(kNoPart);
  const SkinWeights w = compute_skin_weights(rig_input(body));
  const uint32_t v = body.mesh.vertex_count() - 1;
  EXPECT_EQ(w.joint[v][0], static_cast<uint8_t>(Joint::RightKnee));
  EXPECT_FLOAT_EQ(w.weight[v][0], 1.0f);
}

TEST(SkinWeights, WithoutPartsEveryBoneCompetes) {
  const CapsuleBody& body = small_body();
  RigInput rig = rig_input(body);
  rig.vertex_part = {};
  const SkinWeights w = compute_skin_weights(rig);
  // Same normalisation; the dominant joint changes only near the part boundaries, where
  // torso vertices may now take a limb bone as their nearest.
  const SkinWeights with_parts = compute_skin_weights(rig_input(body));
  int same = 0;
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    float sum = 0;
    for (float x : w.weight[v]) sum += x;
    EXPECT_NEAR(sum, 1.0f, 1e-6f);
    same += w.joint[v][0] == with_parts.joint[v][0];
  }
  EXPECT_GT(same, 0.85 * body.mesh.vertex_count());
}

TEST(SkinWeights, DegenerateSkeletonStillGivesNormalisedWeights) {
  // All joints at one point (every bone has zero length): no crash, no NaN.
  const CapsuleBody& body = small_body();
  RigInput rig = rig_input(body);
  for (Vec3& p : rig.joints.position) p = Vec3(0, 1, 0);
  const SkinWeights w = compute_skin_weights(rig);
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    float sum = 0;
    for (float x : w.weight[v]) {
      ASSERT_TRUE(std::isfinite(x));
      sum += x;
    }
    ASSERT_NEAR(sum, 1.0f, 1e-6f);
  }
  Mesh empty;
  rig.mesh = &empty;
  rig.vertex_part = {};
  EXPECT_TRUE(compute_skin_weights(rig).joint.empty());
}

TEST(SkinWeights, RejectsMismatchedParts) {
  const CapsuleBody& body = small_body();
  RigInput rig = rig_input(body);
  std::vector<uint8_t> parts(body.part.begin(), body.part.end() - 1);
  rig.vertex_part = parts;
  EXPECT_THROW(compute_skin_weights(rig), Error);
  parts.push_back(7);
  rig.vertex_part = parts;
  EXPECT_THROW(compute_skin_weights(rig), Error);
  rig = rig_input(body);
  rig.forward = Vec3::UnitY();  // parallel to up
  EXPECT_THROW(compute_skin_weights(rig), Error);
}

TEST(VertexClustering, KeepsLabelsApartAndHitsTheTarget) {
  const CapsuleBody body = make_capsule_body({.cell = 0.01f, .hands_touch_thighs = true});
  const ClusteredMesh c = cluster_vertices(body.mesh, body.part, 5000);
  EXPECT_GT(c.mesh.vertex_count(), 5000u / 3);
  EXPECT_LT(c.mesh.vertex_count(), 5000u * 3 / 2);
  ASSERT_EQ(c.cluster_of.size(), body.mesh.vertex_count());
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    const uint32_t k = c.cluster_of[v];
    ASSERT_LT(k, c.mesh.vertex_count());
    EXPECT_EQ(c.label[k], body.part[v]);
    EXPECT_LE((c.mesh.positions[k] - body.mesh.positions[v]).norm(), std::sqrt(3.0f) * c.cell_size * 1.001f);
  }
  std::map<Tri, int> seen;
  for (const Tri& t : c.mesh.triangles) {
    EXPECT_TRUE(t[0] != t[1] && t[1] != t[2] && t[0] != t[2]);
    EXPECT_EQ(++seen[t], 1);
  }
}

}  // namespace
}  // namespace bodyskel
