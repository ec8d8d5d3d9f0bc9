#include "algo/joints.h"

#include "algo/inside_test.h"
#include "algo/mesh_bvh.h"
#include "core/error.h"
#include "core/line_fit.h"
#include "core/segment.h"

#include <algorithm>
#include <cmath>
#include <numbers>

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
    const size_t i = static_cast<size_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin());
    if (i == 0) return node(0);
    if (i >= arc.size()) return node(arc.size() - 1);
    const float span = arc[i] - arc[i - 1];
    const float t = span > 0 ? (s - arc[i - 1]) / span : 0.0f;
    return node(i - 1) + t * (node(i) - node(i - 1));
  }
  // Arc length of the chain point nearest to p (projected onto the chain's segments).
  float arc_of(const Vec3& p) const {
    float best_d = std::numeric_limits<float>::infinity(), best_s = 0;
    for (size_t i = 0; i + 1 < size(); ++i) {
      const SegmentPoint s = nearest_on_segment(p, node(i), node(i + 1));
      if (s.distance < best_d) best_d = s.distance, best_s = arc[i] + s.t * (arc[i + 1] - arc[i]);
    }
    return best_s;
  }
  // The chain point that lies `fraction` of the way from `root` to `end` along that line,
  // the first one from node `from` toward the chain's root. Not the chain point nearest
  // that fraction of the straight line: across a bent elbow or knee the straight line runs
  // inside the bend, where the distance to the chain is nearly even over the whole bend
  // and its nearest point slid by 2 nodes (1.5 % of stature) when the nodes moved by
  // 0.2 %. The nearest point where the chain never passes it.
  Vec3 crossing(const Vec3& root, const Vec3& end, float fraction, size_t from) const {
    const Vec3 chord = end - root;
    const float length2 = chord.squaredNorm();
    if (length2 > 0)
      for (size_t i = from; i + 1 < size(); ++i) {
        const float a = (node(i) - root).dot(chord) / length2, b = (node(i + 1) - root).dot(chord) / length2;
        if (a >= fraction && b < fraction) return node(i) + (a - fraction) / (a - b) * (node(i + 1) - node(i));
      }
    return at(arc_of(root + fraction * chord));
  }
};

// A round ring: its points' distances from their centre vary by less than this fraction
// of their mean (as LimbFleshOptions::max_spread).
constexpr float kRingSpread = 0.1f;

// Nodes within one coordinate window of a chain, for a line fit.
struct NodeWindow {
  float lo = 0, hi = 0;  // range of the coordinate
  int axis = 2;          // which coordinate
  // The run ends at the first isoline that does not close (where the limb's rings break
  // at its root: what follows, crumbs and shells, lies off its axis) and skips rings that
  // are not round.
  bool rings_only = false;
};

struct ChainFit {
  Line line;
  size_t nodes = 0;  // nodes the line was fitted through
};

// Line through the first run of consecutive chain nodes (from the end point) in the
// window: a limb's chain can come back into the window past its root (shoulder-cap
// isolines of a T-pose arm), and those nodes are no part of the limb's axis. nullopt
// when fewer than two qualify.
std::optional<ChainFit> fit_chain(const Chain& chain, const NodeWindow& w) {
  std::vector<Vec3> pts;
  for (size_t i = 0; i < chain.size(); ++i) {
    const SkeletonNode& node = chain.part->nodes[i];
    const bool in = node.position[w.axis] >= w.lo && node.position[w.axis] <= w.hi;
    if (!in || (w.rings_only && !node.closed)) {
      if (!pts.empty()) break;
      continue;
    }
    if (!w.rings_only || node.round(kRingSpread)) pts.push_back(node.position);
  }
  const std::optional<Line> line = fit_line(pts);
  if (!line) return std::nullopt;
  return ChainFit{*line, pts.size()};
}

// fit_chain over all nodes; a line along `axis` through the node nearest the window's
// middle when it fails, or when the fit runs more across `axis` than along it (nodes of
// isolines torn by holes and clothing shells: extrapolated to a coordinate, such a line
// lands far off the body).
Line chain_line(const Chain& chain, float lo, float hi, int axis = 2) {
  if (const std::optional<ChainFit> fit = fit_chain(chain, {lo, hi, axis}); fit && std::abs(fit->line.dir[axis]) >= 0.5f)
    return fit->line;
  const float mid = 0.5f * (lo + hi);
  size_t best = 0;
  for (size_t i = 1; i < chain.size(); ++i)
    if (std::abs(chain.node(i)[axis] - mid) < std::abs(chain.node(best)[axis] - mid)) best = i;
  return Line{chain.node(best), Vec3::Unit(axis)};
}

// Node size, median-filtered over 3 so one ragged isoline is no minimum.
std::vector<float> smoothed_size(const PartSkeleton& p) {
  const size_t n = p.nodes.size();
  std::vector<float> out(n);
  for (size_t i = 0; i < n; ++i) {
    const float a = p.nodes[i > 0 ? i - 1 : i].total_length, b = p.nodes[i].total_length,
                c = p.nodes[i + 1 < n ? i + 1 : i].total_length;
    out[i] = std::max(std::min(a, b), std::min(std::max(a, b), c));
  }
  return out;
}

// The narrowest isoline (paper 3.3.1 (3)) whose arc length from the end point lies in
// [lo, hi], counted only past the last isoline that still falls into several pieces near
// the end point (fingers), so a single finger ring never reads as the wrist. Narrowest
// relative to the widest isoline between it and the end point: the wrist is a neck after
// the palm. The plain minimum found the window's first isoline wherever the isolines grow
// from the finger tips through the window's start (CesiumMan's hands: wrists 6.0-6.4 % of
// stature off, at the palm); where they grow all along (a hand no wider than its
// forearm) the two agree.
size_t narrowest(const Chain& chain, float lo, float hi) {
  const std::vector<float> size = smoothed_size(*chain.part);
  size_t first = 0;
  for (size_t i = 0; i < chain.size() && chain.arc[i] <= hi; ++i)
    if (chain.part->nodes[i].pieces > 1) first = i + 1;
  size_t best = SIZE_MAX;
  float widest = 0, best_ratio = 0;
  for (size_t i = first; i < chain.size() && chain.arc[i] <= hi; ++i) {
    widest = std::max(widest, size[i]);
    const float ratio = widest > 0 ? size[i] / widest : 1.0f;
    if (chain.arc[i] >= lo && (best == SIZE_MAX || ratio < best_ratio)) best = i, best_ratio = ratio;
  }
  if (best == SIZE_MAX) {  // window empty: its middle
    best = 0;
    for (size_t i = 1; i < chain.size(); ++i)
      if (std::abs(chain.arc[i] - 0.5f * (lo + hi)) < std::abs(chain.arc[best] - 0.5f * (lo + hi))) best = i;
  }
  return best;
}

// A shoulder line through fewer ring isolines tilts with one ragged ring.
constexpr size_t kMinShoulderAxisNodes = 4;

struct LimbJoints {
  Vec3 root, middle, narrow, end;  // shoulder/hip, elbow/knee, wrist/ankle, hand/foot
};

// The height of the shoulder joint over an arm cut at the armpit: shoulder_below_top
// under the first surface straight above `at` (the joint placed by the cut rule, whose
// height this replaces), when that lies in the window over the cut (JointOptions); else
// the cut rule's height.
float shoulder_height(const TriangleBvh* bvh, const Vec3& at, float cut, float stature, const JointOptions& opt) {
  const float by_cut = at.z();
  if (!bvh) return by_cut;
  const float reach = opt.shoulder_above_armpit_max + opt.shoulder_below_top;
  const std::optional<TriangleBvh::Hit> top =
      bvh->first_hit(Vec3(at.x(), at.y(), cut), Vec3::UnitZ(), reach * stature);
  if (!top) return by_cut;
  const float above_cut = top->t - opt.shoulder_below_top * stature;
  return above_cut >= opt.shoulder_above_armpit_min * stature ? cut + above_cut : by_cut;
}

LimbJoints arm_joints(const Chain& arm, const Segmentation& seg, int side, float stature, const JointOptions& opt,
                      const TriangleBvh* bvh) {
  LimbJoints j;
  // Hand ~0.108 H long: the wrist lies 0.04-0.18 H from the finger tips.
  const size_t w = narrowest(arm, 0.04f * stature, 0.18f * stature);
  const float wrist_arc = std::max(0.0f, arm.arc[w] - opt.wrist_past_narrowest * stature);
  j.narrow = arm.at(wrist_arc);
  if (seg.arm_method[side] == ArmMethod::Vertical) {
    // The cut at the armpit leaves the humeral head above it: about 0.04 H higher
    // (MakeHuman, Mixamo and Winter's shoulder height 0.818 H vs axilla ~0.78 H). Across,
    // on the arm's axis where it runs near vertical below the cut
    // (JointOptions::shoulder_axis_window), else above the chain's root; under the
    // shoulder's top where the arm hangs along the flank (shoulder_height).
    const float cut = seg.armpit_z[side], by_cut = cut + opt.shoulder_above_armpit * stature;
    const NodeWindow below_cut{cut - opt.shoulder_axis_window * stature, cut - 0.01f * stature, 2, true};
    const std::optional<ChainFit> axis = fit_chain(arm, below_cut);
    const bool on_axis =
        axis && axis->nodes >= kMinShoulderAxisNodes && std::abs(axis->line.dir.z()) >= opt.shoulder_axis_min_vertical;
    const Vec3 root = arm.node(arm.size() - 1);
    const Vec3 first = on_axis ? axis->line.at_height(by_cut) : Vec3(root.x(), root.y(), by_cut);
    const float z = seg.arm_degrees[side] <= opt.shoulder_top_max_degrees
                        ? shoulder_height(bvh, first, cut, stature, opt)
                        : by_cut;
    j.root = on_axis ? axis->line.at_height(z) : Vec3(first.x(), first.y(), z);
  } else {
    // T-pose and raised arms: on the arm's axis (fitted along its outer part, where the
    // isolines are whole rings: 0.04-0.2 of stature along the arm, whose extent across
    // shrinks with the arm's slant) at the shoulder boundary. Fitted over that x range
    // unscaled, a 40-46 degree arm's line took in the forearm and its forward bend, and
    // put the MakeHuman shoulders 3.5-4 % of stature behind their rigs' (2026-12-24).
    const float bx = seg.shoulder_boundary_x[side], out = side == kRight ? 1.0f : -1.0f;
    const float across = std::sin(seg.arm_degrees[side] * std::numbers::pi_v<float> / 180.0f);
    const float a = bx + out * 0.04f * across * stature, b = bx + out * 0.2f * across * stature;
    j.root = chain_line(arm, std::min(a, b), std::max(a, b), 0).at(0, bx + out * opt.shoulder_outside_cut * stature);
  }
  // Elbow where the chain passes elbow_fraction of the way from the shoulder to the
  // narrowest isoline.
  j.middle = arm.crossing(j.root, arm.node(w), opt.elbow_fraction, w);
  j.end = arm.at(0.5f * wrist_arc);
  return j;
}

// `sole`: the leg's lowest point, the floor for its ankle height.
LimbJoints leg_joints(const Chain& leg, const Segmentation& seg, float sole, float stature, const JointOptions& opt) {
  LimbJoints j;
  const float crotch = seg.crotch_z;
  // Hip joint: hip_above_crotch straight above the thigh's axis at the crotch (the femoral
  // head sits at about 0.53 H, the crotch at about 0.48 H); straight up, since following a
  // thigh tilted by bent knees would leave the body.
  const Line thigh = chain_line(leg, crotch - 0.18f * stature, crotch - 0.01f * stature);
  j.root = thigh.at_height(crotch) + Vec3(0, 0, opt.hip_above_crotch * stature);
  // Ankle: on the shank's axis at ankle height (malleoli at about 0.04-0.05 H).
  const Line shank = chain_line(leg, sole + 0.08f * stature, sole + 0.22f * stature);
  j.narrow = shank.at_height(sole + opt.ankle_height * stature);
  // Knee: where the chain, which follows a bent knee, passes knee_fraction of the way.
  j.middle = leg.crossing(j.root, j.narrow, opt.knee_fraction, 0);
  j.end = leg.at(opt.foot_fraction * leg.arc_of(j.narrow));
  return j;
}

// How far from the mirror plane (fraction of stature) a cross-section's centre may lie and
// still be the neck's: a head tilted sideways stays well within it, a shoulder does not.
constexpr float kNeckOffCentre = 0.06f;

// The neck (paper 3.3.1 (3)): the thinnest horizontal cross-section of the torso above
// the armpits and below the head (geodesic isolines from the head top run across a flat
// or hair-covered head instead of down it, so the horizontal slices are the steadier
// profile). Its region's centre at that height.
Vec3 neck_from_slices(const Segmentation& seg, float head_top_z, float stature) {
  const float lo = std::max(seg.armpit_z[kLeft], seg.armpit_z[kRight]) + 0.02f * stature;
  const float hi = head_top_z - 0.06f * stature;
  // On each plane the largest region centred near the mirror plane: the neck, not a piece
  // of a shoulder or a T-pose arm that a hole or a clothing seam cut off there.
  const auto central = [&](size_t i) -> std::optional<size_t> {
    const SlicePlaneStats& p = seg.profile[i];
    for (size_t r = 0; r < p.region_areas.size(); ++r)
      if (std::abs(p.region_centroids[r].x()) <= kNeckOffCentre * stature) return r;
    return std::nullopt;
  };
  size_t best = SIZE_MAX, best_region = 0;
  float best_area = 0;
  for (size_t k = 1; k + 1 < seg.profile.size(); ++k) {
    const float height = seg.profile[k].height;
    const std::optional<size_t> a = central(k - 1), b = central(k), c = central(k + 1);
    if (height < lo || height > hi || !a || !b || !c) continue;
    // Median of three planes, so one ragged slice is no minimum.
    const float x = seg.profile[k - 1].region_areas[*a], y = seg.profile[k].region_areas[*b],
                z = seg.profile[k + 1].region_areas[*c];
    const float m = std::max(std::min(x, y), std::min(std::max(x, y), z));
    if (best == SIZE_MAX || m < best_area) best = k, best_region = *b, best_area = m;
  }
  if (best == SIZE_MAX) throw NotHumanoidError("joints", "no cross-section between the armpits and the head top");
  const SlicePlaneStats& p = seg.profile[best];
  return Vec3(p.region_centroids[best_region].x(), p.region_centroids[best_region].y(), p.height);
}


// A bone is inside when its samples are; its ends are pulled in by 3 % of its length,
// since some joints (head top) sit on the surface by definition.
bool bone_inside(const InsideTest& inside, const Vec3& a, const Vec3& b, int samples) {
  const Vec3 d = b - a;
  return inside.outside_fraction(a + 0.03f * d, b - 0.03f * d, samples) == 0.0f;
}

std::vector<Joint> children(Joint j) {
  std::vector<Joint> out;
  for (int c = 0; c < kJointCount; ++c)
    if (joint_parent(static_cast<Joint>(c)) == j) out.push_back(static_cast<Joint>(c));
  return out;
}

// Paper 3.3.2: joints outside the body move inside first; then, while a bone leaves the
// body, one of its joints moves to nearby nodes of its own chain (nearest first) until this
// bone and the moved joint's other bones are inside. Returns how many joints moved; bones
// still outside are counted in `left`.
int refine_embedding(JointPositions& J, const CurveSkeleton& sk, const InsideTest& inside, const JointOptions& opt,
                     float stature, int& left) {
  const float max_move = opt.max_refine_move * stature;
  int moved = 0;
  left = 0;
  auto bones_ok = [&](Joint j, const Vec3& p) {
    if (auto parent = joint_parent(j); parent && !bone_inside(inside, J[*parent], p, opt.bone_samples)) return false;
    for (Joint c : children(j))
      if (!bone_inside(inside, p, J[c], opt.bone_samples)) return false;
    return true;
  };
  auto candidates_for = [&](Joint j) {
    // Candidates: the nodes of the joint's own part's chain, and points part of the way to
    // the nearest ones (a joint placed off the chain, like a hip lifted above the crotch
    // cut, may need only a short step back toward it).
    std::vector<Vec3> candidates;
    for (const SkeletonNode& n : sk[part_of_joint(j)].nodes) candidates.push_back(n.position);
    auto by_distance = [&](const Vec3& a, const Vec3& b) { return (a - J[j]).squaredNorm() < (b - J[j]).squaredNorm(); };
    std::sort(candidates.begin(), candidates.end(), by_distance);
    const size_t nodes = std::min<size_t>(candidates.size(), 4);
    for (size_t i = 0; i < nodes; ++i)
      for (float t : {0.25f, 0.5f, 0.75f}) candidates.push_back(J[j] + t * (candidates[i] - J[j]));
    std::sort(candidates.begin(), candidates.end(), by_distance);
    return candidates;
  };
  auto try_move = [&](Joint j) {
    int tried = 0;
    for (const Vec3& c : candidates_for(j)) {
      if ((c - J[j]).norm() > max_move || tried++ >= opt.max_refine_steps) break;
      if (bones_ok(j, c)) {
        J[j] = c;
        return true;
      }
    }
    return false;
  };
  // A joint that is itself outside the body (a hip extrapolated past a low-poly pelvis)
  // leaves every bone it has outside, and no move of a neighbour can fix them: first move
  // such joints to the nearest candidate inside, bones aside.
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    if (joint == Joint::HeadTop || inside.inside(J[joint])) continue;
    for (const Vec3& c : candidates_for(joint)) {
      if ((c - J[joint]).norm() > opt.max_outside_move * stature) break;
      if (inside.inside(c)) {
        J[joint] = c;
        ++moved;
        break;
      }
    }
  }
  for (int c = 0; c < kJointCount; ++c) {
    const Joint child = static_cast<Joint>(c);
    const auto parent = joint_parent(child);
    if (!parent || bone_inside(inside, J[*parent], J[child], opt.bone_samples)) continue;
    if ((child != Joint::HeadTop && try_move(child)) || try_move(*parent)) ++moved;
  }
  // A later move can undo an earlier fix: count what is left at the end.
  for (int c = 0; c < kJointCount; ++c)
    if (const auto parent = joint_parent(static_cast<Joint>(c)))
      left += !bone_inside(inside, J[*parent], J[static_cast<Joint>(c)], opt.bone_samples);
  return moved;
}

}  // namespace

JointResult place_joints(const Mesh& mesh, float stature, const Segmentation& seg, const CurveSkeleton& sk,
                         const JointSurface& surface, const JointOptions& opt) {
  const InsideTest* inside = surface.inside;
  JointResult out;
  JointPositions& J = out.joints;
  const Chain torso(sk[Part::Torso]);
  const Chain arms[2] = {Chain(sk[Part::LeftArm]), Chain(sk[Part::RightArm])};
  const Chain legs[2] = {Chain(sk[Part::LeftLeg]), Chain(sk[Part::RightLeg])};

  for (int side : {kLeft, kRight}) {
    const LimbJoints arm = arm_joints(arms[side], seg, side, stature, opt, surface.bvh);
    const LimbJoints leg = leg_joints(legs[side], seg, seg.sole_z[side], stature, opt);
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
  // Torso: head top is its end point; the neck below the thinnest horizontal cross-section
  // between the armpits and the head; the pelvis a little above the middle of the hips;
  // the chest on the torso chain at the armpits' height.
  J[Joint::HeadTop] = mesh.positions[sk[Part::Torso].source];
  J[Joint::Neck] = neck_from_slices(seg, J[Joint::HeadTop].z(), stature) - Vec3(0, 0, opt.neck_below_thinnest * stature);
  J[Joint::Head] = J[Joint::Neck] + opt.head_fraction * (J[Joint::HeadTop] - J[Joint::Neck]);
  J[Joint::Pelvis] = 0.5f * (J[Joint::LeftHip] + J[Joint::RightHip]) + Vec3(0, 0, opt.pelvis_above_hips * stature);
  const float armpit_z = 0.5f * (seg.armpit_z[kLeft] + seg.armpit_z[kRight]);
  size_t chest = 0;
  for (size_t i = 1; i < torso.size(); ++i)
    if (std::abs(torso.node(i).z() - armpit_z) < std::abs(torso.node(chest).z() - armpit_z)) chest = i;
  // At the height itself, on a segment beside that node: the node alone jumps by the
  // nodes' spacing (about 1 % of stature) when the armpit moves by a hair.
  J[Joint::Chest] = torso.node(chest);
  for (size_t i = chest > 0 ? chest - 1 : 0; i <= chest && i + 1 < torso.size(); ++i) {
    const Vec3 &a = torso.node(i), &b = torso.node(i + 1);
    if (a.z() != b.z() && (a.z() - armpit_z) * (b.z() - armpit_z) <= 0) {
      J[Joint::Chest] = a + (armpit_z - a.z()) / (b.z() - a.z()) * (b - a);
      break;
    }
  }
  if (inside) {
    out.refined_joints = refine_embedding(J, sk, *inside, opt, stature, out.bones_outside);
    if (out.bones_outside > 0)
      out.warnings.push_back(std::to_string(out.bones_outside) +
                             " bone(s) still leave the body after the embedding refinement: the mesh may be very "
                             "thin there or not closed; check preview.svg");
  }
  return out;
}

}  // namespace bodyskel
