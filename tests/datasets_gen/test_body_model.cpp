#include "datasets_gen/body_model.h"

#include "core/error.h"
#include "datasets_gen/body_params.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>

namespace bodyskel {
namespace {

TEST(BodyParams, SameSeedSameBodyAndSeedsDiffer) {
  for (uint64_t s = 0; s < 20; ++s) {
    nlohmann::json a = to_json(random_body_params(s)), b = to_json(random_body_params(s));
    EXPECT_EQ(a, b);
    EXPECT_NE(a, to_json(random_body_params(s + 1)));
  }
}

TEST(BodyParams, DrawsSpanChildrenToTallAdultsAndCartoons) {
  float min_h = 10, max_h = 0, max_head_real = 0, max_head_cartoon = 0;
  std::array<int, 3> poses{};
  int asymmetric = 0, fingers = 0;
  for (uint64_t s = 0; s < 300; ++s) {
    BodyParams p = random_body_params(s);
    EXPECT_NO_THROW(validate(p));
    min_h = std::min(min_h, p.stature);
    max_h = std::max(max_h, p.stature);
    max_head_real = std::max(max_head_real, p.head);
    ++poses[int(p.pose)];
    asymmetric += p.asymmetric_limb != Limb::None;
    fingers += p.fingers;
    EXPECT_LE(p.asymmetry_length, 1.1f);
    EXPECT_LE(p.asymmetry_thickness, 1.1f);
    RandomBodyOptions cartoon;
    cartoon.cartoon = true;
    max_head_cartoon = std::max(max_head_cartoon, random_body_params(s, cartoon).head);
  }
  EXPECT_LT(min_h, 1.0f);
  EXPECT_GT(max_h, 1.95f);
  EXPECT_LE(max_head_real, 0.21f);
  EXPECT_GT(max_head_cartoon, 0.3f);
  EXPECT_LE(max_head_cartoon, 1.0f / 3.0f + 1e-6f);
  for (int n : poses) EXPECT_GT(n, 50);
  EXPECT_GT(asymmetric, 40);
  EXPECT_GT(fingers, 40);
}

TEST(BodyParams, FixedPoseAndDownPoseHandsBelowCrotch) {
  for (uint64_t s = 0; s < 40; ++s) {
    RandomBodyOptions o;
    o.pose = Pose::Down;
    o.cartoon = true;
    BodyParams p = random_body_params(s, o);
    ASSERT_EQ(p.pose, Pose::Down);
    BodyModel m = build_body_model(p);
    EXPECT_LE(std::max(m.fingertips[0].y(), m.fingertips[1].y()), m.crotch_height - kDownHandDrop * p.stature) << s;
    RandomBodyOptions t;
    t.pose = Pose::T;
    EXPECT_EQ(random_body_params(s, t).pose, Pose::T);
  }
  // The default adult (random_body_params' last resort) meets the Down promise too.
  BodyParams d;
  d.pose = Pose::Down;
  d.arm_angle = 8.0f;
  BodyModel m = build_body_model(d);
  EXPECT_LE(std::max(m.fingertips[0].y(), m.fingertips[1].y()), m.crotch_height - kDownHandDrop * d.stature);
}

TEST(BodyParams, ValidationNamesTheField) {
  BodyParams p;
  p.head = 0.5f;
  try {
    validate(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("head"), std::string::npos);
  }
  p = {};
  p.head = 0.3f;
  p.legs = 0.55f;  // no torso left
  EXPECT_THROW(build_body_model(p), InputError);
  EXPECT_EQ(parse_pose("Down"), Pose::Down);
  EXPECT_EQ(parse_pose("x"), std::nullopt);
  p = {};
  p.touch = Touch::HandsOnThighs;  // the default pose is A
  try {
    validate(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("touch hands_on_thighs needs pose down"), std::string::npos) << e.what();
  }
  p.pose = Pose::Down;
  EXPECT_NO_THROW(validate(p));
  for (Touch t : {Touch::None, Touch::HandsOnThighs, Touch::ElbowsOnWaist}) EXPECT_EQ(parse_touch(touch_name(t)), t);
  EXPECT_EQ(parse_touch("knees"), std::nullopt);
  nlohmann::json j = to_json(BodyParams{});
  EXPECT_EQ(j["pose"], "a");
  EXPECT_EQ(j["touch"], "none");
  EXPECT_EQ(j["knees_together"], false);
  EXPECT_EQ(j["hair"], "none");
  for (Hair h : {Hair::None, Hair::Ponytail, Hair::Pigtails}) EXPECT_EQ(parse_hair(hair_name(h)), h);
  p = {};
  p.hair_length = 0.5f;
  EXPECT_THROW(validate(p), InputError);
  EXPECT_EQ(j["stature"], 1.75f);
  EXPECT_TRUE(j.contains("asymmetric_limb") && j.contains("fingers") && j.contains("min_gap"));
}

// Joints sit inside the flesh, in their anatomical order, on the right sides.
TEST(BodyModel, JointsInsideTheFleshWhereARiggerPutsThem) {
  for (uint64_t s = 0; s < 60; ++s) {
    RandomBodyOptions o;
    o.cartoon = s % 3 == 0;
    BodyParams p = random_body_params(s, o);
    BodyModel m = build_body_model(p);
    BodyField f(m.shape);
    const JointPositions& j = m.joints;
    for (int k = 0; k < kJointCount; ++k) {
      const float depth = Joint(k) == Joint::HeadTop ? 0.0f : 0.004f * p.stature;
      EXPECT_LT(f.value(j.position[k]), -depth) << joint_name(Joint(k)) << " seed " << s;
    }
    EXPECT_GT(j[Joint::LeftShoulder].x(), 0.0f);
    EXPECT_LT(j[Joint::RightShoulder].x(), 0.0f);
    EXPECT_GT(j[Joint::LeftHip].x(), 0.0f);
    EXPECT_GT(j[Joint::Pelvis].y(), j[Joint::LeftHip].y());
    EXPECT_GT(j[Joint::Chest].y(), j[Joint::Pelvis].y());
    EXPECT_GT(j[Joint::Neck].y(), j[Joint::Chest].y());
    EXPECT_GT(j[Joint::Head].y(), j[Joint::Neck].y());
    EXPECT_GT(j[Joint::HeadTop].y(), j[Joint::Head].y());
    EXPECT_NEAR(j[Joint::HeadTop].y(), m.height, 0.01f * p.stature);
    EXPECT_GT(j[Joint::LeftKnee].y(), j[Joint::LeftAnkle].y());
    EXPECT_GT(j[Joint::LeftFoot].z(), j[Joint::LeftAnkle].z());  // feet point forward
    EXPECT_LT(j[Joint::LeftFoot].y(), m.soles[0].y() + 0.03f * p.stature);
    EXPECT_GE(m.arm_angle, p.pose == Pose::T ? 90.0f : p.arm_angle);
    EXPECT_GE(m.leg_spread, p.leg_spread);
    EXPECT_LT(m.crotch_height, j[Joint::LeftHip].y());
  }
}

TEST(BodyModel, SolesOnTheFloor) {
  BodyParams p;
  p.knee_bend = 15;
  p.leg_spread = 8;
  BodyModel m = build_body_model(p);
  BodyField f(m.shape);
  // Just above the floor under each foot is flesh, just below is not.
  for (const Vec3& s : m.soles) {
    EXPECT_NEAR(s.y(), 0.0f, 1e-5f);
    EXPECT_LT(f.value(s + Vec3(0, 0.005f, 0)), 0.0f);
    EXPECT_GT(f.value(s - Vec3(0, 0.005f, 0)), 0.0f);
  }
  EXPECT_LT(m.height, p.stature);  // bent knees and spread legs lower the head
}

TEST(BodyModel, AsymmetricLimbIsLongerByItsFactor) {
  BodyParams p;
  p.asymmetric_limb = Limb::RightArm;
  p.asymmetry_length = 1.08f;
  BodyModel m = build_body_model(p);
  const float left = (m.joints[Joint::LeftWrist] - m.joints[Joint::LeftShoulder]).norm();
  const float right = (m.joints[Joint::RightWrist] - m.joints[Joint::RightShoulder]).norm();
  EXPECT_NEAR(right / left, 1.08f, 1e-4f);
  p.asymmetric_limb = Limb::LeftLeg;
  m = build_body_model(p);
  EXPECT_NEAR(m.soles[0].y(), 0.0f, 1e-5f);  // the longer leg stands, the other is lifted
  EXPECT_GT(m.soles[1].y(), 0.01f);
}

TEST(BodyModel, AdaptsThinPartsToTheMeshCell) {
  BodyParams p;
  p.fingers = true;
  EXPECT_TRUE(build_body_model(p, 0.002f).fingers);
  EXPECT_FALSE(build_body_model(p, 0.01f).fingers);
  // A coarse cell opens the legs for a wider gap (where it can).
  EXPECT_GT(build_body_model(p, 0.03f).leg_spread, build_body_model(p, 0.0f).leg_spread);
  for (const Primitive& q : build_body_model(p, 0.05f).shape.primitives) {
    if (q.part != Part::Torso && q.kind == Primitive::Kind::Capsule) {
      EXPECT_GE(std::min(q.ra, q.rb), 0.045f - 1e-6f);
    }
  }
  EXPECT_THROW(build_body_model(p, -1.0f), InputError);
}

}  // namespace
}  // namespace bodyskel
