// Cross-sections: the loops of every slicing plane, merged into regions, and tracked
// from plane to plane (paper 3.1.2-3.1.3).
//
// A plane's segments are chained into loops (algo/polylines.h). Real meshes are not
// clean closed surfaces, so before counting:
//  - open chains (a plane crossing a hole) are joined end to end, or closed on
//    themselves, when the gap is small: the bridge that best continues both chains'
//    directions first (a chain's closure on itself before a join that would merge two
//    sections; an end to another chain's end at double cost), and a loop that would be
//    mostly bridges is dropped;
//  - loops that are nested or overlap (clothes over skin, hair, shoes as separate
//    shells) are merged into one region, so the count reflects the body, not the
//    modelling; in "inner" mode a loop that contains other loops is dropped instead,
//    which sees the legs inside a skirt;
//  - the paper's filters drop regions too small (area) and small ragged ones
//    (circularity), with thresholds scaled by stature squared.
// Regions of consecutive planes that overlap are linked; following the links from the
// first plane on gives the components of the swept volume below each plane, with
// their births (a foot, a hand tip) and merges (the crotch, an armpit).
#pragma once

#include "core/level_sets.h"

#include <Eigen/Core>

#include <cstdint>
#include <limits>
#include <vector>

namespace bodyskel {

using Vec2 = Eigen::Vector2f;

struct CrossSectionOptions {
  // Smallest region kept, as a fraction of stature^2. The paper's T_s = 0.2 at a
  // standard height of 160 is 7.8e-6 h^2.
  float min_area = 7.8e-6f;
  // Regions with circularity 4*pi*S/Pe^2 below this are dropped when they are also
  // small (under small_region_area): the paper's 0.4. Large flat regions (a T-pose slice
  // through both arms) are never dropped for their shape.
  float min_circularity = 0.4f;
  float small_region_area = 4e-4f;  // fraction of stature^2
  // Open chains are joined or closed when the gap is under this fraction of stature
  // (holes in scans are a few centimetres at most).
  float max_gap = 0.04f;
  // ... the bridge that best continues both chains first, their directions read over this
  // fraction of stature from their ends (close_gaps in cross_sections.cpp says why).
  float tangent_length = 0.01f;
  // A chain still open after that is closed on itself when its ends are within this
  // fraction of stature and within a quarter of its length: the trunk's section across a
  // hole wider than max_gap (scan holes at an armpit reach 7-9 % of stature).
  float max_hole = 0.10f;
  // Drop loops that contain other loops instead of merging them (see above).
  bool inner = false;
  // In inner mode, a loop is an outer shell when the loops inside it cover at least this
  // fraction of its area (a speck inside is no reason).
  float inner_fill = 0.02f;
  // Inner mode applies only to planes below this value (slicing scalar): garments that
  // hide the legs hang below the waist, while higher up a loop inside a loop is anatomy
  // (the mouth cavity, eyes), not clothing. Default: every plane.
  float inner_below = std::numeric_limits<float>::infinity();
};

struct Loop {
  std::vector<Vec2> points;  // in-plane coordinates, closed (last joins first)
  float area = 0;            // absolute shoelace area (eq. 2)
  float perimeter = 0;
  float circularity = 0;     // 4*pi*area/perimeter^2, 1 for a circle
  Vec2 centroid = Vec2::Zero();
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();  // bounding box
  bool gap_closed = false;   // made closed by joining open chains
  std::vector<uint32_t> triangles;  // mesh triangles the loop runs through
};

struct Region {
  std::vector<uint32_t> loops;  // indices into PlaneSection::loops; loops[0] is the largest
  float area = 0;               // area of the largest loop
  Vec2 centroid = Vec2::Zero(); // of the largest loop
  Vec2 lo = Vec2::Zero(), hi = Vec2::Zero();
  bool kept = true;             // passed the filters
};

struct PlaneSection {
  float value = 0;  // the plane's scalar (height along the slicing direction)
  std::vector<Loop> loops;
  std::vector<Region> regions;
  int kept_regions() const;
};

// In-plane axes for a slicing direction: points p map to (p.e1, p.e2).
struct PlaneBasis {
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY();
  static PlaneBasis for_direction(const Vec3& dir);
};

// Loops and regions of every plane. `scale` is the stature (thresholds are relative to
// it). TBB-parallel across planes.
std::vector<PlaneSection> build_cross_sections(const LevelSets& sets, const PlaneBasis& basis,
                                               float scale, const CrossSectionOptions& options = {});

// The components of the swept volume, plane by plane (a discrete join tree of the
// slicing scalar).
struct SweepComponent {
  uint32_t birth_plane = 0;       // first plane with a region of it
  Vec2 birth_centroid = Vec2::Zero();
  uint32_t merge_plane = UINT32_MAX;  // plane where it joined another component
  uint32_t merged_into = UINT32_MAX;  // the (older) component it joined
  double volume = 0;                  // sum of its regions' areas times the spacing
  float max_area = 0;                 // largest region area while alive
  // The component whose section it split off at birth (SweepOptions::splits); UINT32_MAX
  // for one born where no earlier section was.
  uint32_t split_from = UINT32_MAX;
};

struct Sweep {
  std::vector<SweepComponent> components;
  // For every plane and kept region: the component it belongs to at that plane (the
  // surviving one after merges at that plane); UINT32_MAX for dropped regions.
  std::vector<std::vector<uint32_t>> region_component;
  // Follows merged_into to the component that absorbed `c` at or before plane k.
  uint32_t owner(uint32_t c, uint32_t plane) const;
};

struct SweepOptions {
  // A component that does not go on into a plane (its sections there vanished in a hole
  // too wide for the gap closing, or are crumbs where the plane runs along the rims of
  // shells, off the section above) may continue in a region of a later plane, up to this
  // many planes on, that overlaps one of its earlier sections. Default 0: no bridging.
  uint32_t bridged_planes = 0;
  // Where a component's section goes on into several regions of the next plane, the
  // largest continues it and each other one starts a component of its own (split_from
  // set): a limb that touches the body below (a hand resting on a thigh, an elbow on the
  // waist) becomes its own component above the contact. Default off: one component per
  // connected piece of the swept volume below each plane, which is what the join tree
  // needs; holes that tear a section into arcs make short-lived splits.
  bool splits = false;
};

// Tracks kept regions from the first plane to the last. Regions of consecutive planes are
// linked when they overlap. A region linked to no earlier region starts a component; one
// linked to several merges them into the one with the largest volume so far.
Sweep sweep_components(const std::vector<PlaneSection>& planes, float spacing, const SweepOptions& options = {});

// True when point q is inside the closed polygon (even-odd rule).
bool point_in_polygon(const std::vector<Vec2>& polygon, const Vec2& q);

}  // namespace bodyskel
