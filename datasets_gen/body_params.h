// Parameters of a synthetic human body: size, proportions, pose, asymmetry, features.
//
// Lengths are fractions of the stature unless a field says otherwise; the model is built
// in metres (datasets_gen/body_model.h) and only then moved to an output frame
// (datasets_gen/frame.h). Every field has a realistic adult default; random_body_params()
// draws whole bodies from a seed, from small children to tall adults and, on request,
// cartoon proportions (the paper's model d).
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <optional>
#include <string_view>

namespace bodyskel {

// T: arms horizontal. A: arms lowered to arm_angle from hanging. Down: arms hanging at the
// sides, hands below the crotch.
enum class Pose : uint8_t { T, A, Down };
std::string_view pose_name(Pose p);                      // "t", "a", "down"
std::optional<Pose> parse_pose(std::string_view text);   // "t"/"T", "a"/"A", "down"

// Where the arms of a Down pose touch the body below the armpits, as scans of a relaxed
// stance often show: nowhere, the hands resting on the thighs, or the elbows on the waist.
// The contact is a pad of flesh (a capsule 0.015 of the stature in radius) from the middle
// of the hand, or from the elbow, into the thigh or the trunk; it names no part
// (Primitive::names_part).
enum class Touch : uint8_t { None, HandsOnThighs, ElbowsOnWaist };
std::string_view touch_name(Touch t);                     // "none", "hands_on_thighs", "elbows_on_waist"
std::optional<Touch> parse_touch(std::string_view text);  // those names

// Hair hanging from the back of the head, as scans of long hair tied up show: none, one
// ponytail on the mirror plane, or two pigtails a quarter of the head's height to either
// side. Each a tapering capsule (radius 0.022 -> 0.012 of the stature) from just behind
// the skull down, clear of the neck, of the torso's flesh.
enum class Hair : uint8_t { None, Ponytail, Pigtails };
std::string_view hair_name(Hair h);                     // "none", "ponytail", "pigtails"
std::optional<Hair> parse_hair(std::string_view text);  // those names

// The limb an asymmetry applies to.
enum class Limb : uint8_t { None, LeftArm, RightArm, LeftLeg, RightLeg };
std::string_view limb_name(Limb l);  // "none", "left_arm", ...

struct BodyParams {
  // ---- size and proportions ----
  float stature = 1.75f;    // metres, floor to top of head, standing straight with closed legs
                            // (the built body is a little lower when legs spread or knees bend).
                            // 0.8 (small child) .. 2.1 (tall adult).
  float head = 0.13f;       // head height (chin to top) / stature: adult 0.12-0.14, small child
                            // ~0.2, cartoon up to 1/3.
  float neck = 0.045f;      // chin to neck base / stature.
  float legs = 0.50f;       // hip-joint height / stature (straight legs); child ~0.43.
  float arms = 0.33f;       // shoulder-to-wrist length / stature.
  float forearm = 0.44f;    // forearm share of shoulder-to-wrist.
  float shin = 0.50f;       // shin share of hip-to-ankle.
  float hand = 0.108f;      // wrist to fingertip / stature.
  float foot = 0.15f;       // heel to toe / stature.
  float shoulders = 0.21f;  // distance between the shoulder joints / stature.
  float hips = 0.10f;       // distance between the hip joints / stature.
  float girth = 1.0f;       // scales torso width and depth and limb radii: 0.8 slim .. 1.4 heavy.
  float limb_thickness = 1.0f;  // scales limb radii on top of girth: 0.8 .. 1.2.

  // ---- optional features ----
  float belly = 0.0f;       // 0 none .. 1 large (an ellipsoid in front of the abdomen).
  float breasts = 0.0f;     // 0 none .. 1 large.
  bool fingers = false;     // five separate fingers instead of a mitten hand.

  // ---- pose ----
  Pose pose = Pose::A;
  float arm_angle = 45.0f;  // degrees between the arm and hanging straight down, in the
                            // frontal plane, for A and Down (T is always 90). Raised as far as
                            // needed for the arm to clear torso and legs by min_gap below the
                            // armpit; BodyModel::arm_angle is the angle used.
  Touch touch = Touch::None;  // Down only; never drawn (RandomBodyOptions::touch sets it).
  // The knees pressed together (heavier bodies, knock-knees): a pad of flesh from knee to
  // knee (a capsule 0.02 of the stature in radius) that names no part. Any pose; never
  // drawn (RandomBodyOptions::knees_together sets it).
  bool knees_together = false;
  // The inner thighs pressed together from the knees up, over this fraction of the thigh's
  // length (0 apart, 1 up into the crotch): heavier bodies stand so. Pads of flesh from one
  // thigh's axis to the other's, 0.7 of the thigh's radius thick, that name no part. Any
  // pose; never drawn (RandomBodyOptions::thigh_contact sets it).
  float thigh_contact = 0.0f;
  Hair hair = Hair::None;     // never drawn (RandomBodyOptions::hair sets it)
  float hair_length = 0.1f;   // / stature, 0.05 .. 0.3: how far the hair hangs
  float elbow_bend = 0.0f;  // degrees, forearm bent forward; 0 .. 30 is "mild".
  float knee_bend = 0.0f;   // degrees between thigh and shin direction, knee forward; 0 .. 20.
  float leg_spread = 4.0f;  // degrees of each leg from vertical, outward. 0 = legs nearly
                            // together: raised as needed so that a gap of min_gap stays
                            // between the legs below the crotch (BodyModel::leg_spread).
  float toe_out = 6.0f;     // degrees each foot turns out from the facing direction.

  // ---- asymmetry ----
  Limb asymmetric_limb = Limb::None;
  float asymmetry_length = 1.0f;     // that limb's length factor, 1 .. 1.1. A longer leg
                                     // stands on the floor, the other foot is lifted.
  float asymmetry_thickness = 1.0f;  // that limb's radius factor, 1 .. 1.1.

  // ---- clearances ----
  float min_gap = 0.004f;   // / stature: the smallest gap kept between each arm and the body
                            // below the armpit (A, Down) and between the legs below the crotch,
                            // so horizontal slices see separate loops there (7 mm at 1.75 m).
};

// Throws InputError naming the first field out of its range (ranges as documented above,
// a little wider), a touch with a pose other than Down, or proportions that leave no
// torso.
void validate(const BodyParams& p);

// Every field, by name (pose and limb as their names).
nlohmann::json to_json(const BodyParams& p);

struct RandomBodyOptions {
  // A fixed pose, or (nullopt) T, A and Down with equal probability.
  std::optional<Pose> pose;
  // Allow cartoon proportions (head up to 1/3 of the height, short legs, thick limbs) for
  // about a quarter of the bodies. Default off: realistic humans only.
  bool cartoon = false;
  // Probability of each optional trait: asymmetry, fingers, belly, breasts, bent elbows
  // and knees, legs nearly together.
  float trait_probability = 0.3f;
  // The marching-cubes cell the body will be meshed with (see build_body_model), so the
  // acceptance checks below see the body as it will be built. 0: exact shape.
  float mesh_cell = 0.0f;
  // Given to every Down body (BodyParams::touch) and to every body (knees_together), after
  // the draw: the same seed gives the same body, touching or not.
  Touch touch = Touch::None;
  bool knees_together = false;
  float thigh_contact = 0.0f;  // given to every body, like knees_together
  Hair hair = Hair::None;  // given to every body, like knees_together
};

// A body drawn from `seed`: a child (1 in 5), an adult, or a cartoon (if allowed); the same
// seed always gives the same parameters. Drawn bodies always build (build_body_model with
// options.mesh_cell) and, for Pose::Down, have their fingertips kDownHandDrop (3.5 % of the
// stature, body_model.h) or more below the crotch.
BodyParams random_body_params(uint64_t seed, const RandomBodyOptions& options = {});

}  // namespace bodyskel
