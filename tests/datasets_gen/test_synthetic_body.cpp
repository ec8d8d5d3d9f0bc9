#include "datasets_gen/synthetic_body.h"

#include "core/error.h"
#include "mesh_checks.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <queue>

namespace bodyskel {
namespace {

SyntheticBody make(uint64_t seed, uint32_t tris, std::optional<Pose> pose = std::nullopt, bool cartoon = false,
                   Artefacts artefacts = {}) {
  RandomBodyOptions o;
  o.pose = pose;
  o.cartoon = cartoon;
  GenOptions g;
  g.target_triangles = tris;
  g.artefacts = artefacts;
  g.seed = seed;
  return generate_body(random_body_params(seed, o), g);
}

float stature(const SyntheticBody& b) { return b.params["body"]["stature"].get<float>(); }

TEST(SyntheticBody, CleanBodiesAreClosedOutwardGenusZeroManifolds) {
  for (Pose pose : {Pose::T, Pose::A, Pose::Down})
    for (uint64_t seed : {1, 2, 3}) {
      SyntheticBody b = make(seed * 11 + int(pose), 30000, pose, seed == 3);
      auto r = test::topology(b.mesh);
      EXPECT_TRUE(r.closed_manifold()) << "seed " << seed << " boundary " << r.boundary_edges << " nonmanifold "
                                       << r.nonmanifold_edges << " misoriented " << r.misoriented_edges;
      EXPECT_EQ(r.components, 1u);
      EXPECT_EQ(r.euler, 2) << "handles in seed " << seed << " pose " << pose_name(pose);
      EXPECT_GT(r.signed_volume, 0.0);
      ASSERT_EQ(b.vertex_part.size(), b.mesh.vertex_count());
      EXPECT_TRUE(std::all_of(b.vertex_part.begin(), b.vertex_part.end(), [](uint8_t p) { return p < kPartCount; }));
    }
}

TEST(SyntheticBody, TriangleCountWithinTenPercentOfTheTarget) {
  for (uint32_t target : {1000u, 3000u, 10000u, 100000u})
    for (uint64_t seed : {4, 5, 6}) {
      SyntheticBody b = make(seed, target, std::nullopt, seed == 6);
      EXPECT_NEAR(double(b.mesh.triangle_count()) / target, 1.0, 0.1) << "target " << target << " seed " << seed;
    }
  SyntheticBody big = make(7, 1000000);
  EXPECT_NEAR(double(big.mesh.triangle_count()) / 1e6, 1.0, 0.1);
  EXPECT_TRUE(test::topology(big.mesh).closed_manifold());
}

TEST(SyntheticBody, EveryGroundTruthJointLiesInsideTheSurface) {
  for (uint64_t seed = 20; seed < 26; ++seed) {
    SyntheticBody b = make(seed, 100000, std::nullopt, seed % 2 == 0);
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_GT(test::winding_number(b.mesh, b.joints.position[j]), 0.5) << joint_name(Joint(j)) << " seed " << seed;
  }
}

TEST(SyntheticBody, SameSeedSameBytes) {
  for (Artefacts a : {Artefacts{}, Artefacts::all()}) {
    SyntheticBody x = make(31, 20000, std::nullopt, false, a), y = make(31, 20000, std::nullopt, false, a);
    ASSERT_EQ(x.mesh.vertex_count(), y.mesh.vertex_count());
    ASSERT_EQ(x.mesh.triangle_count(), y.mesh.triangle_count());
    EXPECT_TRUE(std::equal(x.mesh.positions.begin(), x.mesh.positions.end(), y.mesh.positions.begin()));
    EXPECT_TRUE(std::equal(x.mesh.triangles.begin(), x.mesh.triangles.end(), y.mesh.triangles.begin()));
    EXPECT_EQ(x.vertex_part, y.vertex_part);
    EXPECT_EQ(x.params, y.params);
    EXPECT_NE(make(32, 20000, std::nullopt, false, a).params, x.params);
  }
}

TEST(SyntheticBody, OutputFrameMovesMeshAndJointsAlike) {
  const BodyParams p = random_body_params(41);
  GenOptions g;
  g.target_triangles = 20000;
  const SyntheticBody model = generate_body(p, g);  // +y up, yaw 0, metres: the model frame
  g.frame.up = SignedAxis{Axis::Z, 1};
  g.frame.yaw = 137.0f;
  g.frame.units = Units::Mm;
  g.frame.offset = Vec3(120.0f, -40.0f, 3.0f);
  const SyntheticBody out = generate_body(p, g);
  const FrameTransform t = frame_transform(g.frame);
  ASSERT_EQ(out.mesh.vertex_count(), model.mesh.vertex_count());
  for (uint32_t v = 0; v < out.mesh.vertex_count(); v += 97)
    EXPECT_LT((out.mesh.positions[v] - t.point(model.mesh.positions[v])).norm(), 1e-3f);
  for (int j = 0; j < kJointCount; ++j) EXPECT_LT((out.joints.position[j] - t.point(model.joints.position[j])).norm(), 1e-3f);
  EXPECT_EQ(out.up, (SignedAxis{Axis::Z, 1}));
  EXPECT_EQ(out.units, "millimetre");
  EXPECT_NEAR(out.forward.dot(out.up.vector()), 0.0f, 1e-6f);
  EXPECT_LT((out.anatomical_left - out.up.vector().cross(out.forward)).norm(), 1e-5f);  // right-handed, not mirrored
  EXPECT_NEAR(out.forward.x(), std::sin(137.0f * 3.14159265f / 180.0f), 1e-5f);
  // Left joints are on the anatomical left, toes point forward.
  EXPECT_GT((out.joints[Joint::LeftHand] - out.joints[Joint::RightHand]).dot(out.anatomical_left), 0.0f);
  EXPECT_GT((out.joints[Joint::LeftFoot] - out.joints[Joint::LeftAnkle]).dot(out.forward), 0.0f);
  EXPECT_EQ(out.mesh.meta.declared_up, out.up);
  EXPECT_DOUBLE_EQ(*out.mesh.meta.unit_meters, 0.001);
  g.frame.up = SignedAxis{Axis::Y, -1};
  EXPECT_THROW(generate_body(p, g), InputError);
}

// What the slicer needs: two legs below the crotch, arms apart from the torso below the
// armpits, hands below the crotch when hanging.
TEST(SyntheticBody, HorizontalSlicesSeeLegsArmsAndHandsApart) {
  for (uint64_t seed = 50; seed < 56; ++seed)
    for (Pose pose : {Pose::A, Pose::Down, Pose::T}) {
      RandomBodyOptions o;
      o.pose = pose;
      BodyParams p = random_body_params(seed, o);
      if (seed == 50) p.leg_spread = 0.0f;  // legs nearly together
      GenOptions g;
      g.target_triangles = 60000;
      SyntheticBody b = generate_body(p, g);
      const float H = stature(b), crotch = b.params["model"]["crotch_height_m"].get<float>();
      const Vec3 up = Vec3::UnitY();
      EXPECT_EQ(test::slice_loops(b.mesh, up, crotch - 0.02f * H), pose == Pose::Down ? 4u : 2u)
          << "below the crotch, seed " << seed << " pose " << pose_name(pose);
      const float below_armpit = b.joints[Joint::LeftShoulder].y() - 0.15f * H;
      if (pose != Pose::T && below_armpit > crotch + 0.05f * H) {
        EXPECT_EQ(test::slice_loops(b.mesh, up, below_armpit), 3u) << "below the armpit, seed " << seed;
      }
      if (pose == Pose::T) {
        EXPECT_EQ(test::slice_loops(b.mesh, up, crotch + 0.1f * H), 1u) << "waist, seed " << seed;
      }
    }
}

// BodyParams::touch: a hand resting on its thigh makes arm and leg flesh meet on the
// surface, which never happens with the arms free; elbows on the waist join the arm's
// section at the elbow to the trunk's. The pad itself names no part. RandomBodyOptions::touch
// changes only that: the same seed draws the same body.
TEST(SyntheticBody, TouchingArmsMeetTheirThighsOrTheWaist) {
  for (uint64_t seed : {50, 51, 52}) {
    RandomBodyOptions o;
    o.pose = Pose::Down;
    const BodyParams free = random_body_params(seed, o);
    o.touch = Touch::HandsOnThighs;
    BodyParams hands = random_body_params(seed, o);
    EXPECT_EQ(hands.touch, Touch::HandsOnThighs);
    hands.touch = Touch::None;
    EXPECT_EQ(to_json(hands), to_json(free));
    GenOptions g;
    g.target_triangles = 30000;
    // Edges between a side's arm and its leg.
    const auto arm_leg_edges = [](const SyntheticBody& b) {
      size_t edges = 0;
      for (const Tri& t : b.mesh.triangles)
        for (int i = 0; i < 3; ++i) {
          const uint8_t p = b.vertex_part[t[i]], q = b.vertex_part[t[(i + 1) % 3]];
          edges += (p == uint8_t(Part::LeftArm) && q == uint8_t(Part::LeftLeg)) ||
                   (p == uint8_t(Part::RightArm) && q == uint8_t(Part::RightLeg));
        }
      return edges;
    };
    const SyntheticBody apart = generate_body(free, g);
    EXPECT_EQ(arm_leg_edges(apart), 0u) << "seed " << seed;
    hands.touch = Touch::HandsOnThighs;
    const SyntheticBody resting = generate_body(hands, g);
    EXPECT_GT(arm_leg_edges(resting), 10u) << "seed " << seed;
    for (uint8_t p : resting.vertex_part) EXPECT_LT(p, kPartCount);
    BodyParams elbows = free;
    elbows.touch = Touch::ElbowsOnWaist;
    const SyntheticBody leaning = generate_body(elbows, g);
    const float elbow = apart.joints[Joint::LeftElbow].y();
    EXPECT_EQ(test::slice_loops(apart.mesh, Vec3::UnitY(), elbow), 3u) << "seed " << seed;
    EXPECT_EQ(test::slice_loops(leaning.mesh, Vec3::UnitY(), elbow), 1u) << "seed " << seed;
  }
}

// BodyParams::knees_together: one section at the knees, where the legs apart have two.
TEST(SyntheticBody, KneesTogetherShareOneSectionAtTheKnees) {
  for (uint64_t seed : {50, 51, 52}) {
    RandomBodyOptions o;
    const BodyParams apart = random_body_params(seed, o);
    o.knees_together = true;
    const BodyParams together = random_body_params(seed, o);
    EXPECT_TRUE(together.knees_together);
    GenOptions g;
    g.target_triangles = 30000;
    const SyntheticBody a = generate_body(apart, g), b = generate_body(together, g);
    const float knee = a.joints[Joint::LeftKnee].y();
    EXPECT_EQ(test::slice_loops(a.mesh, Vec3::UnitY(), knee), 2u) << "seed " << seed;
    EXPECT_EQ(test::slice_loops(b.mesh, Vec3::UnitY(), knee), 1u) << "seed " << seed;
    for (uint8_t p : b.vertex_part) EXPECT_LT(p, kPartCount);
  }
}

// BodyParams::thigh_contact: the thighs share one section from the knees up over that
// fraction of the thigh, and part above it. Counted against the same body with its thighs
// apart (hanging hands may cross the planes too): one loop fewer where they touch.
TEST(SyntheticBody, ThighContactJoinsTheThighsFromTheKneesUp) {
  for (uint64_t seed : {50, 51, 52}) {
    RandomBodyOptions o;
    o.pose = Pose::A;
    const BodyParams apart = random_body_params(seed, o);
    o.thigh_contact = 1.0f;
    const BodyParams pressed = random_body_params(seed, o);
    o.thigh_contact = 0.3f;
    const BodyParams low = random_body_params(seed, o);
    EXPECT_EQ(pressed.thigh_contact, 1.0f);
    GenOptions g;
    g.target_triangles = 30000;
    const SyntheticBody a = generate_body(apart, g), p = generate_body(pressed, g), l = generate_body(low, g);
    // From the knee (0) to the crotch, 0.05 of the stature below the hips (1).
    const float knee = a.joints[Joint::LeftKnee].y(), crotch = a.joints[Joint::LeftHip].y() - 0.05f * stature(a);
    const auto loops = [&](const SyntheticBody& b, float t) {
      return test::slice_loops(b.mesh, Vec3::UnitY(), knee + t * (crotch - knee));
    };
    for (float t : {0.1f, 0.5f, 0.75f}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + " at " + std::to_string(t));
      EXPECT_EQ(loops(p, t) + 1, loops(a, t));
      if (t != 0.5f) {  // 0.3 of the thigh: touching low, apart high
        EXPECT_EQ(loops(l, t) + (t < 0.5f ? 1 : 0), loops(a, t));
      }
    }
    for (uint8_t part : p.vertex_part) EXPECT_LT(part, kPartCount);
  }
}

// BodyParams::hair: the surface 0.08 of the stature below the head joint reaches 0.015 of
// the stature or more farther back than the bald body's (its neck), and is torso.
TEST(SyntheticBody, HairHangsBehindTheNeck) {
  RandomBodyOptions o;
  o.pose = Pose::A;
  GenOptions g;
  g.target_triangles = 30000;
  // The rearmost z (the generator faces +z) of the surface in a band at that height,
  // from the head joint's (the output frame centres each body on its own box).
  const auto rearmost = [](const SyntheticBody& b, bool torso_only) {
    const float H = stature(b), y = b.joints[Joint::Head].y() - 0.08f * H;
    float back = std::numeric_limits<float>::infinity();
    for (uint32_t v = 0; v < b.mesh.vertex_count(); ++v)
      if (std::abs(b.mesh.positions[v].y() - y) < 0.01f * H && (!torso_only || b.vertex_part[v] == uint8_t(Part::Torso)))
        back = std::min(back, b.mesh.positions[v].z());
    return back - b.joints[Joint::Head].z();
  };
  const SyntheticBody bald = generate_body(random_body_params(50, o), g);
  for (Hair hair : {Hair::Ponytail, Hair::Pigtails}) {
    o.hair = hair;
    const SyntheticBody b = generate_body(random_body_params(50, o), g);
    EXPECT_LT(rearmost(b, false), rearmost(bald, false) - 0.015f * stature(b)) << hair_name(hair);
    EXPECT_EQ(rearmost(b, true), rearmost(b, false)) << hair_name(hair);
    EXPECT_EQ(b.params["body"]["hair"], hair_name(hair));
  }
}

// Each part's vertices form one connected region of the surface.
TEST(SyntheticBody, VertexPartsAreConnectedRegions) {
  for (uint64_t seed : {60, 61, 62}) {
    SyntheticBody b = make(seed, 50000);
    Csr adj = vertex_adjacency(b.mesh);
    std::vector<uint8_t> seen(b.mesh.vertex_count(), 0);
    std::array<int, kPartCount> regions{};
    for (uint32_t s = 0; s < b.mesh.vertex_count(); ++s) {
      if (seen[s]) continue;
      ++regions[b.vertex_part[s]];
      std::queue<uint32_t> q;
      q.push(s);
      seen[s] = 1;
      while (!q.empty()) {
        uint32_t v = q.front();
        q.pop();
        for (uint32_t w : adj.row(v))
          if (!seen[w] && b.vertex_part[w] == b.vertex_part[v]) {
            seen[w] = 1;
            q.push(w);
          }
      }
    }
    for (int p = 0; p < kPartCount; ++p) EXPECT_EQ(regions[p], 1) << part_name(Part(p)) << " seed " << seed;
  }
}

TEST(SyntheticBody, RejectsTargetsOutOfRange) {
  GenOptions g;
  g.target_triangles = 10;
  EXPECT_THROW(generate_body(BodyParams{}, g), InputError);
  BodyParams bad;
  bad.girth = 3.0f;
  EXPECT_THROW(generate_body(bad, GenOptions{}), InputError);
}

}  // namespace
}  // namespace bodyskel
