#include "capsule_body.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace bodyskel::testing {

namespace {

struct Capsule {
  Joint a, b;
  float radius;
  Part part;
};

float capsule_distance(const Vec3& p, const Vec3& a, const Vec3& b, float r) {
  const Vec3 ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
  return (p - (a + t * ab)).norm() - r;
}

JointPositions body_joints(bool touch) {
  JointPositions j;
  j[Joint::Pelvis] = {0, 0.95f, 0};
  j[Joint::Chest] = {0, 1.30f, 0};
  j[Joint::Neck] = {0, 1.50f, 0};
  j[Joint::Head] = {0, 1.60f, 0};
  j[Joint::HeadTop] = {0, 1.80f, 0};
  j[Joint::LeftShoulder] = {0.19f, 1.42f, 0};
  j[Joint::LeftElbow] = {touch ? 0.21f : 0.23f, 1.14f, 0};
  j[Joint::LeftWrist] = {touch ? 0.19f : 0.25f, 0.88f, 0.02f};
  j[Joint::LeftHand] = {touch ? 0.18f : 0.255f, 0.78f, 0.03f};
  j[Joint::LeftHip] = {0.09f, 0.90f, 0};
  j[Joint::LeftKnee] = {0.10f, 0.50f, 0.02f};
  j[Joint::LeftAnkle] = {0.10f, 0.09f, 0};
  j[Joint::LeftFoot] = {0.10f, 0.03f, 0.13f};
  for (int i = 0; i < kJointCount; ++i) {
    const Joint l = static_cast<Joint>(i), r = mirror_joint(l);
    if (r != l && i < static_cast<int>(r)) j[r] = j[l].cwiseProduct(Vec3(-1, 1, 1));
  }
  return j;
}

std::vector<Capsule> body_capsules() {
  std::vector<Capsule> c = {
      {Joint::Pelvis, Joint::Chest, 0.13f, Part::Torso},
      {Joint::Chest, Joint::Neck, 0.06f, Part::Torso},
      {Joint::Neck, Joint::Head, 0.05f, Part::Torso},
      {Joint::Head, Joint::HeadTop, 0.09f, Part::Torso},
  };
  for (Part side : {Part::LeftArm, Part::RightArm}) {
    const bool l = side == Part::LeftArm;
    const Joint s = l ? Joint::LeftShoulder : Joint::RightShoulder;
    const Joint e = l ? Joint::LeftElbow : Joint::RightElbow;
    const Joint w = l ? Joint::LeftWrist : Joint::RightWrist;
    const Joint h = l ? Joint::LeftHand : Joint::RightHand;
    c.push_back({Joint::Chest, s, 0.08f, Part::Torso});
    c.push_back({s, e, 0.045f, side});
    c.push_back({e, w, 0.04f, side});
    c.push_back({w, h, 0.035f, side});
  }
  for (Part side : {Part::LeftLeg, Part::RightLeg}) {
    const bool l = side == Part::LeftLeg;
    const Joint hip = l ? Joint::LeftHip : Joint::RightHip;
    const Joint k = l ? Joint::LeftKnee : Joint::RightKnee;
    const Joint a = l ? Joint::LeftAnkle : Joint::RightAnkle;
    const Joint f = l ? Joint::LeftFoot : Joint::RightFoot;
    c.push_back({Joint::Pelvis, hip, 0.09f, Part::Torso});
    c.push_back({hip, k, 0.075f, side});
    c.push_back({k, a, 0.055f, side});
    c.push_back({a, f, 0.04f, side});
  }
  return c;
}

}  // namespace

CapsuleBody make_capsule_body(const CapsuleBodyOptions& options) {
  CapsuleBody body;
  body.joints = body_joints(options.hands_touch_thighs);
  const std::vector<Capsule> capsules = body_capsules();
  const auto field = [&](const Vec3& p, Part* part) {
    float best = std::numeric_limits<float>::infinity();
    for (const Capsule& c : capsules) {
      const float d = capsule_distance(p, body.joints[c.a], body.joints[c.b], c.radius);
      if (d < best) {
        best = d;
        if (part) *part = c.part;
      }
    }
    return best;
  };

  const float h = options.cell;
  const Vec3 lo(-0.40f, -0.08f, -0.20f), hi(0.40f, 1.95f, 0.25f);
  const std::array<int, 3> dims = {static_cast<int>(std::ceil((hi.x() - lo.x()) / h)) + 1,
                                   static_cast<int>(std::ceil((hi.y() - lo.y()) / h)) + 1,
                                   static_cast<int>(std::ceil((hi.z() - lo.z()) / h)) + 1};
  const auto index = [&](int x, int y, int z) { return (static_cast<uint64_t>(z) * dims[1] + y) * dims[0] + x; };
  const auto point = [&](uint64_t i) {
    const int x = static_cast<int>(i % dims[0]), y = static_cast<int>((i / dims[0]) % dims[1]),
              z = static_cast<int>(i / (static_cast<uint64_t>(dims[0]) * dims[1]));
    return Vec3(lo.x() + x * h, lo.y() + y * h, lo.z() + z * h);
  };
  std::vector<float> value(static_cast<size_t>(dims[0]) * dims[1] * dims[2]);
  for (int z = 0; z < dims[2]; ++z)
    for (int y = 0; y < dims[1]; ++y)
      for (int x = 0; x < dims[0]; ++x) value[index(x, y, z)] = field(point(index(x, y, z)), nullptr);

  // One vertex per crossed grid edge (cube edges, face and body diagonals), shared by all
  // tetrahedra around it so the surface is closed.
  std::unordered_map<uint64_t, uint32_t> edge_vertex;
  const auto crossing = [&](uint64_t a, uint64_t b) {
    const uint64_t key = std::min(a, b) * value.size() + std::max(a, b);
    auto [it, fresh] = edge_vertex.try_emplace(key, body.mesh.vertex_count());
    if (fresh) {
      const float t = value[a] / (value[a] - value[b]);
      body.mesh.positions.push_back(point(a) + t * (point(b) - point(a)));
    }
    return it->second;
  };
  const auto emit = [&](uint32_t a, uint32_t b, uint32_t c, const Vec3& outward) {
    const auto& P = body.mesh.positions;
    if ((P[b] - P[a]).cross(P[c] - P[a]).dot(outward) >= 0) body.mesh.triangles.push_back({a, b, c});
    else body.mesh.triangles.push_back({a, c, b});
  };
  // Kuhn triangulation: 6 tetrahedra 0 -> a -> a|b -> 7 per cube (corner bits x=1, y=2,
  // z=4), consistent across cube faces.
  const int perms[6][3] = {{1, 2, 4}, {1, 4, 2}, {2, 1, 4}, {2, 4, 1}, {4, 1, 2}, {4, 2, 1}};
  for (int z = 0; z + 1 < dims[2]; ++z)
    for (int y = 0; y + 1 < dims[1]; ++y)
      for (int x = 0; x + 1 < dims[0]; ++x) {
        uint64_t corner[8];
        int inside = 0;
        for (int c = 0; c < 8; ++c) {
          corner[c] = index(x + (c & 1), y + ((c >> 1) & 1), z + ((c >> 2) & 1));
          inside += value[corner[c]] < 0;
        }
        if (inside == 0 || inside == 8) continue;
        for (const auto& perm : perms) {
          const uint64_t t[4] = {corner[0], corner[perm[0]], corner[perm[0] | perm[1]], corner[7]};
          std::vector<uint64_t> in, out;
          for (uint64_t v : t) (value[v] < 0 ? in : out).push_back(v);
          if (in.empty() || out.empty()) continue;
          Vec3 outward = Vec3::Zero();
          for (uint64_t v : out) outward += point(v) / static_cast<float>(out.size());
          for (uint64_t v : in) outward -= point(v) / static_cast<float>(in.size());
          if (in.size() == 1 || out.size() == 1) {
            const std::vector<uint64_t>& lone = in.size() == 1 ? in : out;
            const std::vector<uint64_t>& rest = in.size() == 1 ? out : in;
            emit(crossing(lone[0], rest[0]), crossing(lone[0], rest[1]), crossing(lone[0], rest[2]), outward);
          } else {
            const uint32_t q[4] = {crossing(in[0], out[0]), crossing(in[0], out[1]),
                                   crossing(in[1], out[1]), crossing(in[1], out[0])};
            emit(q[0], q[1], q[2], outward);
            emit(q[0], q[2], q[3], outward);
          }
        }
      }

  body.part.resize(body.mesh.vertex_count());
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    Part p = Part::Torso;
    field(body.mesh.positions[v], &p);
    body.part[v] = static_cast<uint8_t>(p);
  }
  body.mesh.meta.format = "capsules";
  return body;
}

CapsuleBody z_up_decimetres(const CapsuleBody& body) {
  CapsuleBody out = body;
  const auto map = [](const Vec3& p) { return Vec3(10 * p.x(), -10 * p.z(), 10 * p.y()); };
  for (Vec3& p : out.mesh.positions) p = map(p);
  for (Vec3& p : out.joints.position) p = map(p);
  out.up = SignedAxis{Axis::Z, 1};
  out.forward = -Vec3::UnitY();
  out.unit_meters = 0.1;
  out.unit_name = "decimeter";
  return out;
}

RigInput rig_input(const CapsuleBody& body) {
  RigInput rig;
  rig.mesh = &body.mesh;
  rig.joints = body.joints;
  rig.vertex_part = body.part;
  rig.up = body.up;
  rig.forward = body.forward;
  rig.unit_meters = body.unit_meters;
  rig.unit_name = body.unit_name;
  return rig;
}

}  // namespace bodyskel::testing
