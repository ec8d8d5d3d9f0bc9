#include "datasets_gen/body_model.h"

#include "core/error.h"

#include <cmath>
#include <numbers>
#include <string>

namespace bodyskel {

namespace {

// Blend groups and the tree over them (see body_model.h).
enum Group : uint8_t { kCore, kHead, kArmL, kArmR, kHandL, kHandR, kLegL, kLegR, kGroupCount };

constexpr float kDeg = std::numbers::pi_v<float> / 180.0f;
// Functions, not globals: usable from other translation units' static initialisers.
Vec3 up_dir() { return Vec3(0, 1, 0); }
Vec3 forward_dir() { return Vec3(0, 0, 1); }

Eigen::Matrix3f frame_of(const Vec3& e0, const Vec3& e1, const Vec3& e2) {
  Eigen::Matrix3f m;
  m.col(0) = e0;
  m.col(1) = e1;
  m.col(2) = e2;
  return m;
}

// Radii and blend sizes as fractions of the stature.
struct Sizes {
  float k_core = 0.04f, k_head = 0.05f /* x head height */, k_arm = 0.012f, k_hand_mitten = 0.006f,
        k_hand_fingers = 0.003f, k_leg = 0.015f, k_neck = 0.025f, k_wrist = 0.008f, k_hip = 0.03f,
        k_shoulder = 0.025f;
};

struct LimbChain {
  std::vector<Primitive> prims;
  Vec3 root, mid, end, tip;   // shoulder/hip, elbow/knee, wrist/ankle, hand/foot joint
  Vec3 fingertip = Vec3::Zero(), sole = Vec3::Zero();
  float sole_y = 0.0f;
  // Axis samples with the local flesh radius across the gap direction.
  std::vector<std::pair<Vec3, float>> axis;
};

// A slab with rounded edges: half sizes along three orthonormal axes, the thin one being
// the rounding radius (hands, feet: no pointed tips that would mesh into loose specks).
Primitive flat_box(Part part, uint8_t group, const Vec3& centre, const Vec3& along, const Vec3& across,
                   const Vec3& thin_axis, float half_along, float half_across, float half_thin) {
  return Primitive::box(part, group, centre, frame_of(along, across, thin_axis),
                        Vec3(std::max(0.0f, half_along - half_thin), std::max(0.0f, half_across - half_thin), 0.0f),
                        half_thin);
}

void sample_capsule_axis(LimbChain& c, const Vec3& a, const Vec3& b, float ra, float rb, float from, float step) {
  float len = (b - a).norm();
  for (float s = from * len; s <= len; s += step) {
    float t = s / len;
    c.axis.push_back({a + t * (b - a), ra + t * (rb - ra)});
  }
}

class Builder {
 public:
  Builder(const BodyParams& p, float cell)
      : P(p), H(p.stature), hh(p.head * p.stature), min_radius(0.9f * cell),
        wanted_gap(std::max(p.min_gap * p.stature, 1.5f * cell)),
        fingers(p.fingers && cell <= 0.45f * 0.0047f * p.stature) {
    y_chin = H - hh;
    y_neck = y_chin - P.neck * H;
    y_sh = y_neck - 0.02f * H;
    y_hip = P.legs * H;
    y_pel = y_hip + 0.035f * H;
    torso = y_neck - y_pel;
    if (torso < 0.12f * H)
      throw InputError("body parameters", "head + neck + legs leave a torso of " +
                                              std::to_string(torso / H) + " of the stature (needs >= 0.12)",
                       "shorten head, neck or legs");
    y_chest = y_neck - 0.36f * torso;
    x_sh = 0.5f * P.shoulders * H;
    x_hip = 0.5f * P.hips * H;
    step = 0.005f * H;
  }

  BodyModel build() {
    BodyModel m;
    add_torso_and_head(m);
    solve_legs(m);
    solve_arms(m);
    if (P.knees_together) add_knee_pad();
    if (P.thigh_contact > 0.0f) add_thigh_pads();
    if (P.hair != Hair::None) add_hair();
    place_on_floor(m);
    return m;
  }

 private:
  float limb_length_factor(Limb l) const { return P.asymmetric_limb == l ? P.asymmetry_length : 1.0f; }
  float limb_radius_factor(Limb l) const {
    return P.girth * P.limb_thickness * (P.asymmetric_limb == l ? P.asymmetry_thickness : 1.0f);
  }

  void add(Primitive p) { shape.primitives.push_back(std::move(p)); }

  void add_torso_and_head(BodyModel& m) {
    const float G = P.girth, gs = std::sqrt(P.girth);
    const Eigen::Matrix3f I = Eigen::Matrix3f::Identity();  // belly, breasts, head
    // Chest, waist, pelvis: rounded boxes flat in depth (a stadium seen from above, a
    // rounded rectangle from the front) with exact distances, so blends and the arm
    // clearance are what they look like.
    auto slab = [&](float y, float z, float half_width, float half_height, float half_depth) {
      add(Primitive::box(Part::Torso, kCore, Vec3(0, y, z), I,
                         Vec3(std::max(0.0f, half_width - half_depth), std::max(0.0f, half_height - half_depth), 0),
                         half_depth));
    };
    slab(y_neck - 0.33f * torso, 0.0f, 0.085f * H * G, 0.3f * torso, 0.056f * H * G);
    const float y_waist = y_pel + 0.4f * torso;
    slab(y_waist, 0.0f, 0.077f * H * G, 0.25f * torso, 0.05f * H * G);
    crotch_y = y_hip - 0.05f * H;
    slab(crotch_y + 0.07f * H, -0.004f * H, std::max(x_hip + 0.045f * H, 0.085f * H) * G, 0.07f * H, 0.06f * H * G);
    // Shoulders and neck.
    add(Primitive::capsule(Part::Torso, kCore, Vec3(-0.72f * x_sh, y_sh - 0.006f * H, -0.012f * H),
                           Vec3(0.72f * x_sh, y_sh - 0.006f * H, -0.012f * H), 0.034f * H * gs, 0.034f * H * gs));
    const Vec3 neck(0, y_neck, -0.012f * H), head(0, y_chin + 0.3f * hh, -0.05f * hh);
    const float r_neck = (0.021f * H + 0.08f * hh) * gs;
    add(Primitive::capsule(Part::Torso, kCore, neck, head, r_neck, 0.9f * r_neck));
    // Optional belly and breasts.
    if (P.belly > 0.0f) {
      float s = (0.6f + 0.6f * P.belly) * G;
      add(Primitive::ellipsoid(Part::Torso, kCore,
                               Vec3(0, y_pel + 0.35f * torso, 0.025f * H * G + 0.02f * H * P.belly), I,
                               Vec3(0.07f * H, 0.09f * H, 0.05f * H) * s));
    }
    if (P.breasts > 0.0f) {
      float s = (0.5f + 0.7f * P.breasts) * H;
      for (float side : {1.0f, -1.0f})
        add(Primitive::ellipsoid(Part::Torso, kCore,
                                 Vec3(side * 0.048f * H * G, y_neck - 0.38f * torso, 0.045f * H * G), I,
                                 Vec3(0.036f, 0.034f, 0.03f) * s));
    }
    // Head: skull, jaw, nose (the nose marks the facing direction).
    add(Primitive::ellipsoid(Part::Torso, kHead, Vec3(0, y_chin + 0.58f * hh, 0.02f * hh), I,
                             Vec3(0.36f, 0.42f, 0.43f) * hh));
    add(Primitive::ellipsoid(Part::Torso, kHead, Vec3(0, y_chin + 0.3f * hh, 0.1f * hh), I,
                             Vec3(0.27f, 0.3f, 0.3f) * hh));
    add(Primitive::ellipsoid(Part::Torso, kHead, Vec3(0, y_chin + 0.45f * hh, 0.42f * hh), I,
                             Vec3(0.05f, 0.09f, 0.07f) * hh));

    m.joints[Joint::Pelvis] = Vec3(0, y_pel, 0);
    m.joints[Joint::Chest] = Vec3(0, y_chest, 0);
    m.joints[Joint::Neck] = neck;
    m.joints[Joint::Head] = head;
    m.joints[Joint::HeadTop] = Vec3(0, y_chin + (1.0f - 0.012f) * hh, 0.02f * hh);
    m.waist_height = y_waist;
    m.crotch = Vec3(0, crotch_y, -0.004f * H);
  }

  LimbChain make_leg(float side, float spread_deg) const {
    const Limb limb = side > 0 ? Limb::LeftLeg : Limb::RightLeg;
    const Part part = side > 0 ? Part::LeftLeg : Part::RightLeg;
    const float thk = limb_radius_factor(limb), ts = std::sqrt(thk);
    const uint8_t group = side > 0 ? kLegL : kLegR;
    const float ankle_h = 0.045f * H;
    const float len = (y_hip - ankle_h) * limb_length_factor(limb);
    const float lt = len * (1.0f - P.shin), ls = len * P.shin;
    const float phi = spread_deg * kDeg, half_bend = 0.5f * P.knee_bend * kDeg;
    const Vec3 down(side * std::sin(phi), -std::cos(phi), 0);
    const Vec3 tdir = std::cos(half_bend) * down + std::sin(half_bend) * forward_dir();
    const Vec3 sdir = std::cos(half_bend) * down - std::sin(half_bend) * forward_dir();
    LimbChain c;
    c.root = Vec3(side * x_hip, y_hip, 0);
    c.mid = c.root + lt * tdir;
    c.end = c.mid + ls * sdir;
    const float rt = thin(0.052f * H * thk), rk = thin(0.031f * H * thk), ra = thin(0.019f * H * thk);
    c.prims.push_back(Primitive::capsule(part, group, c.root, c.mid, rt, rk));
    c.prims.push_back(Primitive::capsule(part, group, c.mid, c.end, rk, ra));
    sample_capsule_axis(c, c.root, c.mid, rt, rk, 0.0f, step);
    sample_capsule_axis(c, c.mid, c.end, rk, ra, 0.0f, step);
    // Calf, behind the upper shin.
    const Vec3 lateral = sdir.cross(forward_dir()).normalized();
    c.prims.push_back(Primitive::ellipsoid(
        part, group, c.mid + 0.3f * ls * sdir - 0.012f * H * thk * forward_dir(),
        frame_of(lateral, sdir, lateral.cross(sdir)), Vec3(thin(0.026f * H * thk), 0.45f * ls, thin(0.027f * H * thk))));
    // Foot pointing forward (turned out by toe_out), flat on its sole, heel behind the ankle.
    const float tau = P.toe_out * kDeg, fl = P.foot * H * limb_length_factor(limb);
    const Vec3 f(side * std::sin(tau), 0, std::cos(tau));
    c.sole_y = c.end.y() - ankle_h;
    const Vec3 ground(c.end.x(), c.sole_y, c.end.z());
    const float half_height = thin(0.019f * H * std::pow(thk, 0.3f));
    c.prims.push_back(flat_box(part, group, ground + 0.25f * fl * f + Vec3(0, half_height, 0), f, f.cross(up_dir()),
                               up_dir(), 0.5f * fl, thin(0.029f * H * ts), half_height));
    c.tip = ground + 0.47f * fl * f + Vec3(0, 0.013f * H, 0);
    c.sole = ground + 0.25f * fl * f;
    return c;
  }

  // The legs are `gap` apart below the crotch's blend zone?
  bool legs_clear(const LimbChain& l, const LimbChain& r, float gap) const {
    const float below = crotch_y - 0.5f * H * sizes.k_hip;
    for (int pass = 0; pass < 2; ++pass) {
      const LimbChain& self = pass ? r : l;
      const LimbChain& other = pass ? l : r;
      BodyShape s;
      s.group_k.assign(kGroupCount, 1.0f);
      s.group_k[kLegL] = s.group_k[kLegR] = sizes.k_leg * H;
      s.primitives = other.prims;
      s.nodes = {{kCore, kHead, 0}, {kArmL, kArmR, 0}, {kHandL, kHandR, 0}, {kLegL, kLegR, 0},
                 {kGroupCount, kGroupCount + 1, 0}, {kGroupCount + 2, kGroupCount + 3, 0},
                 {kGroupCount + 4, kGroupCount + 5, 0}};
      BodyField other_field(std::move(s));
      for (const auto& [p, radius] : self.axis)
        if (p.y() < below && other_field.value(p) - radius < gap) return false;
    }
    return true;
  }

  // The smallest spread (from the asked one, in 0.5 degree steps up to 20) that gives the
  // legs the wanted gap, else the parameters' own min_gap; throws if neither is possible.
  void solve_legs(BodyModel& m) {
    float spread = -1.0f;
    for (float g : {wanted_gap, P.min_gap * H}) {
      for (float s = P.leg_spread; s <= 20.0f && spread < 0.0f; s += 0.5f) {
        legs = {make_leg(1.0f, s), make_leg(-1.0f, s)};
        if (legs_clear(legs[0], legs[1], g)) {
          spread = s;
          m.leg_gap = g;
        }
      }
      if (spread >= 0.0f) break;
    }
    if (spread < 0.0f)
      throw InputError("body parameters", "legs too thick to keep a gap below the crotch with a spread <= 20 deg",
                       "lower girth or limb_thickness, or raise hips");
    m.leg_spread = spread;
    m.fingers = fingers;
    for (int i = 0; i < 2; ++i) {
      for (const Primitive& p : legs[i].prims) add(p);
      Joint hip = i == 0 ? Joint::LeftHip : Joint::RightHip;
      m.joints[hip] = legs[i].root;
      m.joints[Joint(int(hip) + 1)] = legs[i].mid;
      m.joints[Joint(int(hip) + 2)] = legs[i].end;
      m.joints[Joint(int(hip) + 3)] = legs[i].tip;
      m.soles[i] = legs[i].sole;
    }
  }

  void add_hand(LimbChain& c, float side, const Vec3& h, float hl, float thk) const {
    const Part part = side > 0 ? Part::LeftArm : Part::RightArm;
    const uint8_t group = side > 0 ? kHandL : kHandR;
    const float ts = std::sqrt(thk);
    const Vec3 w = (forward_dir() - forward_dir().dot(h) * h).normalized();  // across the palm, thumb side
    const Vec3 n = side * h.cross(w);                               // out of the palm, toward the body
    const Vec3& W = c.end;
    const float half_w = thin(0.022f * H * ts), half_t = thin(0.0085f * H * ts);
    if (!fingers) {
      c.prims.push_back(flat_box(part, group, W + 0.47f * hl * h, h, w, n, 0.52f * hl, half_w, half_t));
      for (float s = 0.0f; s <= hl; s += step) c.axis.push_back({W + s * h, half_t});
    } else {
      c.prims.push_back(flat_box(part, group, W + 0.28f * hl * h, h, w, n, 0.3f * hl, half_w, half_t));
      for (float s = 0.0f; s <= 0.6f * hl; s += step) c.axis.push_back({W + s * h, half_t});
      // Four fingers side by side, overlapping (spacing 1.6 radii): a gap between them, or a
      // web thinner than a couple of grid cells, would alias into handles. The thumb stands
      // apart.
      const float r0 = 0.0047f * H * ts, r1 = 0.0037f * H * ts, spacing = 1.6f * r0;
      const std::array<float, 4> offset{1.5f, 0.5f, -0.5f, -1.5f}, length{0.40f, 0.45f, 0.42f, 0.34f};
      for (int i = 0; i < 4; ++i) {
        Vec3 knuckle = W + 0.55f * hl * h + offset[i] * spacing * w;
        const Vec3& dir = h;
        Vec3 tip = knuckle + length[i] * hl * dir;
        c.prims.push_back(Primitive::capsule(part, group, knuckle - 0.05f * hl * dir, tip, r0, r1));
        sample_capsule_axis(c, knuckle, tip, r0, r1, 0.0f, step);
      }
      Vec3 base = W + 0.1f * hl * h + 0.02f * H * ts * w;
      Vec3 tdir = (0.7f * h + 0.7f * w + 0.2f * n).normalized();
      Vec3 ttip = base + 0.38f * hl * tdir;
      c.prims.push_back(Primitive::capsule(part, group, base, ttip, 0.0065f * H * ts, 0.0045f * H * ts));
      sample_capsule_axis(c, base, ttip, 0.0065f * H * ts, 0.0045f * H * ts, 0.0f, step);
    }
    c.tip = W + 0.45f * hl * h;
    c.fingertip = W + hl * h;
  }

  LimbChain make_arm(float side, float angle_deg) const {
    const Limb limb = side > 0 ? Limb::LeftArm : Limb::RightArm;
    const Part part = side > 0 ? Part::LeftArm : Part::RightArm;
    const uint8_t group = side > 0 ? kArmL : kArmR;
    const float thk = limb_radius_factor(limb), lf = limb_length_factor(limb);
    const float ua = P.arms * H * (1.0f - P.forearm) * lf, fa = P.arms * H * P.forearm * lf;
    const float theta = angle_deg * kDeg, bend = P.elbow_bend * kDeg;
    const Vec3 udir(side * std::sin(theta), -std::cos(theta), 0);
    const Vec3 fdir = std::cos(bend) * udir + std::sin(bend) * forward_dir();
    LimbChain c;
    c.root = Vec3(side * x_sh, y_sh, -0.005f * H);
    c.mid = c.root + ua * udir;
    c.end = c.mid + fa * fdir;
    const float r_sh = thin(0.03f * H * thk), r_el = thin(0.021f * H * thk), r_fa = thin(0.02f * H * thk),
                r_wr = thin(0.0145f * H * thk);
    c.prims.push_back(Primitive::capsule(part, group, c.root, c.mid, r_sh, r_el));
    c.prims.push_back(Primitive::capsule(part, group, c.mid, c.end, r_fa, r_wr));
    sample_capsule_axis(c, c.root, c.mid, r_sh, r_el, 0.4f, step);
    sample_capsule_axis(c, c.mid, c.end, r_fa, r_wr, 0.0f, step);
    add_hand(c, side, fdir, P.hand * H * lf, thk);
    return c;
  }

  // The arm (from 40 % down the upper arm) clears torso and legs by the gap the shoulder
  // blend cannot bridge?
  bool arm_clear(const BodyField& rest, const LimbChain& arm, float gap) const {
    const float clear = gap + 0.5f * sizes.k_shoulder * H;
    for (const auto& [p, radius] : arm.axis)
      if (rest.value(p) - radius < clear) return false;
    return true;
  }

  void solve_arms(BodyModel& m) {
    shape.group_k = std::vector<float>(kGroupCount);
    shape.group_k[kCore] = sizes.k_core * H;
    shape.group_k[kHead] = sizes.k_head * hh;
    shape.group_k[kArmL] = shape.group_k[kArmR] = sizes.k_arm * H;
    shape.group_k[kHandL] = shape.group_k[kHandR] = (fingers ? sizes.k_hand_fingers : sizes.k_hand_mitten) * H;
    shape.group_k[kLegL] = shape.group_k[kLegR] = sizes.k_leg * H;
    const uint16_t g = kGroupCount;
    shape.nodes = {
        {kCore, kHead, sizes.k_neck * H},          // g + 0 torso
        {kArmL, kHandL, sizes.k_wrist * H},        // g + 1 left arm
        {kArmR, kHandR, sizes.k_wrist * H},        // g + 2 right arm
        {kLegL, kLegR, 0.0f},                      // g + 3 legs
        {g, uint16_t(g + 3), sizes.k_hip * H},     // g + 4 torso + legs
        {uint16_t(g + 1), uint16_t(g + 2), 0.0f},  // g + 5 arms
        {uint16_t(g + 4), uint16_t(g + 5), sizes.k_shoulder * H},
    };
    // T: horizontal. A, Down: the smallest angle (from the asked one, in 0.5 degree steps
    // below 90) giving the wanted gap, else the parameters' own min_gap; else throw.
    // (Fingertip and crotch heights compare before the floor shift, which moves both.)
    float angle = -1.0f;
    std::array<LimbChain, 2> arms;
    if (P.pose == Pose::T) {
      angle = 90.0f;
      arms = {make_arm(1.0f, angle), make_arm(-1.0f, angle)};
    } else {
      const BodyField rest(shape);  // no arm primitives yet
      for (float g : {wanted_gap, P.min_gap * H}) {
        // For the wanted gap, A may open by at most 15 degrees and Down must keep the
        // hands kDownHandDrop below the crotch; the parameters' own gap may go as far as
        // needed.
        const bool wanted = g == wanted_gap && g > P.min_gap * H;
        const float limit = wanted && P.pose == Pose::A ? std::min(90.0f, P.arm_angle + 15.0f) : 90.0f;
        for (float a = P.arm_angle; a < limit && angle < 0.0f; a += 0.5f) {
          arms = {make_arm(1.0f, a), make_arm(-1.0f, a)};
          if (wanted && P.pose == Pose::Down &&
              std::max(arms[0].fingertip.y(), arms[1].fingertip.y()) > crotch_y - kDownHandDrop * H)
            break;
          if (arm_clear(rest, arms[0], g) && arm_clear(rest, arms[1], g)) {
            angle = a;
            m.arm_gap = g;
          }
        }
        if (angle >= 0.0f) break;
      }
      if (angle < 0.0f)
        throw InputError("body parameters", "arms cannot clear the torso below 90 deg",
                         "lower girth or raise shoulders");
    }
    m.arm_angle = angle;
    for (int i = 0; i < 2; ++i) {
      for (const Primitive& p : arms[i].prims) add(p);
      Joint sh = i == 0 ? Joint::LeftShoulder : Joint::RightShoulder;
      m.joints[sh] = arms[i].root;
      m.joints[Joint(int(sh) + 1)] = arms[i].mid;
      m.joints[Joint(int(sh) + 2)] = arms[i].end;
      m.joints[Joint(int(sh) + 3)] = arms[i].tip;
      m.fingertips[i] = arms[i].fingertip;
      const float side = i == 0 ? 1.0f : -1.0f;
      m.armpits[i] = arms[i].root + Vec3(-side * 0.015f * H, -0.065f * H, 0);
      if (P.touch != Touch::None) add(touch_pad(arms[i], legs[i], i == 0 ? kHandL : kHandR));
    }
  }

  // BodyParams::hair: from just behind the back of the skull, at the head joint's height,
  // down and a little back, clear of the neck, in the head's blend group.
  void add_hair() {
    const Vec3 head(0, y_chin + 0.3f * hh, -0.05f * hh);  // the head joint
    const float len = P.hair_length * H;
    for (float x : P.hair == Hair::Ponytail ? std::vector<float>{0.0f} : std::vector<float>{-0.25f, 0.25f}) {
      const Vec3 top = head + Vec3(x * hh, 0, -0.06f * H);
      add(Primitive::capsule(Part::Torso, kHead, top, top + Vec3(0, -len, -0.02f * H), 0.022f * H, 0.012f * H));
    }
  }

  // BodyParams::knees_together: from knee to knee, in the legs' blend group.
  void add_knee_pad() {
    Primitive pad = Primitive::capsule(Part::Torso, kLegL, legs[0].mid, legs[1].mid, 0.02f * H, 0.02f * H);
    pad.names_part = false;
    add(pad);
  }

  // BodyParams::thigh_contact: horizontal pads from axis to axis at matching fractions of
  // the two thighs, from the knees up, each 0.7 of the thighs' radii there and at most half
  // the knee's radius apart, in the legs' blend group, which smooths them into one web of
  // flesh.
  void add_thigh_pads() {
    const Primitive& l = legs[0].prims[0];  // the thighs: root (hip) a, knee b
    const Primitive& r = legs[1].prims[0];
    const float reach = P.thigh_contact * (l.a - l.b).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(reach / (0.5f * std::min(l.rb, r.rb)))));
    for (int i = 0; i <= steps; ++i) {
      const float s = P.thigh_contact * static_cast<float>(i) / static_cast<float>(steps);  // 0 at the knee
      Primitive pad = Primitive::capsule(Part::Torso, kLegL, l.b + s * (l.a - l.b), r.b + s * (r.a - r.b),
                                         0.7f * (l.rb + s * (l.ra - l.rb)), 0.7f * (r.rb + s * (r.ra - r.rb)));
      pad.names_part = false;
      add(pad);
    }
  }

  // BodyParams::touch: from the middle of the hand to the thigh's axis at its height, or
  // from the elbow to the trunk's axis.
  Primitive touch_pad(const LimbChain& arm, const LimbChain& leg, uint8_t hand_group) const {
    const float r = 0.015f * H;
    Primitive pad;
    if (P.touch == Touch::HandsOnThighs) {
      const Vec3 hand = 0.5f * (arm.end + arm.tip);
      const float t = std::clamp((hand.y() - leg.root.y()) / (leg.mid.y() - leg.root.y()), 0.0f, 1.0f);
      pad = Primitive::capsule(Part::Torso, hand_group, hand, leg.root + t * (leg.mid - leg.root), r, r);
    } else {
      pad = Primitive::capsule(Part::Torso, kCore, arm.mid, Vec3(0, arm.mid.y(), arm.mid.z()), r, r);
    }
    pad.names_part = false;
    return pad;
  }

  void place_on_floor(BodyModel& m) {
    const Vec3 shift(0, -std::min(legs[0].sole_y, legs[1].sole_y), 0);
    for (Primitive& p : shape.primitives) p.translate(shift);
    for (Vec3& j : m.joints.position) j += shift;
    for (Vec3* v : {&m.crotch, &m.armpits[0], &m.armpits[1], &m.soles[0], &m.soles[1], &m.fingertips[0], &m.fingertips[1]})
      *v += shift;
    m.height = H + shift.y();
    m.crotch_height = m.crotch.y();
    m.waist_height += shift.y();
    m.shape = std::move(shape);
  }

  float thin(float r) const { return std::max(r, min_radius); }

  const BodyParams& P;
  const float H, hh, min_radius, wanted_gap;
  const bool fingers;
  Sizes sizes;
  float y_chin, y_neck, y_sh, y_hip, y_pel, torso, y_chest, x_sh, x_hip, step, crotch_y = 0;
  std::array<LimbChain, 2> legs;
  BodyShape shape;
};

}  // namespace

BodyModel build_body_model(const BodyParams& params, float mesh_cell) {
  validate(params);
  if (!(mesh_cell >= 0.0f) || !std::isfinite(mesh_cell))
    throw InputError("body model", "mesh cell must be >= 0 and finite");
  return Builder(params, mesh_cell).build();
}

}  // namespace bodyskel
