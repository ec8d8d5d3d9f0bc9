// follow_limb_flesh on a hand-built arm: a tube of radius 0.1 around the bone shoulder
// (0,0,0) -> elbow (1,0,0) -> wrist (2,0,0), plus single probe vertices around its root;
// curve-skeleton nodes on the tube's axis where a test needs them.
#include <gtest/gtest.h>

#include "algo/limb_flesh.h"

#include <cmath>

namespace bodyskel {
namespace {

constexpr uint8_t kTorso = static_cast<uint8_t>(Part::Torso), kArm = static_cast<uint8_t>(Part::LeftArm),
                  kLeg = static_cast<uint8_t>(Part::LeftLeg);

struct Arm {
  Mesh mesh;  // the tube is triangulated (vertex areas weigh the radius); probes are loose points
  std::vector<uint8_t> labels;
  JointPositions joints;
  CurveSkeleton skeleton;  // no nodes unless a test adds them: the capsule stays on the bone
  uint32_t add(const Vec3& p, uint8_t label) {
    mesh.positions.push_back(p);
    labels.push_back(label);
    return mesh.vertex_count() - 1;
  }
};

Arm tube_arm() {
  Arm a;
  for (Vec3& p : a.joints.position) p = Vec3(50, 50, 50);  // other limbs: far, no vertices
  a.joints[Joint::LeftShoulder] = Vec3(0, 0, 0);
  a.joints[Joint::LeftElbow] = Vec3(1, 0, 0);
  a.joints[Joint::LeftWrist] = Vec3(2, 0, 0);
  for (int i = 1; i < 40; ++i)
    for (int k = 0; k < 16; ++k) {
      const float phi = 2 * static_cast<float>(M_PI) * k / 16;
      a.add(Vec3(0.05f * i, 0.1f * std::cos(phi), 0.1f * std::sin(phi)), kArm);
    }
  for (uint32_t i = 0; i + 1 < 39; ++i)
    for (uint32_t k = 0; k < 16; ++k) {
      const uint32_t p = 16 * i + k, q = 16 * i + (k + 1) % 16;
      a.mesh.triangles.push_back({p, q, q + 16});
      a.mesh.triangles.push_back({p, q + 16, p + 16});
    }
  return a;
}

// Arm nodes on the tube's axis at x = 0.025, 0.075, ... (count of them, clear of the
// window's ends), closed rings of radius 0.1 with the given spread.
void add_axis_nodes(Arm& a, int count, float spread) {
  for (int i = 1; i <= count; ++i) {
    SkeletonNode n;
    n.position = Vec3(0.05f * static_cast<float>(i) - 0.025f, 0, 0);
    n.closed = true;
    n.pieces = 1;
    n.radius_mean = 0.1f;
    n.radius_spread = spread;
    a.skeleton.parts[static_cast<int>(Part::LeftArm)].nodes.push_back(n);
  }
}

// Shoulder and elbow 0.06 off the tube's axis (+y), a torso probe 0.11 from the axis on
// the other side: within 1.3 x 0.1 of the axis, 0.17 from the bone. Measured with one
// radius all round (per sector the radius on the probe's side would grow by the offset and
// hide where the capsule's axis is).
struct OffAxisArm {
  Arm arm = tube_arm();
  uint32_t probe = 0;
  LimbFleshOptions options;
  OffAxisArm() {
    arm.joints[Joint::LeftShoulder] = Vec3(0, 0.06f, 0);
    arm.joints[Joint::LeftElbow] = Vec3(1, 0.06f, 0);
    probe = arm.add(Vec3(0.3f, -0.11f, 0), kTorso);
    options.sectors = 1;
  }
  void follow() { follow_limb_flesh(arm.mesh, arm.joints, arm.skeleton, arm.labels, options); }
};

TEST(LimbFlesh, MovesTheBoundaryToTheCapsule) {
  Arm a = tube_arm();
  const uint32_t cap = a.add(Vec3(-0.05f, 0.1f, 0), kTorso);        // over the shoulder joint: arm flesh
  const uint32_t chest = a.add(Vec3(-0.5f, 0, 0), kTorso);          // far from the bone
  const uint32_t trapezius = a.add(Vec3(0.1f, 0, 0.4f), kArm);      // cut to the arm, off the capsule
  const uint32_t forearm = a.add(Vec3(1.5f, 0.3f, 0), kArm);        // nearer the forearm bone
  const uint32_t leg = a.add(Vec3(0.2f, 0.05f, 0), kLeg);           // another part: untouched
  follow_limb_flesh(a.mesh, a.joints, a.skeleton, a.labels);
  EXPECT_EQ(a.labels[cap], kArm);
  EXPECT_EQ(a.labels[chest], kTorso);
  EXPECT_EQ(a.labels[trapezius], kTorso);
  EXPECT_EQ(a.labels[forearm], kArm);
  EXPECT_EQ(a.labels[leg], kLeg);
  for (uint32_t v = 0; v < 39 * 16; ++v) EXPECT_EQ(a.labels[v], kArm) << v;  // the tube itself
}

TEST(LimbFlesh, RadiusFollowsTheLimbAndTheTolerance) {
  // A probe 0.12 from the bone: inside 1.3 x 0.1, outside 1.1 x 0.1 (a straight tube: both
  // passes measure 0.1).
  for (float tolerance : {1.3f, 1.1f}) {
    Arm a = tube_arm();
    const uint32_t probe = a.add(Vec3(0.2f, 0, 0.12f), kTorso);
    LimbFleshOptions opt;
    opt.tolerance = opt.root_tolerance = tolerance;
    follow_limb_flesh(a.mesh, a.joints, a.skeleton, a.labels, opt);
    EXPECT_EQ(a.labels[probe], tolerance > 1.2f ? kArm : kTorso) << tolerance;
  }
}

TEST(LimbFlesh, RadiusIsMeasuredPerSectorAroundTheBone) {
  // The tube flattened to an ellipse, 0.1 across y and 0.15 across z: one radius all round
  // (the median, ~0.125, capsule ~0.16) would take the probe at 0.14 along y and leave the
  // one at 0.175 along z; per sector the capsule is ~0.13 along y and ~0.18 along z.
  Arm a = tube_arm();
  for (uint32_t v = 0; v < 39 * 16; ++v) a.mesh.positions[v].z() *= 1.5f;
  const uint32_t beside = a.add(Vec3(0.3f, 0.14f, 0), kTorso);
  const uint32_t above = a.add(Vec3(0.3f, 0, 0.175f), kTorso);
  follow_limb_flesh(a.mesh, a.joints, a.skeleton, a.labels);
  EXPECT_EQ(a.labels[beside], kTorso);
  EXPECT_EQ(a.labels[above], kArm);
  LimbFleshOptions one;
  one.sectors = 1;
  Arm b = a;
  b.labels[beside] = b.labels[above] = kTorso;
  follow_limb_flesh(b.mesh, b.joints, b.skeleton, b.labels, one);
  EXPECT_EQ(b.labels[beside], kArm);
  EXPECT_EQ(b.labels[above], kTorso);
}

TEST(LimbFlesh, ArmCutBelowTheWholeWindowIsStillMeasured) {
  // The tube cut to the torso up to 0.45 of the bone, past the radius window (0.1-0.4), as
  // the armpit cut of an arm hanging against the flank lies under its shoulder joint. The
  // window's end moves down to 0.45 + 0.15: the arm is measured (0.1) and takes its root
  // back, and a torso probe 0.12 from the bone.
  Arm a = tube_arm();
  for (uint32_t v = 0; v < 39 * 16; ++v)
    if (a.mesh.positions[v].x() < 0.45f) a.labels[v] = kTorso;
  const uint32_t probe = a.add(Vec3(0.2f, 0, 0.12f), kTorso);
  follow_limb_flesh(a.mesh, a.joints, a.skeleton, a.labels);
  EXPECT_EQ(a.labels[probe], kArm);
  for (uint32_t v = 0; v < 39 * 16; ++v) EXPECT_EQ(a.labels[v], kArm) << v;
}

TEST(LimbFlesh, SecondPassMeasuresTheRootTheCutLeftToTheTorso) {
  // The tube's first 0.3 of the bone thickened to 0.125 and cut to the torso, as a plane
  // at the crotch cuts the top of a thigh. The first pass measures the arm's 0.1 below
  // (capsule 0.13) and takes the thick root in; the second measures the window again,
  // where the root now holds most of the area (capsule ~0.156). Probes over the root: one
  // at 0.14, inside the second capsule only, one at 0.17, outside both.
  Arm a = tube_arm();
  for (uint32_t v = 0; v < 39 * 16; ++v) {
    Vec3& p = a.mesh.positions[v];
    if (p.x() < 0.28f) {
      p.y() *= 1.25f, p.z() *= 1.25f;
      a.labels[v] = kTorso;
    }
  }
  const uint32_t inside = a.add(Vec3(0.1f, 0.14f, 0), kTorso);
  const uint32_t outside = a.add(Vec3(0.1f, 0, 0.17f), kTorso);
  Arm one = a;
  follow_limb_flesh(a.mesh, a.joints, a.skeleton, a.labels);
  for (uint32_t v = 0; v < 39 * 16; ++v) EXPECT_EQ(a.labels[v], kArm) << v;
  EXPECT_EQ(a.labels[inside], kArm);
  EXPECT_EQ(a.labels[outside], kTorso);
  LimbFleshOptions first_only;
  first_only.root_tolerance = 0;
  follow_limb_flesh(one.mesh, one.joints, one.skeleton, one.labels, first_only);
  for (uint32_t v = 0; v < 39 * 16; ++v) EXPECT_EQ(one.labels[v], kArm) << v;
  EXPECT_EQ(one.labels[inside], kTorso);
}

TEST(LimbFlesh, CapsuleFollowsTheAxisNodesNotTheJoints) {
  OffAxisArm off;
  Arm& a = off.arm;
  off.follow();
  EXPECT_EQ(a.labels[off.probe], kTorso);  // no nodes: the capsule on the shifted bone
  add_axis_nodes(a, 14, 0.0f);            // to 0.675: the window 0.15 .. 0.7 holds 11
  off.follow();
  EXPECT_EQ(a.labels[off.probe], kArm);
  for (uint32_t v = 0; v < 39 * 16; ++v) EXPECT_EQ(a.labels[v], kArm) << v;
}

TEST(LimbFlesh, RaggedOrTooFewNodesLeaveTheCapsuleOnTheBone) {
  {
    OffAxisArm off;
    add_axis_nodes(off.arm, 14, 0.011f);  // spread above 10 % of the radius
    off.follow();
    EXPECT_EQ(off.arm.labels[off.probe], kTorso);
  }
  {
    OffAxisArm off;
    add_axis_nodes(off.arm, 8, 0.0f);  // to 0.375: five in the window, six needed
    off.follow();
    EXPECT_EQ(off.arm.labels[off.probe], kTorso);
  }
}

TEST(LimbFlesh, RadiusIsWeighedByAreaNotByVertexCount) {
  // A finely meshed bump at distance 0.15 over a small patch of the window, with more
  // vertices than the tube has in its sector: by count the sector's median radius would be
  // 0.15 (capsule 0.195), by area it stays 0.1 (capsule 0.13). A torso probe at 0.17 on
  // the bump's side tells which.
  Arm a = tube_arm();
  constexpr int kBump = 30;
  const uint32_t base = a.mesh.vertex_count();
  for (int i = 0; i <= kBump; ++i)
    for (int k = 0; k <= kBump; ++k)
      a.add(Vec3(0.25f + 0.002f * i, 0.002f * k - 0.03f, 0.15f), kArm);
  for (uint32_t i = 0; i < kBump; ++i)
    for (uint32_t k = 0; k < kBump; ++k) {
      const uint32_t p = base + i * (kBump + 1) + k;
      a.mesh.triangles.push_back({p, p + kBump + 1, p + 1});
      a.mesh.triangles.push_back({p + 1, p + kBump + 1, p + kBump + 2});
    }
  const uint32_t probe = a.add(Vec3(0.3f, 0, 0.17f), kTorso);
  follow_limb_flesh(a.mesh, a.joints, a.skeleton, a.labels);
  EXPECT_EQ(a.labels[probe], kTorso);
}

TEST(LimbFlesh, LimbWithoutVerticesLeavesLabelsAlone) {
  Arm a = tube_arm();
  for (uint8_t& l : a.labels) l = kTorso;  // no arm vertex to measure a radius from
  const std::vector<uint8_t> before = a.labels;
  follow_limb_flesh(a.mesh, a.joints, a.skeleton, a.labels);
  EXPECT_EQ(a.labels, before);
}

}  // namespace
}  // namespace bodyskel
