#include "algo/joints.h"

#include "algo/inside_test.h"
#include "core/error.h"

#include <algorithm>
#include <cmath>

namespace bodyskel {

namespace {

constexpr int kLeft = 0, kRight = 1;

// A part's chain of nodes with arc length from its end point, sampled by arc length.
struct Chain {
  const PartSkeleton* part = nullptr;
  std::vector<float> arc;  // cumulative, arc[0] = 0 at the node nearest the end point

  explicit Chain(const PartSkeleton& p) : part(&p), arc(p.nodes.size(), 0.0f) {
    for (size_t i = 1; i < arc.size(); ++i) arc[i] = arc[i - 1] + (p.nodes[i].position - p.nodes[i - 1].position).norm();
  }
  float length() const { return arc.back(); }
  size_t size() const { return arc.size(); }
  const Vec3& node(size_t i) const { return part->nodes[i].position; }
  Vec3 at(float s) const {
    s = std::clamp(s, 0.0f, length());
    size_t i = static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    if (i == 0) return node(0);
    if (i >= arc.size()) return node(arc.size() - 1);
    const float span = arc[i] - arc[i - 1];
    const float t = span > 0 ? (s - arc[i - 1]) / span : 0.0f;
    return node(i - 1) + t * (node(i) - node(i - 1));
  }
  size_t index_at(float s) const {
    size_t best = 0;
    for (size_t i = 1; i < arc.size(); ++i)
      if (std::abs(arc[i] - s) < std::abs(arc[best] - s)) best = i;
    return best;
  }
};

// Perimeter of each node, median-filtered over 3 so one ragged isoline is no minimum.
std::vector<float> smoothed_perimeter(const PartSkeleton& p) {
  const size_t n = p.nodes.size();
  std::vector<float> out(n);
  for (size_t i = 0; i < n; ++i) {
    float a = p.nodes[i > 0 ? i - 1 : i].perimeter, b = p.nodes[i].perimeter, c = p.nodes[i + 1 < n ? i + 1 : i].perimeter;
    out[i] = std::max(std::min(a, b), std::min(std::max(a, b), c));
  }
  return out;
}

// The narrowest node whose arc length from the end point lies in [lo, hi] (absolute
// lengths); the window is clamped to the chain.
size_t narrowest(const Chain& chain, float lo, float hi) {
  const std::vector<float> per = smoothed_perimeter(*chain.part);
  size_t best = chain.index_at(0.5f * (lo + hi));
  for (size_t i = 0; i < chain.size(); ++i)
    if (chain.arc[i] >= lo && chain.arc[i] <= hi && per[i] < per[best]) best = i;
  return best;
}

struct LimbJoints {
  Vec3 root, middle, narrow, end;  // shoulder/hip, elbow/knee, wrist/ankle, hand/foot
};

// Narrow joint (wrist, ankle) from the perimeter profile in the window [lo, hi] of
// stature from the tip; the middle joint at `fraction` of root -> narrow (eq. 6).
LimbJoints limb_joints(const Chain& chain, float stature, float lo, float hi, float fraction, float end_fraction) {
  LimbJoints j;
  const size_t w = narrowest(chain, lo * stature, hi * stature);
  const float s_narrow = chain.arc[w], s_root = chain.length();
  j.narrow = chain.node(w);
  j.root = chain.node(chain.size() - 1);
  j.middle = chain.at(s_root - fraction * (s_root - s_narrow));
  j.end = chain.at(end_fraction * s_narrow);
  return j;
}

}  // namespace

JointResult place_joints(const Mesh& mesh, float stature, const Segmentation& seg, const CurveSkeleton& sk,
                         const InsideTest* inside, const JointOptions& opt) {
  JointResult out;
  JointPositions& J = out.joints;
  const Chain torso(sk[Part::Torso]);
  const Chain arms[2] = {Chain(sk[Part::LeftArm]), Chain(sk[Part::RightArm])};
  const Chain legs[2] = {Chain(sk[Part::LeftLeg]), Chain(sk[Part::RightLeg])};

  for (int side : {kLeft, kRight}) {
    // Hand ~0.108 H, so the wrist lies 0.06-0.16 H from the finger tips; foot ~0.15 H long
    // and the ankle sits above its back, 0.08-0.22 H from the toe along the chain.
    const LimbJoints arm = limb_joints(arms[side], stature, 0.06f, 0.16f, opt.elbow_fraction, 0.5f);
    const LimbJoints leg = limb_joints(legs[side], stature, 0.08f, 0.22f, opt.knee_fraction, 0.35f);
    const bool left = side == kLeft;
    J[left ? Joint::LeftShoulder : Joint::RightShoulder] = arm.root;
    J[left ? Joint::LeftElbow : Joint::RightElbow] = arm.middle;
    J[left ? Joint::LeftWrist : Joint::RightWrist] = arm.narrow;
    J[left ? Joint::LeftHand : Joint::RightHand] = arm.end;
    J[left ? Joint::LeftHip : Joint::RightHip] = leg.root;
    J[left ? Joint::LeftKnee : Joint::RightKnee] = leg.middle;
    J[left ? Joint::LeftAnkle : Joint::RightAnkle] = leg.narrow;
    J[left ? Joint::LeftFoot : Joint::RightFoot] = leg.end;
  }
  // Torso: head top is its end point; the neck the narrowest isoline 0.08-0.22 H below
  // it; the pelvis between the hips; the chest at the shoulders' height.
  J[Joint::HeadTop] = mesh.positions[sk[Part::Torso].source];
  const size_t neck = narrowest(torso, 0.08f * stature, 0.22f * stature);
  J[Joint::Neck] = torso.node(neck);
  J[Joint::Head] = J[Joint::Neck] + opt.head_fraction * (J[Joint::HeadTop] - J[Joint::Neck]);
  J[Joint::Pelvis] = 0.5f * (J[Joint::LeftHip] + J[Joint::RightHip]);
  const float shoulder_z = 0.5f * (J[Joint::LeftShoulder].z() + J[Joint::RightShoulder].z());
  size_t chest = 0;
  for (size_t i = 0; i < torso.size(); ++i)
    if (std::abs(torso.node(i).z() - shoulder_z) < std::abs(torso.node(chest).z() - shoulder_z)) chest = i;
  J[Joint::Chest] = torso.node(chest);
  (void)seg;
  (void)inside;
  return out;
}

}  // namespace bodyskel
