// Orientation: which way is up, which way the body faces, and so where its anatomical
// left is — for any input frame and units.
//
// The method works in a canonical frame: +x = the character's anatomical right,
// +y = forward (the facing direction), +z = up; a right-handed rotation of the input.
// Everything is measured relative to the stature (the body's extent along up), never
// in absolute units.
#pragma once

#include "algo/level_sets.h"
#include "core/mesh.h"

#include <Eigen/Core>

#include <optional>
#include <string>

namespace bodyskel {

struct OrientationOptions {
  // Force the up axis (input coordinates) instead of detecting it. Default: detect.
  std::optional<SignedAxis> up;
  // Force the facing direction (input coordinates; projected onto the plane normal to
  // up). Default: detect from the feet, which point forward.
  std::optional<Vec3> forward;
  // Grid cells per side of the occupancy grid used for the mirror-symmetry search. The
  // search only needs the gross shape; 40 cells resolve limbs of a body at 2.5 % of its
  // height. Default 40.
  int symmetry_grid = 40;
  // The up axis is one of the input's axes when the body's length (its longest principal
  // axis, with the quarter of the surface farthest from it left out) lies within this
  // many degrees of one; otherwise the input is tilted (a scan in the scanner's own frame)
  // and up is found on the principal axes, as any direction. Measured 2026-12-13 on
  // upright bodies: the length leans 0.4-3.6 degrees off up on the seven real models,
  // 0-11.6 on 240 generated ones (three over 8, which lost 0.2-0.3 % of accuracy when read
  // as tilted); on the axes' path a body 10 degrees off lost 0.2 %, 15 degrees off 0.8 %,
  // 20 degrees off did not extract; on the principal axes' path every tilt from 5 to 60
  // degrees and 14 random rotations of the real models came within 0.1 % of upright.
  // Default 12.
  float axis_snap_deg = 12.0f;
  // A detected up (either path above; not with a forward override) turns about the
  // forward direction when the body's mirror plane, searched over rolls of +-16 degrees,
  // leans at least this many degrees off it: a standing body's mirror plane holds up. An
  // input axis within axis_snap_deg of the body's length can still be a sideways lean of
  // up to 12 degrees, and a mirror plane held square to it cut the feet off to one side
  // (rolled 8-10 degrees, half of 9 generated bodies did not extract: "both supports at the
  // floor lie on one side"). Measured 2026-12-13: the roll found on upright bodies is
  // 0-1 degree on the seven real models and on 120 generated ones (so 2); on 9 generated
  // bodies rolled 4, 8 and 10 degrees, 3.5-4.5, 7.5-8.5 and 9.5-10.5. Default 2.
  float roll_snap_deg = 2.0f;
  // The normal of a floor the body stands on, if the input had one (extract_skeleton
  // passes drop_specks' ground plane, its normal towards the body): a detected up within
  // floor_max_deg of its line becomes it, with the detected sign, or the floor's where
  // that sign was a guess (BodyFrame::up_sign_guessed: up_source "floor"), and the roll
  // above is not searched. The floor gives up to its fit's precision, the body's shape
  // only to its own lean: up an input axis within axis_snap_deg of a scan leaning forward
  // 8-12 degrees, 0.2-0.3 % of stature lost per joint; the principal axes lean with bent
  // knees or a head held forward. 30 degrees: a wall's normal lies square to up. Default:
  // none.
  std::optional<Vec3> floor_normal;
  float floor_max_deg = 30.0f;
  // A detected up not taken from a floor turns about the lateral axis when the body's
  // centre (the mean of its surface voxels) leans more than balance_max_deg forward or back
  // of balance_nominal_deg over the centre of its shins' section (at 0.1 of stature): a
  // standing body keeps its centre above its feet, which the mirror plane (a forward lean
  // is as symmetric as upright) and the principal axes (they lean 0-12 degrees on upright
  // bodies) cannot see. It turns to the nominal lean. Measured 2026-12-24: upright bodies
  // lean -1.1 to 5.4 degrees on the seven real models (ninja 5.4, q_adventurer -1.1, the
  // MakeHuman ones 1.3-3.4; the same as dense scans) and -0.5 to 3.4 on 220 generated ones
  // (every pose, trait, artefact and frame; median 0.7); 20 generated bodies leaned 8
  // degrees forward / back of their input's up read 7.8-9.1 / -8.1 to -6.7 (and one of
  // each, read as tilted on its principal axes, 1.1 / 1.3). Without a floor those had lost
  // 0.15 / 0.01 % of mean core error (1.16 -> 1.31 / 1.17 %), the six y-up real models
  // leaned 8 forward / 8 back / 10 forward 0.01 / 0.21 / 0.14 % (ninja leaned back 2.68 ->
  // 3.48 %); turned: 1.16 / 1.14 % and 1.19 / 1.20 / 1.23 % (upright 1.24 %). Defaults 6
  // and 1: no upright body above turns (the nearest, ninja, 1.6 degrees short); a lean
  // under ~6 degrees stays.
  float balance_max_deg = 6.0f;
  float balance_nominal_deg = 1.0f;
};

struct BodyFrame {
  // canonical = rotation * (input - origin); input = rotation^T * canonical + origin.
  // Rows of rotation: anatomical right, forward, up, as unit vectors in input coordinates.
  // origin puts the body's mirror plane at x = 0, the median of its depth at y = 0 and its
  // lowest point at z = 0, so canonical heights are heights above the floor.
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  Vec3 origin = Vec3::Zero();
  SignedAxis up;          // the input axis closest to up (rotation.row(2) is up itself)
  Vec3 forward;           // input coordinates, unit
  Vec3 left;              // anatomical left, input coordinates, unit (= up x forward)
  float stature = 0.0f;   // extent along up, input units
  std::string up_source;       // "override", "geometry" (feet or legs at one end), "file"
                               // (declared by the input), "surface" (the sign from more
                               // surface above mid-height than below, a guess), "legs"
                               // (pipeline/extract: "surface" reversed, the legs read only
                               // that way up), "floor" (a "surface" sign replaced by the
                               // floor's side the body stands on); ", tilted" appended
                               // off-axis, ", rolled" when turned by the mirror plane's roll,
                               // ", floor" when taken from floor_normal, ", balanced" when
                               // turned by the balance check (balance_max_deg)
  // "override"; "feet" (they reach ahead of the shins); "shanks" where the feet are not
  // seen (cut off or hidden at the floor): the knees lean ahead of the ankles; "feet,
  // smoothed" (pipeline/extract) where only a dense scan's smoothed copy showed the feet.
  std::string forward_source;
  // The facing direction came from the shanks: it, and so left and right, may be reversed
  // (measured: 1 of 67 bodies with the soles cut 1-6 % of stature up, 3 at 8 %).
  bool forward_uncertain() const { return forward_source == "shanks"; }
  // The up sign came from the surface's balance alone: no feet or legs at either end and
  // no up declared by the file (a dress to the floor on a scan that lost its soles).
  bool up_sign_guessed() const { return up_source.starts_with("surface"); }

  Vec3 to_canonical(const Vec3& p) const { return rotation * (p - origin); }
  Vec3 to_input(const Vec3& c) const { return rotation.transpose() * c + origin; }
};

// Finds the body frame; `engine` cuts the cross-sections (feet, shins; ankles, knees) that
// tell the facing direction. Any mesh gets a frame (a sphere or a cube too: segmentation
// is the stage that rejects them). Throws NotHumanoidError("orientation", ...) for a mesh
// without triangles or flat along its up axis, and InputError for non-finite
// coordinates (load_mesh rejects those already; this guards direct callers).
BodyFrame find_body_frame(const Mesh& mesh, const LevelSetEngine& engine, const OrientationOptions& options = {});

// `frame` turned half a turn about its up: forward and anatomical left reversed, the same
// up, stature and origin (the mirror plane and the median depth do not depend on their
// sign). For a facing read again from elsewhere (pipeline/extract: a smoothed scan).
BodyFrame reversed_facing(BodyFrame frame);

// The mesh with every position moved to canonical coordinates (same triangles, same
// vertex order). Parallel.
Mesh canonical_copy(const Mesh& mesh, const BodyFrame& frame);

}  // namespace bodyskel
