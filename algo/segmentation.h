// Space segmentation (paper 3.1): slice the body, read its topology from the
// cross-sections, and label every vertex torso / left arm / right arm / left leg /
// right leg; find the end points (hand tips, foot tips, head top).
//
// Works on the canonical mesh (algo/orientation.h: +x anatomical right, +y forward,
// +z up). Horizontal slices are swept bottom-up (algo/cross_sections.h): the two
// components born at the floor are the legs, the plane where they merge is the crotch;
// components born higher up that merge into the trunk above the crotch are the arms,
// and their merge planes the armpits — this covers A-pose (hands above the crotch) and
// arms hanging (hands below it) alike. In a T-pose horizontal planes cannot cut an arm
// off, so an arm not found that way is found by a lateral sweep from its side of the
// body inward: the hand is born first, and the plane where it merges with the trunk is
// the shoulder boundary. An arm the horizontal planes cut off but held out far from
// hanging (raised_arm_degrees) takes that boundary too: the horizontal cut at its armpit
// runs obliquely below the shoulder.
//
// An arm that touches the body below its armpit (a hand resting on a thigh, an elbow on
// the waist) stays in the touched part's component above the contact, and the sweep sees
// no arm there or only the piece below the contact. The planes are then swept again
// letting sections split off (SweepOptions::splits): the arm is read from where it parts
// from the body, its piece below the contact joins it and the contact's vertices go to the
// nearer of the two surfaces. Knees or thighs pressed together join the legs below the
// crotch: above the join their section stays two thighs (two lobes, its front and back
// dipping between them, or parted again), and the crotch is read where it stops, at the
// groove's last deepening. A warning names each case.
//
// A skirt or long coat hides the crotch (the legs merge far too low, inside the
// garment's loop): the slices are read again with outer loops dropped (the inner body
// shell); failing that, the manual hip height is used, and failing that, a height from
// body proportions, with a warning.
#pragma once

#include "algo/cross_sections.h"
#include "algo/level_sets.h"
#include "core/mesh.h"
#include "core/skeleton_types.h"

#include <optional>
#include <string>
#include <vector>

namespace bodyskel {

struct SegmentationOptions {
  // Horizontal slicing planes over the stature (paper: 100). Default 100: the loop-count
  // profile needs planes closer than a wrist is thick (~3 % of stature); 100 planes
  // put 3 planes across it.
  uint32_t planes = 100;
  // Planes across the body's width for the lateral (T-pose) sweep of each side.
  uint32_t lateral_planes = 100;
  CrossSectionOptions sections;
  // A component that lives (birth to merge) for less than this fraction of stature is
  // noise: a finger, the nose, a fold. Default 0.03.
  float min_persistence = 0.03f;
  // An arm reaches at least this far (fraction of stature) from its tip to the armpit.
  float min_arm_length = 0.08f;
  // In the lateral (T-pose) sweep, a part of the body born within this fraction of
  // stature of the hand's first section is the hand's own (a finger, the thumb); one born
  // later that joins it is the trunk, and the shoulder boundary. A hand is ~0.108 of
  // stature long (Winter), a T-pose thumb's tip up to ~0.09 behind the middle finger's: at
  // 0.08 (min_arm_length) a long hand's thumb (0.083) was taken for the trunk and both
  // shoulders put at it, 22-25 % off (one of ten 1M-triangle T-poses with every trait).
  // Default 0.15; the armpit lies 0.3-0.45 of stature from the finger tips.
  float lateral_hand_length = 0.15f;
  // In the lateral sweep, the trunk is reached when the arm's cross-section grows past
  // this many times its median past the hand (a lateral slice of the trunk is some twenty
  // times an arm's; an upper arm with its deltoid about twice the arm's median). Default
  // 5; measured 2026-12-13 on 60 T-pose bodies (mean core error 0.95 % at 5, 0.94 % at 4,
  // 0.97 % at 6; largest-so-far at 4: 1.04 %), and 4 triggers one plane early in the
  // sleeved real T-pose.
  float trunk_area_jump = 5.0f;
  // Lateral (T-pose) and raised arms take the trunk beyond the shoulder boundary down to
  // this fraction of stature below the arm's underside at the boundary.
  float armpit_margin = 0.02f;
  // An arm the horizontal slices cut off is "raised" when its upper arm (the centres of
  // its sections over the 8 % of stature below the armpit) is held out more than this
  // many degrees from hanging. The horizontal cut at the armpit then runs obliquely below
  // the shoulder: it leaves the deltoid to the torso and ends the arm's skeleton lateral
  // of the humeral head. Such an arm takes its shoulder boundary from the lateral sweep,
  // as a T-pose arm does, unless that boundary lies beyond its armpit crease (the sweep
  // ended early at a hole): then it takes its twin's, reflected, or else keeps the cut.
  // Two arms within 10 degrees of each other go by their mean, and are twins. Default 50, from 40 generated A-poses (seeds 200-239, 34-65
  // degrees, 2026-12-24), each extracted both ways: on the 24 above 50 the boundary moved
  // the shoulders from 2.9 to 1.0 % of stature off on average (one body worse) and
  // labelled more vertices alike on 22; on the 9 from 40 to 50 it helped too (2.5 -> 0.9),
  // on the 7 below 40 it did not (1.6 -> 2.1). The MakeHuman A-poses (43-46 degrees) are
  // better cut at the armpit: their shoulders 1.1-1.8 % of the score's diagonal off, 1.8-2.4
  // with the boundary (a gate of 40).
  float raised_arm_degrees = 50.0f;
  // Crotch heights outside this range (fractions of stature above the floor) mean the
  // legs were not seen separating (skirt, coat) or the shape is no standing body. 0.2:
  // cartoon proportions (a head a third of the stature) on bent knees put the crotch at
  // 0.23 (0.25 sent such a body to the proportional fallback, 9 % error); a skirt or coat
  // around the legs is caught whatever its hem height (legs met inside an enclosing shell).
  float min_crotch = 0.2f, max_crotch = 0.7f;
  // Manual assist (paper 3.3.1 (5)): the hip height as a fraction of stature above the
  // floor. Used when the legs cannot be separated by the slices.
  std::optional<float> hip_height;
  // Crotch height from proportions when nothing else works (fraction of stature).
  float proportional_crotch = 0.46f;
};

// How an arm was cut off the trunk: by the horizontal slices at the armpit (Vertical);
// found by them but held out past SegmentationOptions::raised_arm_degrees, so cut at the
// lateral sweep's shoulder boundary (Raised); or by the lateral sweep alone (Lateral,
// a T-pose).
enum class ArmMethod : uint8_t { Vertical, Raised, Lateral };

struct SlicePlaneStats {
  float height = 0;  // canonical z
  int loops = 0;     // loops of the plane
  int regions = 0;   // kept regions (the count of paper 3.1.3)
  std::vector<float> region_areas;   // kept regions, largest first
  std::vector<Vec2> region_centroids;  // (x, y) of each kept region's largest loop
};

struct Segmentation {
  std::vector<uint8_t> vertex_part;  // Part per vertex; kNoPart where nothing claims it
  // End points (vertex indices): hand tips and foot tips indexed [0] = left, [1] = right.
  uint32_t hand_tip[2] = {0, 0};
  uint32_t foot_tip[2] = {0, 0};
  uint32_t head_top = 0;
  // Critical heights (canonical z).
  float crotch_z = 0;
  float sole_z[2] = {0, 0};            // left, right: each leg's lowest point (a foot
                                       // lifted off the floor, a shorter leg, has its own)
  float armpit_z[2] = {0, 0};          // left, right: armpit cut (vertical and raised arms),
                                       // or the arm's underside at the shoulder boundary
                                       // (lateral arms)
  float shoulder_boundary_x[2] = {0, 0};  // left, right (raised and lateral arms), canonical x
  ArmMethod arm_method[2] = {ArmMethod::Vertical, ArmMethod::Vertical};
  // left, right: the upper arm's slant from vertical in degrees, as the horizontal slices
  // show it (upper_arm_degrees); 90 for lateral arms, which they do not cut off.
  float arm_degrees[2] = {90, 90};
  std::string crotch_source;  // "slices", "inner shell", "hip height", "proportions"
  std::vector<std::string> warnings;
  std::vector<SlicePlaneStats> profile;
};

// Throws NotHumanoidError("segmentation", ...) when the slices do not show a standing
// humanoid (no two legs, no two arms) and no assist resolves it.
Segmentation segment_body(const Mesh& canonical, float stature, const LevelSetEngine& engine,
                          const SegmentationOptions& options = {});
// The same with the mesh's vertex adjacency (core/mesh.h) given, for a caller that needs it
// for later stages too (it costs ~20 ms per million triangles).
Segmentation segment_body(const Mesh& canonical, const Csr& adjacency, float stature, const LevelSetEngine& engine,
                          const SegmentationOptions& options = {});

}  // namespace bodyskel
