#include "datasets_gen/body_params.h"

#include "core/error.h"
#include "datasets_gen/body_model.h"
#include "datasets_gen/rng.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <utility>

namespace bodyskel {

std::string_view pose_name(Pose p) {
  switch (p) {
    case Pose::T: return "t";
    case Pose::A: return "a";
    case Pose::Down: return "down";
  }
  return "?";
}

std::optional<Pose> parse_pose(std::string_view text) {
  std::string t(text);
  std::transform(t.begin(), t.end(), t.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (t == "t") return Pose::T;
  if (t == "a") return Pose::A;
  if (t == "down") return Pose::Down;
  return std::nullopt;
}

namespace {

// An enum's names, both ways.
template <typename E, size_t N>
using NameTable = std::array<std::pair<E, std::string_view>, N>;

template <typename E, size_t N>
std::string_view name_in(const NameTable<E, N>& table, E value) {
  for (const auto& [v, name] : table)
    if (v == value) return name;
  return "?";
}

template <typename E, size_t N>
std::optional<E> value_in(const NameTable<E, N>& table, std::string_view text) {
  for (const auto& [v, name] : table)
    if (name == text) return v;
  return std::nullopt;
}

constexpr NameTable<Touch, 3> kTouchNames{{
    {Touch::None, "none"}, {Touch::HandsOnThighs, "hands_on_thighs"}, {Touch::ElbowsOnWaist, "elbows_on_waist"}}};
constexpr NameTable<Hair, 3> kHairNames{{{Hair::None, "none"}, {Hair::Ponytail, "ponytail"}, {Hair::Pigtails, "pigtails"}}};

}  // namespace

std::string_view touch_name(Touch t) { return name_in(kTouchNames, t); }
std::optional<Touch> parse_touch(std::string_view text) { return value_in(kTouchNames, text); }
std::string_view hair_name(Hair h) { return name_in(kHairNames, h); }
std::optional<Hair> parse_hair(std::string_view text) { return value_in(kHairNames, text); }

std::string_view limb_name(Limb l) {
  switch (l) {
    case Limb::None: return "none";
    case Limb::LeftArm: return "left_arm";
    case Limb::RightArm: return "right_arm";
    case Limb::LeftLeg: return "left_leg";
    case Limb::RightLeg: return "right_leg";
  }
  return "?";
}

namespace {

struct Range {
  const char* name;
  float BodyParams::*field;
  float lo, hi;
};

// Accepted ranges: the documented ones, a little wider.
constexpr std::array<Range, 25> kRanges{{
    {"stature", &BodyParams::stature, 0.5f, 2.5f},
    {"head", &BodyParams::head, 0.08f, 0.34f},
    {"neck", &BodyParams::neck, 0.01f, 0.08f},
    {"legs", &BodyParams::legs, 0.25f, 0.6f},
    {"arms", &BodyParams::arms, 0.2f, 0.45f},
    {"forearm", &BodyParams::forearm, 0.35f, 0.55f},
    {"shin", &BodyParams::shin, 0.4f, 0.6f},
    {"hand", &BodyParams::hand, 0.06f, 0.14f},
    {"foot", &BodyParams::foot, 0.08f, 0.2f},
    {"shoulders", &BodyParams::shoulders, 0.12f, 0.3f},
    {"hips", &BodyParams::hips, 0.06f, 0.16f},
    {"girth", &BodyParams::girth, 0.6f, 1.6f},
    {"limb_thickness", &BodyParams::limb_thickness, 0.6f, 1.5f},
    {"belly", &BodyParams::belly, 0.0f, 1.0f},
    {"breasts", &BodyParams::breasts, 0.0f, 1.0f},
    {"arm_angle", &BodyParams::arm_angle, 0.0f, 90.0f},
    {"elbow_bend", &BodyParams::elbow_bend, 0.0f, 45.0f},
    {"knee_bend", &BodyParams::knee_bend, 0.0f, 30.0f},
    {"leg_spread", &BodyParams::leg_spread, 0.0f, 20.0f},
    {"toe_out", &BodyParams::toe_out, -10.0f, 30.0f},
    {"asymmetry_length", &BodyParams::asymmetry_length, 0.9f, 1.15f},
    {"asymmetry_thickness", &BodyParams::asymmetry_thickness, 0.9f, 1.15f},
    {"min_gap", &BodyParams::min_gap, 0.001f, 0.03f},
    {"hair_length", &BodyParams::hair_length, 0.05f, 0.3f},
    {"thigh_contact", &BodyParams::thigh_contact, 0.0f, 1.0f},
}};

}  // namespace

void validate(const BodyParams& p) {
  for (const Range& r : kRanges) {
    float v = p.*r.field;
    if (!(v >= r.lo && v <= r.hi))
      throw InputError("body parameters", std::string(r.name) + " = " + std::to_string(v) + " is outside [" +
                                              std::to_string(r.lo) + ", " + std::to_string(r.hi) + "]");
  }
  if (p.touch != Touch::None && p.pose != Pose::Down)
    throw InputError("body parameters", "touch " + std::string(touch_name(p.touch)) + " needs pose down, not " +
                                            std::string(pose_name(p.pose)),
                     "set pose down or touch none");
}

nlohmann::json to_json(const BodyParams& p) {
  nlohmann::json j;
  for (const Range& r : kRanges) j[r.name] = p.*r.field;
  j["fingers"] = p.fingers;
  j["touch"] = touch_name(p.touch);
  j["knees_together"] = p.knees_together;
  j["hair"] = hair_name(p.hair);
  j["pose"] = pose_name(p.pose);
  j["asymmetric_limb"] = limb_name(p.asymmetric_limb);
  return j;
}

namespace {

enum class Kind { Child, Adult, Cartoon };

BodyParams draw(Rng& r, const RandomBodyOptions& o, Pose pose) {
  BodyParams p;
  const float c = r.unit();
  const Kind kind = o.cartoon && c < 0.25f ? Kind::Cartoon : c > 0.8f ? Kind::Child : Kind::Adult;
  switch (kind) {
    case Kind::Adult:
      p.stature = r.uniform(1.45f, 2.05f);
      p.head = r.uniform(0.12f, 0.14f);
      p.neck = r.uniform(0.035f, 0.05f);
      p.legs = r.uniform(0.47f, 0.52f);
      p.arms = r.uniform(0.31f, 0.35f);
      p.shoulders = r.uniform(0.19f, 0.23f);
      p.hips = r.uniform(0.085f, 0.11f);
      p.girth = r.uniform(0.85f, 1.3f);
      break;
    case Kind::Child: {
      p.stature = r.uniform(0.8f, 1.45f);
      const float age = (p.stature - 0.8f) / 0.65f;  // 0 toddler .. 1 teenager
      p.head = 0.2f + (0.155f - 0.2f) * age + r.uniform(-0.01f, 0.01f);
      p.legs = 0.42f + (0.46f - 0.42f) * age + r.uniform(-0.01f, 0.01f);
      p.neck = r.uniform(0.03f, 0.045f);
      p.arms = r.uniform(0.29f, 0.33f);
      p.shoulders = r.uniform(0.18f, 0.21f);
      p.hips = r.uniform(0.08f, 0.1f);
      p.girth = r.uniform(0.85f, 1.15f);
      break;
    }
    case Kind::Cartoon:
      p.stature = r.uniform(0.8f, 2.0f);
      p.head = r.uniform(0.18f, 1.0f / 3.0f);
      p.legs = r.uniform(0.3f, 0.45f);
      p.neck = r.uniform(0.015f, 0.04f);
      p.arms = r.uniform(0.24f, 0.36f);
      p.shoulders = r.uniform(0.16f, 0.28f);
      p.hips = r.uniform(0.08f, 0.14f);
      p.girth = r.uniform(0.8f, 1.45f);
      break;
  }
  // Leave a torso of at least 0.15 of the stature.
  p.legs = std::min(p.legs, 1.0f - p.head - p.neck - 0.035f - 0.15f);
  p.forearm = r.uniform(0.42f, 0.46f);
  p.shin = r.uniform(0.47f, 0.53f);
  p.hand = kind == Kind::Cartoon ? r.uniform(0.08f, 0.13f) : r.uniform(0.1f, 0.115f);
  p.foot = kind == Kind::Cartoon ? r.uniform(0.1f, 0.18f) : r.uniform(0.14f, 0.16f);
  p.limb_thickness = kind == Kind::Cartoon ? r.uniform(0.8f, 1.35f) : r.uniform(0.85f, 1.15f);

  p.pose = pose;
  p.arm_angle = p.pose == Pose::T ? 90.0f : p.pose == Pose::A ? r.uniform(25.0f, 65.0f) : r.uniform(4.0f, 12.0f);

  const float q = o.trait_probability;
  p.elbow_bend = r.chance(q) ? r.uniform(5.0f, 30.0f) : r.uniform(0.0f, 5.0f);
  p.knee_bend = r.chance(q) ? r.uniform(3.0f, 20.0f) : r.uniform(0.0f, 3.0f);
  p.leg_spread = r.chance(q) ? r.uniform(0.0f, 1.0f) : r.uniform(2.0f, 10.0f);
  p.toe_out = r.uniform(0.0f, 15.0f);
  p.fingers = r.chance(q);
  if (kind != Kind::Child) {
    p.belly = r.chance(q) ? r.uniform(0.2f, 1.0f) : 0.0f;
    p.breasts = r.chance(q) ? r.uniform(0.2f, 1.0f) : 0.0f;
  }
  if (r.chance(q)) {
    p.asymmetric_limb = Limb(1 + r.below(4));
    p.asymmetry_length = r.uniform(1.0f, 1.1f);
    p.asymmetry_thickness = r.uniform(1.0f, 1.1f);
  }
  return p;
}

// Draws that cannot be built, or Down poses whose clearance lifted the hands to less than
// kDownHandDrop below the crotch, are drawn again from the same stream.
bool acceptable(const BodyParams& p, float mesh_cell) {
  try {
    BodyModel m = build_body_model(p, mesh_cell);
    if (p.pose != Pose::Down) return true;
    return std::max(m.fingertips[0].y(), m.fingertips[1].y()) <= m.crotch_height - kDownHandDrop * p.stature;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace

BodyParams random_body_params(uint64_t seed, const RandomBodyOptions& options) {
  Rng r(sub_seed(seed, 0x626f6479));
  // The pose is drawn once, so redraws (Down is the hardest to accept) keep the mix even.
  const Pose pose = options.pose ? *options.pose : std::array<Pose, 3>{Pose::T, Pose::A, Pose::Down}[r.below(3)];
  for (int attempt = 0; attempt < 64; ++attempt) {
    BodyParams p = draw(r, options, pose);
    if (acceptable(p, options.mesh_cell)) {
      if (pose == Pose::Down) p.touch = options.touch;
      p.knees_together = options.knees_together;
      p.thigh_contact = options.thigh_contact;
      p.hair = options.hair;
      return p;
    }
  }
  // Not reached in practice (tests draw thousands); a default adult always builds.
  BodyParams p;
  p.pose = pose;
  p.arm_angle = p.pose == Pose::T ? 90.0f : p.pose == Pose::A ? 45.0f : 8.0f;
  return p;
}

}  // namespace bodyskel
