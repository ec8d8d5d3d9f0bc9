#include "algo/segmentation.h"

#include "core/error.h"
#include "core/line_fit.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <span>
#include <utility>

namespace bodyskel {

namespace {

constexpr uint32_t kNone = UINT32_MAX;
// How far from the mirror plane (fraction of stature) a component the sweep did not link
// to the legs may start and still count as body.
constexpr float kUnlinkedOffCentre = 0.05f;
// How far above the lowest one (fraction of stature) a support's first section may lie:
// the feet of a standing body both reach the floor, one perhaps lifted a little (a leg
// 10 % longer than its twin lifts the other foot 5 % of the stature; a hole in that sole
// moves its first closed section 1-3 % higher), and a cartoon's hands hang no lower than
// 15 %. 0.05 took such a lifted foot for no support (measured 2026-12-25: one body of 1400
// in 27 sweep archives and 5 comparison sets reads differently at 0.08, 7.4 -> 0.95 %
// mean core).
constexpr float kSupportBand = 0.08f;
constexpr int kLeft = 0, kRight = 1;

Part arm_part(int side) { return side == kLeft ? Part::LeftArm : Part::RightArm; }
Part leg_part(int side) { return side == kLeft ? Part::LeftLeg : Part::RightLeg; }
// Canonical +x is the anatomical right.
int side_of(float x) { return x > 0 ? kRight : kLeft; }

struct SweepRun {
  LevelSpacing spacing;
  float stature = 0;  // the scale the thresholds are fractions of
  std::vector<PlaneSection> planes;
  bool inner = false;  // the planes' inner shells (CrossSectionOptions::inner)
  SweepOptions sweep_options;
  Sweep sweep;
  uint32_t plane_of(float value) const {
    float k = std::round((value - spacing.first) / spacing.step);
    return static_cast<uint32_t>(std::clamp(k, 0.0f, static_cast<float>(spacing.count - 1)));
  }
  // Planes (rounded up) over `fraction` of the stature.
  uint32_t planes_over(float fraction) const {
    return static_cast<uint32_t>(std::ceil(fraction * stature / spacing.step));
  }
  uint32_t lifetime(uint32_t c) const {
    const SweepComponent& comp = sweep.components[c];
    return (comp.merge_plane == kNone ? spacing.count : comp.merge_plane) - comp.birth_plane;
  }
  // Whether region j of plane k belongs to `family` (the component owning it there).
  bool of_family(uint32_t k, size_t j, uint32_t family) const {
    const uint32_t c = sweep.region_component[k][j];
    return c != kNone && sweep.owner(c, k) == family;
  }
  // Calls f(region) for every region on plane k whose component is `family` there.
  template <typename F>
  void for_family(uint32_t k, uint32_t family, F&& f) const {
    for (size_t j = 0; j < planes[k].regions.size(); ++j)
      if (of_family(k, j, family)) f(planes[k].regions[j]);
  }
  // Area of the regions on plane k whose component is `family` at that plane.
  float family_area(uint32_t k, uint32_t family) const {
    float area = 0;
    for_family(k, family, [&](const Region& r) { area += r.area; });
    return area;
  }
  // The regions of `family` on plane k as one round section: their area-weighted centroid
  // and the radius of their total area.
  struct RoundSection {
    Vec2 centre = Vec2::Zero();
    float radius = 0;
  };
  RoundSection family_section(uint32_t k, uint32_t family) const {
    RoundSection out;
    float area = 0;
    for_family(k, family, [&](const Region& r) { out.centre += r.area * r.centroid, area += r.area; });
    if (area > 0) out.centre /= area;
    out.radius = std::sqrt(area / std::numbers::pi_v<float>);
    return out;
  }
  // The last plane below merged component c's merge where it has a section: the plane just
  // below, unless a hole there emptied it and the sweep bridged over (bridged_planes).
  uint32_t last_section_plane(uint32_t c) const {
    const SweepComponent& comp = sweep.components[c];
    for (uint32_t k = comp.merge_plane; k-- > comp.birth_plane;)
      if (family_area(k, c) > 0) return k;
    return comp.merge_plane - 1;
  }
  // Whether a region of `family` on plane k was closed across a gap (a hole there).
  bool family_torn(uint32_t k, uint32_t family) const {
    bool torn = false;
    for_family(k, family, [&](const Region& r) { torn = torn || planes[k].loops[r.loops[0]].gap_closed; });
    return torn;
  }
  // Whether the component owning c on plane k split off (SweepOptions::splits) the one
  // owning `from` on the plane where it was born.
  bool split_off_from(uint32_t c, uint32_t k, uint32_t from) const {
    const SweepComponent& comp = sweep.components[sweep.owner(c, k)];
    return comp.split_from != kNone &&
           sweep.owner(comp.split_from, comp.birth_plane) == sweep.owner(from, comp.birth_plane);
  }
  // The component c ends up in on the last plane, through the ones it split off from.
  uint32_t last_owner(uint32_t c) const {
    c = sweep.owner(c, spacing.count - 1);
    while (sweep.components[c].split_from != kNone) c = sweep.owner(sweep.components[c].split_from, spacing.count - 1);
    return c;
  }
  // First plane at which a and b belong to one component; kNone if never.
  uint32_t join_plane(uint32_t a, uint32_t b) const {
    for (uint32_t k = std::max(sweep.components[a].birth_plane, sweep.components[b].birth_plane); k < spacing.count; ++k)
      if (sweep.owner(a, k) == sweep.owner(b, k)) return k;
    return kNone;
  }
};

SweepRun sweep_along(const Mesh& mesh, const LevelSetEngine& engine, const Vec3& dir, uint32_t count, float scale,
                     const CrossSectionOptions& opt) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const Vec3& p : mesh.positions) {
    const float s = dir.dot(p);
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  SweepRun run;
  run.stature = scale;
  run.spacing.step = (hi - lo) / static_cast<float>(count);
  run.spacing.first = lo + 0.5f * run.spacing.step;
  run.spacing.count = count;
  const LevelSets sets = engine.compute(LevelSetQuery::slices(mesh, dir, run.spacing));
  run.planes = build_cross_sections(sets, PlaneBasis::for_direction(dir), scale, opt);
  run.inner = opt.inner;
  // A section lost to a hole is bridged across planes as far as the widest hole the gap
  // closing accepts within a plane (an armpit hole can empty 7 % of stature of planes).
  run.sweep_options.bridged_planes = static_cast<uint32_t>(opt.max_hole * scale / run.spacing.step);
  run.sweep = sweep_components(run.planes, run.spacing.step, run.sweep_options);
  return run;
}

// What the bottom-up sweep says about legs and arms.
struct VerticalReading {
  uint32_t leg[2] = {kNone, kNone};
  uint32_t crotch_plane = kNone;
  uint32_t legs_join_plane = kNone;  // where the sweep joined the legs (<= crotch_plane)
  uint32_t arm[2] = {kNone, kNone};
  // For an arm that split off a leg or the trunk above a contact (SweepOptions::splits):
  // the piece of it below the contact (hand, forearm), which merged into that part there.
  uint32_t hand[2] = {kNone, kNone};
  // Legs joined below the crotch (knees or thighs pressed together) whose sections over the
  // join stay two thighs, pressed or parted again (crotch_over_pressed_thighs): the crotch
  // is where they stop.
  bool thighs_pressed = false;
  // upper_arm_degrees of each arm found.
  std::optional<float> slant[2];
  // Why the legs were not found (empty when they were), and whether a garment hiding the
  // crotch could explain it: one section at the floor, or legs merging far too low.
  std::string problem;
  bool garment_possible = false;
  bool crotch_ok() const { return problem.empty(); }
  // The crotch plane's height over the floor, a fraction of the stature (of `planes`
  // planes over it); 1 where there is none.
  float crotch_height(uint32_t planes) const {
    return crotch_plane == kNone ? 1.0f : static_cast<float>(crotch_plane) / static_cast<float>(planes);
  }
};

// The crotch plane for legs a and b that join at plane `join`. A hole at the crotch tears
// the sections through it into arcs that the gap closing may join across the hole (legs
// already merged) or close on themselves (still apart): the hole hides which, and the
// sweep joins the legs inside the torn planes, up to a hole's radius below the crotch.
// Between parted thighs such a hole tears the sections on both sides of the join, and the
// crotch is read at the top of the torn planes (at most `reach` planes above the join),
// not at their middle: over the crotch the surface turns to the perineum, which runs front
// to back nearly level, so a hole there reaches far down the inner thighs and hardly up.
// Measured 2026-12-25 on 30 bodies (seeds 3-105, three poses) with a hole at the crotch,
// against the same bodies' clean join plane: torn 1-2 planes below the join and 0-2 above,
// the top of the torn planes 0 or 1 plane off in 28, their middle -0.5 to -1.5 (mean
// -1.0). Where the sections are torn from the join up only, the middle of those planes:
// over pressed thighs (`thighs_below`: the sections up to `join` read as two thighs, so a
// hole cannot show below it), under the open edges of clothes overlapping there (their
// top read the crotch 3-5 planes high), or in a hole whose bottom the sweep joined the
// legs at (q_adventurer with a hole cut at its crotch: the join put its hips 6 % of the
// diagonal low, the middle 3 %). Without torn sections at the join, the join itself.
uint32_t crotch_within_hole(const SweepRun& run, uint32_t a, uint32_t b, uint32_t join, uint32_t reach,
                            bool thighs_below) {
  const auto torn = [&](uint32_t k) {
    return run.family_torn(k, run.sweep.owner(a, k)) || run.family_torn(k, run.sweep.owner(b, k));
  };
  if (join == kNone || !torn(join)) return join;
  uint32_t hi = join;
  while (hi + 1 < run.spacing.count && hi - join < reach && torn(hi + 1)) ++hi;
  if (!thighs_below && join > 0 && torn(join - 1)) return hi;
  return (join + hi + 1) / 2;
}

// How far below the plane where an arm split off (fraction of stature) its piece below the
// contact may have merged into the part it touches (a hand pressed flat along a thigh
// touches it over about its length, 0.1), and how far across from the arm's first section
// that piece's last section may lie (about a hand's width from a wrist held off the thigh).
constexpr float kContactReach = 0.15f;
constexpr float kContactOffset = 0.06f;
// An arm found only where sections split (SweepOptions::splits) reaches at least this far
// (fraction of stature) from its armpit down to its lowest section, the piece below the
// contact included: a hanging arm measures about 0.38 from axilla to fingertips (Winter),
// a child's or a cartoon's about 0.3. Shorter ones are sections of a torn chest or of a
// clothing shell on a T-pose, which the lateral sweep reads. A body whose crotch lies below
// SegmentationOptions::proportional_crotch (a cartoon's short legs) has short arms too, and
// the span scales down with it: cartoons' arms of 0.26 of the stature with the elbows on
// the waist spanned 0.23 (measured 2026-12-25: two bodies of 1700 in 34 sweep archives and
// 5 comparison sets read differently, 2.5 -> 1.1 and 3.2 -> 1.4 % mean core).
constexpr float kMinHangingArmSpan = 0.25f;

// A piece below a contact is the same limb's hand or forearm: its mean section is at most
// this many times the arm's above the contact. Measured 2026-12-25 (180 bodies of five
// archives with hands on thighs or elbows on the waist, and artefacts): hands 0.27-0.56 of
// the arm above, forearms 0.59-0.71. A cartoon's pigtail whose tip rests on its shoulder
// is no arm above a contact: the arm below it measured 14 times its section.
constexpr float kMaxPieceOverArm = 2.0f;

// Mean area of the sections of component c over its life (its merged branches' included).
float mean_section(const SweepRun& run, uint32_t c) {
  const SweepComponent& comp = run.sweep.components[c];
  const uint32_t end = comp.merge_plane == kNone ? run.spacing.count : comp.merge_plane;
  double area = 0;
  for (uint32_t k = comp.birth_plane; k < end; ++k) area += run.family_area(k, c);
  return end > comp.birth_plane ? static_cast<float>(area / (end - comp.birth_plane)) : 0.0f;
}

// The component that merged into the part arm component `arm` split off from, within
// kContactReach below the split, whose last section lies nearest under the arm's first
// (within kContactOffset), that lived two planes or more (not a crumb of the contact torn
// off by a hole) and is not thicker than the arm (kMaxPieceOverArm); kNone for an arm
// without such a piece. In a sweep with splits, also for an arm born free: a hole right
// above the contact can take the arm's sections there, and the arm is born again above it
// rather than split off.
uint32_t piece_below_contact(const SweepRun& run, uint32_t arm) {
  const auto& comps = run.sweep.components;
  const SweepComponent& a = comps[arm];
  if (a.split_from == kNone && !run.sweep_options.splits) return kNone;
  const uint32_t reach = run.planes_over(kContactReach);
  const uint32_t touched = a.split_from == kNone ? kNone : run.sweep.owner(a.split_from, a.birth_plane);
  const float thickest = kMaxPieceOverArm * mean_section(run, arm);
  uint32_t best = kNone;
  float best_offset = kContactOffset * run.stature;
  for (uint32_t c = 0; c < comps.size(); ++c) {
    const SweepComponent& p = comps[c];
    if (c == arm || p.merge_plane == kNone || p.merge_plane > a.birth_plane || p.merge_plane + reach < a.birth_plane ||
        p.merge_plane < p.birth_plane + 2 || (touched != kNone && run.sweep.owner(c, a.birth_plane) != touched) ||
        mean_section(run, c) > thickest)
      continue;
    run.for_family(run.last_section_plane(c), c, [&](const Region& r) {
      const float offset = (r.centroid - a.birth_centroid).norm();
      if (offset < best_offset) best_offset = offset, best = c;
    });
  }
  return best;
}

// Planes over which upper_arm_degrees reads an arm's slant: 8 % of stature below the
// armpit, about half an upper arm.
constexpr float kUpperArmWindow = 0.08f;

// Degrees from vertical of the least-squares line of centre against height (the slope
// from point_spread's scatter) through the centres of arm component c's sections on the
// planes from kUpperArmWindow below its armpit (or from its birth, for an arm held out so
// far that it spans fewer planes) up to it. Planes where a hole took the arm's section
// are skipped; nullopt where fewer than half the planes, or fewer than two, have one.
std::optional<float> upper_arm_degrees(const SweepRun& run, uint32_t c) {
  const SweepComponent& arm = run.sweep.components[c];
  const auto window = static_cast<uint32_t>(std::ceil(kUpperArmWindow * static_cast<float>(run.spacing.count)));
  const uint32_t top = arm.merge_plane - 1, bottom = std::max(arm.birth_plane, top - std::min(top, window));
  std::vector<Vec3> centres;
  for (uint32_t k = bottom; k <= top; ++k) {
    const SweepRun::RoundSection section = run.family_section(k, run.sweep.owner(c, k));
    if (section.radius > 0) centres.emplace_back(section.centre.x(), section.centre.y(), run.planes[k].value);
  }
  if (centres.size() < 2 || 2 * centres.size() < top - bottom + 1) return std::nullopt;
  const Eigen::Matrix3d scatter = point_spread<double>(centres).scatter;
  const double across = std::hypot(scatter(0, 2), scatter(1, 2)) / scatter(2, 2);  // per unit height
  return static_cast<float>(std::atan(across) * 180.0 / std::numbers::pi);
}

// An arm reaches at least this far (fraction of stature) from its armpit down to its lowest
// section, times the cosine of its slant: a cartoon's short arm hangs about 0.28 from
// axilla to fingertips, a ponytail or pigtail 0.1 (and the slices see it hang straight).
constexpr float kMinArmReach = 0.18f;

// How far above the plane where the legs join (fraction of stature) a contact of the knees
// reaches: its own dip between the thighs, a skirt's hem just above it. And the least area
// of the sections on one side of the legs' midpoint against the other's for a plane to show
// the thighs parted (a hand resting on a thigh has a fifth of its section); each side must
// also hold half a leg's section below the join.
constexpr float kThighReach = 0.1f;
constexpr float kMinThighAreaRatio = 0.4f;

// Thighs pressed together up to the crotch never part: the legs join at the knees, and above
// them their section is two lobes, its front and back dipping between them (pressed_dip),
// up into the crotch, where the groove deepens again as the thighs curve apart below it.
// The pelvis over an ordinary crotch dips too, as the thighs' tops blend into it, but ever
// less from the crotch up (measured 2026-12-24: a dip of 3 / 1000 of the stature or more on
// 4-10 planes over the crotch on 12 generated bodies with noise and on the seven real
// models, 12-13 planes on thick-thighed cartoons of the seed-9001 archive). So the legs are
// pressed thighs where the sections over their join dip by kPressedDip or more (or are
// parted: the joined legs' sections lie on both sides of their midpoint) for
// kMinPressedRun or more, and the dip deepens again beyond kThighReach (the knees' own
// dip) by kPressedRise over its shallowest below; the crotch lies just above that deepest
// dip.
constexpr float kPressedDip = 0.003f;
constexpr float kMinPressedRun = 0.12f;
constexpr float kPressedRise = 0.0005f;
// kThighReach beyond the join is an adult's, whose knees are at 0.285 of the stature
// (Winter). Legs that join lower are shorter (a cartoon's crotch can sit at a quarter of
// the stature, its knees at 0.18), and their knees' contact with them: the reach scales by
// the join's height over kAdultKneeHeight, never up. kMinPressedRun does not: a run that
// short ends at a skirt's hem as often as at a crotch (measured 2026-12-24: scaled as
// well, three skirted adults of 40 with pressed thighs read their crotch at the hem);
// inside the skirt (the inner shells, which drop its loop) it scales too: a cartoon's
// pressed thighs under a skirt ran 10 planes from their join to a hole at the crotch
// (measured 2026-12-25: one body of 1520 in 30 sweep archives and 5 comparison sets reads
// differently, 5.7 -> 1.5 % mean core).
constexpr float kAdultKneeHeight = 0.285f;
// Over a hole at the crotch of pressed thighs the pelvis's dip goes on over kPressedDip
// as it does over any crotch (4-10 planes of 100, 12-13 on thick-thighed cartoons; see
// kPressedDip), fading: up to this fraction of stature of such planes, each no deeper
// than the one below and shallower than the groove below the hole, may follow the hole
// at the run's end. Measured 2026-12-25 on 760 bodies of 19 sweep archives (pressed
// thighs, knees together, skirts, holes): 0.1 read 4 bodies differently, each better
// (mean core 3.3-6.3 -> 1.0-3.0 %; a hole at the crotch under 1-7 planes of fading dip),
// 0.02 only the one with a single plane.
constexpr float kPelvisDipOverHole = 0.1f;

// How far closed polygon `points` dips in front and behind between two lobes, the smaller
// of the two dips. Lines across it run perpendicular to the segment from one leg's centre l
// to the other's r; on each, the front is the farthest crossing forward of that
// segment's direction turned, the back the farthest behind. A lobe's front (back) is the
// farthest over the lines half to one and a half times the half-distance d from the
// midpoint; the middle's over those within d / 4 of it, the deepest.
float pressed_dip(std::span<const Vec2> points, const Vec2& l, const Vec2& r) {
  const float d = 0.5f * (r - l).norm();
  if (points.size() < 3 || d <= 0) return 0;
  const Vec2 u = (r - l) / (2 * d), w(-u.y(), u.x()), m = 0.5f * (l + r);
  constexpr int kSteps = 8, kLines = 3 * kSteps / 2;  // lines at i d / kSteps, |i| <= kLines
  constexpr float kLow = std::numeric_limits<float>::lowest(), kHigh = std::numeric_limits<float>::max();
  std::array<float, 2 * kLines + 1> front, back;
  front.fill(kLow), back.fill(kHigh);
  for (size_t e = 0; e < points.size(); ++e) {
    const Vec2 p = points[e] - m, q = points[(e + 1) % points.size()] - m;
    const float sp = p.dot(u) * kSteps / d, sq = q.dot(u) * kSteps / d;
    for (int i = static_cast<int>(std::ceil(std::min(sp, sq))); i <= std::floor(std::max(sp, sq)); ++i) {
      if (std::abs(i) > kLines || sp == sq) continue;
      const float t = (static_cast<float>(i) - sp) / (sq - sp), h = (p + t * (q - p)).dot(w);
      front[i + kLines] = std::max(front[i + kLines], h), back[i + kLines] = std::min(back[i + kLines], h);
    }
  }
  float mid_front = kHigh, mid_back = kLow, lobe_front[2] = {kLow, kLow}, lobe_back[2] = {kHigh, kHigh};
  for (int i = -kLines; i <= kLines; ++i) {
    const float f = front[i + kLines], b = back[i + kLines];
    if (f == kLow) continue;
    if (std::abs(i) <= kSteps / 4) mid_front = std::min(mid_front, f), mid_back = std::max(mid_back, b);
    if (std::abs(i) >= kSteps / 2)
      lobe_front[i > 0] = std::max(lobe_front[i > 0], f), lobe_back[i > 0] = std::min(lobe_back[i > 0], b);
  }
  if (mid_front == kHigh || lobe_front[0] == kLow || lobe_front[1] == kLow) return 0;
  return std::min(std::min(lobe_front[0], lobe_front[1]) - mid_front, mid_back - std::max(lobe_back[0], lobe_back[1]));
}

// An outer loop around one loop of two legs' size that is two thighs pressed together
// (pressed_dip) is a garment when its area is at least this many times the inner loop's: a
// skirt hangs off the thighs (its hem about four times their area, measured 2026-12-24), a
// clothing shell hugs them (about 1.1).
constexpr float kGarmentAreaRatio = 1.5f;

// Legs a and b on the plane below `join`, the first where they share a component (or the
// nearest below it that shows both): their sections' centres, and a leg's size for the
// tests over the join (half the smaller leg's cross-section). On a plane above their join
// (`join` a crotch read over pressed thighs) both are one section: its centre twice, and a
// quarter of it (half a thigh).
struct LegsBelowJoin {
  Vec2 a, b;
  float leg_area = 0;
};
LegsBelowJoin legs_below_join(const SweepRun& run, uint32_t a, uint32_t b, uint32_t join) {
  // A hole can empty a leg's section just below the join, the sweep bridging over it
  // (SweepRun::last_section_plane): the nearest plane below that holds both.
  const uint32_t lowest = std::max(run.sweep.components[a].birth_plane, run.sweep.components[b].birth_plane);
  uint32_t k = join - 1;
  const auto both_shown = [&](uint32_t q) {
    return run.family_area(q, run.sweep.owner(a, q)) > 0 && run.family_area(q, run.sweep.owner(b, q)) > 0;
  };
  while (k > lowest && !both_shown(k)) --k;
  if (!both_shown(k)) k = join - 1;
  const uint32_t owner_a = run.sweep.owner(a, k), owner_b = run.sweep.owner(b, k);
  const float area_a = run.family_area(k, owner_a);
  return {run.family_section(k, owner_a).centre, run.family_section(k, owner_b).centre,
          owner_a == owner_b ? 0.25f * area_a : 0.5f * std::min(area_a, run.family_area(k, owner_b))};
}

// True when, on plane k (the crotch read: where legs a and b join, or above it over
// pressed thighs or a hole) or on one of the `above` planes over it, their region is an
// outer loop around at least two loops of a leg's size (legs_below_join on k), or around
// one of two legs' size that it is kGarmentAreaRatio larger than and that dips between the
// legs' centres below `join` (by any depth: thighs pressed tight fill the groove; over
// pressed thighs the plane below k holds both legs in one section, one centre): a skirt or
// coat hanging around the legs, not the crotch. Planes above: knees or thighs pressed
// together join the legs below a skirt's hem.
bool legs_enclosed(const SweepRun& run, uint32_t a, uint32_t b, uint32_t join, uint32_t k, uint32_t above) {
  if (join == 0 || join == kNone || k == 0 || k == kNone) return false;
  const LegsBelowJoin centres = legs_below_join(run, a, b, join);
  const float leg_area = legs_below_join(run, a, b, k).leg_area;
  bool enclosed = false;
  for (uint32_t q = k; q <= std::min(k + above, run.spacing.count - 1) && !enclosed; ++q) {
    const PlaneSection& plane = run.planes[q];
    run.for_family(q, run.sweep.owner(a, q), [&](const Region& region) {
      const Loop& outer = plane.loops[region.loops[0]];
      int inside = 0;
      bool pressed = false;
      for (size_t i = 1; i < region.loops.size(); ++i) {
        const Loop& loop = plane.loops[region.loops[i]];
        if (loop.area <= leg_area || !point_in_polygon(outer.points, loop.centroid)) continue;
        ++inside;
        pressed = pressed || (loop.area >= 4 * leg_area && outer.area >= kGarmentAreaRatio * loop.area &&
                              pressed_dip(loop.points, centres.a, centres.b) > 0);
      }
      enclosed = enclosed || inside >= 2 || pressed;
    });
  }
  return enclosed;
}

// The run of two-thigh sections over the legs' join (see kPressedDip).
struct TwoThighs {
  // The plane above the run's deepest dip beyond the knees' reach over the join (kThighReach,
  // scaled for short legs; a parted plane's counts as deepest wherever it lies, the highest
  // of equals), or the first plane of a torn stretch beyond it that holds a hole at the
  // crotch. Failing that dip being kPressedRise deeper than the shallowest below it, the
  // first plane of a torn stretch that ends the run over a groove still kPressedDip deep.
  // kNone where the run is shorter than kMinPressedRun or reaches the last plane, or
  // neither holds.
  uint32_t crotch = kNone;
  // The first plane over the join that is not two thighs (where a skirt's hem round
  // pressed thighs stops them, for one); kNone for a join at kNone.
  uint32_t end = kNone;
};

// The two-thigh sections over plane `join`, where legs a and b join.
TwoThighs crotch_over_pressed_thighs(const SweepRun& run, uint32_t a, uint32_t b, uint32_t join) {
  TwoThighs out;
  if (join == kNone || join == 0) return out;
  const LegsBelowJoin below = legs_below_join(run, a, b, join);
  const Vec2 u = (below.b - below.a).normalized(), m = 0.5f * (below.a + below.b);
  // Per plane from the join up: a parted plane's is infinite, a torn one's (its section
  // closed across a gap: a hole, a clothing shell's edge) unknown, for kThighReach at most.
  // Thighs pressed tight enough to fill the groove dip less than kPressedDip over a few
  // planes (or one, by noise): from such a shallow plane on, the planes belong to the run
  // where a deeper or parted one follows within kThighReach, and end it otherwise (over an
  // ordinary crotch the pelvis's dip fades for good). Parted means into two thighs: each
  // side half a leg's section below the join or more, not two scraps of a torn chest.
  constexpr float kTorn = std::numeric_limits<float>::quiet_NaN();
  const uint32_t max_torn = run.planes_over(kThighReach);
  uint32_t torn = 0;
  std::vector<float> dips;
  uint32_t pending = 0;  // planes from a shallow one on that no deeper or parted one followed
  float thigh = 0;       // the largest smaller side of the parted planes so far
  for (uint32_t k = join; k < run.spacing.count; ++k) {
    const Region* largest = nullptr;
    float side_area[2] = {0, 0};
    const uint32_t legs = run.sweep.owner(a, k);
    for (size_t j = 0; j < run.planes[k].regions.size(); ++j) {
      const uint32_t c = run.sweep.region_component[k][j];
      if (c == kNone) continue;
      // In a sweep with splits a thigh that parts is a component split off the legs.
      if (run.sweep.owner(c, k) != legs && !run.split_off_from(c, k, a)) continue;
      const Region& region = run.planes[k].regions[j];
      if (!largest || region.area > largest->area) largest = &region;
      side_area[(region.centroid - m).dot(u) > 0] += region.area;
    }
    if (!largest) break;
    const float smaller = std::min(side_area[0], side_area[1]);
    // Thighs thicken up to the crotch: sides under half of those of a parted plane below
    // are no thighs (two scraps of a chest torn by holes or clothing rims, over legs that
    // parted lower).
    const bool parted = smaller >= kMinThighAreaRatio * std::max(side_area[0], side_area[1]) &&
                        smaller >= below.leg_area && smaller >= 0.5f * thigh;
    if (parted) thigh = std::max(thigh, smaller);
    const Loop& outline = run.planes[k].loops[largest->loops[0]];
    const float dip = parted            ? std::numeric_limits<float>::infinity()
                      : outline.gap_closed ? kTorn
                                           : pressed_dip(outline.points, below.a, below.b) / run.stature;
    torn = std::isnan(dip) ? torn + 1 : 0;
    if (torn > max_torn) break;
    if (dip >= kPressedDip) {  // deep or parted: confirms the shallow planes before it
      pending = 0;
    } else if (pending > 0 || !std::isnan(dip)) {  // a torn plane starts no shallow stretch
      ++pending;
    }
    dips.push_back(dip);
    if (pending > max_torn) break;
  }
  dips.resize(dips.size() - pending);
  out.end = join + static_cast<uint32_t>(dips.size());
  const float leg_scale = std::min(1.0f, run.planes[join].value / (kAdultKneeHeight * run.stature));
  const size_t knees = run.planes_over(leg_scale * kThighReach);
  const float min_run = run.inner ? leg_scale * kMinPressedRun : kMinPressedRun;
  if (dips.size() < run.planes_over(min_run) || out.end == run.spacing.count || dips.size() <= knees) return out;
  // Each dip of a whole pressed section the mean of those of its plane and its neighbours:
  // noise makes a dip jump by a plane.
  std::vector<float> smooth = dips;
  for (size_t i = 0; i < dips.size(); ++i) {
    if (!std::isfinite(dips[i])) continue;
    float sum = 0;
    int count = 0;
    for (size_t q = i == 0 ? 0 : i - 1; q <= std::min(i + 1, dips.size() - 1); ++q)
      if (std::isfinite(dips[q])) sum += dips[q], ++count;
    smooth[i] = sum / static_cast<float>(count);
  }
  const auto trough_below = [&](size_t end) {
    float trough = std::numeric_limits<float>::infinity();
    for (size_t i = 0; i < end; ++i)
      if (!std::isnan(smooth[i])) trough = std::min(trough, smooth[i]);
    return trough;
  };
  // A torn stretch beyond the knees hides what lies in it: a hole at the crotch, which
  // scans of pressed thighs often have there. Where no plane of the run showed the thighs
  // parted (those end at the crotch), it is the deepest where the dip just below it has not
  // faded to the run's shallowest (kPressedRise / 2 over it): the crotch's own dip fades
  // from the crotch up, pressed thighs' does not.
  size_t hole = smooth.size();
  const bool any_parted = std::any_of(smooth.begin(), smooth.end(), [](float d) { return std::isinf(d); });
  for (size_t i = std::max<size_t>(knees, 1); i < smooth.size() && hole == smooth.size() && !any_parted; ++i)
    if (std::isnan(smooth[i]) && std::isfinite(smooth[i - 1]) &&
        smooth[i - 1] >= trough_below(i - 1) + 0.5f * kPressedRise)
      hole = i, smooth[i] = std::numeric_limits<float>::infinity();
  // A parted plane lies above the knees' contact wherever it is: on short legs the thighs
  // can part and meet the crotch within kThighReach of the join.
  size_t peak = smooth.size();  // none yet
  for (size_t i = 0; i < smooth.size(); ++i)
    if ((i >= knees || std::isinf(smooth[i])) && !std::isnan(smooth[i]) &&
        (peak == smooth.size() || smooth[i] >= smooth[peak]))
      peak = i;
  if (hole != smooth.size() && peak == hole) {
    out.crotch = join + static_cast<uint32_t>(hole);  // crotch_within_hole reads into it
  } else if (peak != smooth.size() && trough_below(peak) <= smooth[peak] - kPressedRise) {
    out.crotch = join + static_cast<uint32_t>(peak) + 1;
  } else if (!any_parted) {
    // No deeper dip beyond the knees (short legs: the knees' own dip fades all the way up
    // their thighs), but the run ends in a torn stretch with the groove still pressed below
    // it (kPressedDip), beyond the knees' reach: a hole at the crotch, over which only the
    // pelvis's faint dip went on (shallow planes, dropped from the run; or a fading tail of
    // them over kPressedDip, kPelvisDipOverHole at most, kept).
    const size_t shallow_tail = run.planes_over(kPelvisDipOverHole);
    size_t tail = 0;
    while (tail < shallow_tail && tail < smooth.size() && !std::isnan(smooth[smooth.size() - 1 - tail])) ++tail;
    const size_t torn_to = smooth.size() - tail;
    size_t torn_from = torn_to;
    while (torn_from > 0 && std::isnan(smooth[torn_from - 1])) --torn_from;
    bool fades_over = torn_from > 0;
    for (size_t i = torn_to; i < smooth.size() && fades_over; ++i)
      fades_over = smooth[i] < smooth[torn_from - 1] && (i == torn_to || smooth[i] <= smooth[i - 1]);
    if (torn_from < torn_to && fades_over && torn_from >= std::max<size_t>(knees, 1) &&
        smooth[torn_from - 1] >= kPressedDip)
      out.crotch = join + static_cast<uint32_t>(torn_from);
  }
  return out;
}

VerticalReading read_vertical(const SweepRun& run, const SegmentationOptions& opt) {
  VerticalReading r;
  const uint32_t n = run.spacing.count;
  const auto planes_for = [&](float fraction) { return static_cast<uint32_t>(std::ceil(fraction * n)); };
  const uint32_t persistent = std::max<uint32_t>(2, planes_for(opt.min_persistence));
  const auto& comps = run.sweep.components;

  std::vector<uint32_t> feet;
  for (uint32_t c = 0; c < comps.size(); ++c)
    if (comps[c].birth_plane < planes_for(0.2f) && run.lifetime(c) >= persistent) feet.push_back(c);
  // Supports stand on the floor: a cartoon's long arms hang to 15 % of the stature, and
  // with the knees together a shin alone is no larger than a forearm.
  if (!feet.empty()) {
    uint32_t lowest = kNone;
    for (uint32_t c : feet) lowest = std::min(lowest, comps[c].birth_plane);
    std::erase_if(feet, [&](uint32_t c) { return comps[c].birth_plane > lowest + planes_for(kSupportBand); });
  }
  std::sort(feet.begin(), feet.end(), [&](uint32_t a, uint32_t b) { return comps[a].volume > comps[b].volume; });
  if (feet.size() < 2) {
    r.problem = "the slices show one cross-section at the floor, not two legs";
    r.garment_possible = true;
    return r;
  }
  // A third support as large as a leg: not a biped.
  if (feet.size() > 2 && comps[feet[2]].volume > 0.5 * comps[feet[1]].volume) {
    r.problem = "the slices show " + std::to_string(feet.size()) + " separate supports at the floor, not two legs";
    return r;
  }
  const uint32_t a = feet[0], b = feet[1];
  if (side_of(comps[a].birth_centroid.x()) == side_of(comps[b].birth_centroid.x())) {
    r.problem = "both supports at the floor lie on one side of the body's mirror plane";
    return r;
  }
  r.leg[side_of(comps[a].birth_centroid.x())] = a;
  r.leg[side_of(comps[b].birth_centroid.x())] = b;
  r.legs_join_plane = run.join_plane(a, b);
  const TwoThighs thighs = crotch_over_pressed_thighs(run, a, b, r.legs_join_plane);
  r.thighs_pressed = thighs.crotch != kNone;
  r.crotch_plane = crotch_within_hole(run, a, b, r.thighs_pressed ? thighs.crotch : r.legs_join_plane,
                                      static_cast<uint32_t>(std::ceil(0.5f * opt.sections.max_hole * n)),
                                      r.thighs_pressed);
  const float height = r.crotch_height(n);
  if (height < opt.min_crotch || height > opt.max_crotch) {
    r.problem = "the legs merge at " + std::to_string(static_cast<int>(std::lround(100 * height))) +
                " % of the stature, outside the plausible " +
                std::to_string(static_cast<int>(std::lround(100 * opt.min_crotch))) + "-" +
                std::to_string(static_cast<int>(std::lround(100 * opt.max_crotch))) + " %";
    r.garment_possible = true;
    return r;
  }
  // Legs that meet as two loops inside a third (a skirt or coat hanging around them) have
  // not met at the crotch but at the garment's hem. Pressed thighs go on up to it. Not
  // asked again inside the garment (the inner shells): the loops left around the legs
  // there are clothes overlapping the skin, round the hips and the hands resting on them,
  // 1.6-2.8 times the section they hold (measured 2026-12-25 on 12 bodies with skirts,
  // hands on their thighs and knees or thighs pressed together), as a skirt's hem round
  // pressed thighs is (2.2-2.9).
  const uint32_t hem =
      r.thighs_pressed || thighs.end == kNone || thighs.end < r.crotch_plane ? 0 : thighs.end - r.crotch_plane;
  if (!run.inner &&
      legs_enclosed(run, a, b, r.legs_join_plane, r.crotch_plane, std::max(run.planes_over(kThighReach), hem))) {
    r.problem = "the legs meet at " + std::to_string(static_cast<int>(std::lround(100 * height))) +
                " % of the stature inside an enclosing shell";
    r.garment_possible = true;
    return r;
  }
  // Arms: long-lived components that join the trunk above the crotch, born off the mirror
  // plane (an arm hangs beside the body; a ponytail or a braid down the back hangs behind
  // it), reaching kMinArmReach times the cosine of their slant below the armpit. An arm
  // that split off above a contact lives from its piece below the contact on
  // (piece_below_contact), but must persist itself (a hole near the armpit splits off
  // crumbs of a plane or two). Per side, of those that do not hang from above another's
  // top (a pigtail beside the head hangs above the armpit), the one that joins last (its
  // fingers joined it before).
  struct Candidate {
    uint32_t arm, piece, lowest;
    std::optional<float> slant;
  };
  std::vector<Candidate> candidates[2];
  const uint32_t arm_planes = std::max<uint32_t>(persistent, planes_for(opt.min_arm_length));
  for (uint32_t c = 0; c < comps.size(); ++c) {
    const SweepComponent& comp = comps[c];
    if (c == a || c == b || comp.merge_plane == kNone || comp.merge_plane <= r.crotch_plane ||
        std::abs(comp.birth_centroid.x()) <= kUnlinkedOffCentre * run.stature || run.lifetime(c) < persistent ||
        run.sweep.owner(comp.merged_into, comp.merge_plane) != run.sweep.owner(a, comp.merge_plane))
      continue;
    const uint32_t piece = piece_below_contact(run, c);
    const uint32_t lowest = comps[piece != kNone ? piece : c].birth_plane;
    const std::optional<float> slant = upper_arm_degrees(run, c);
    const float reach = static_cast<float>(comp.merge_plane - lowest) * run.spacing.step;
    if (slant && reach < kMinArmReach * run.stature * std::cos(*slant * std::numbers::pi_v<float> / 180.0f)) continue;
    if (comp.merge_plane - lowest >= arm_planes)
      candidates[side_of(comp.birth_centroid.x())].push_back({c, piece, lowest, slant});
  }
  for (int side : {kLeft, kRight})
    for (const Candidate& c : candidates[side]) {
      const bool hangs_above = std::any_of(candidates[side].begin(), candidates[side].end(), [&](const Candidate& o) {
        return comps[o.arm].merge_plane < c.lowest;
      });
      if (!hangs_above && (r.arm[side] == kNone || comps[c.arm].merge_plane > comps[r.arm[side]].merge_plane))
        r.arm[side] = c.arm, r.hand[side] = c.piece, r.slant[side] = c.slant;
    }
  return r;
}

// Two arms' slants (upper_arm_degrees) this close are one symmetric pose's: their mean
// decides for both. An asymmetric pose (one arm hanging, one raised) differs by more.
constexpr float kMirroredArmsDegrees = 10.0f;

// Mirrored hanging arms leave the trunk at one height, give or take a shrug (measured
// 2026-12-25 over 614 bodies of 26 sets and archives and the real models: at most 0.04 of
// the stature apart, 0.02 for 99 %). An armpit this much lower than its twin's was cut
// where an upper arm pressed along the chest leaves it, at an elbow resting on the waist
// (0.13 lower on the two such bodies found).
constexpr float kMaxArmpitSkew = 0.06f;

// Distance from the mirror plane of arm component c's inner edge on the highest plane
// below its armpit where it has a section: the armpit crease, where the horizontal cut
// found the arm free of the trunk.
float arm_inner_x(const SweepRun& run, uint32_t c) {
  const SweepComponent& arm = run.sweep.components[c];
  float inner = std::numeric_limits<float>::infinity();
  for (uint32_t k = arm.merge_plane; k-- > arm.birth_plane && inner == std::numeric_limits<float>::infinity();)
    run.for_family(k, run.sweep.owner(c, k), [&](const Region& r) {
      inner = std::min(inner, r.lo.x() > 0 ? r.lo.x() : r.hi.x() < 0 ? -r.hi.x() : 0.0f);
    });
  return inner;
}

// The arm's underside on a lateral plane `out` from the mirror plane on the arm's side,
// the lowest of it there and on every plane between there and the shoulder boundary.
struct UndersideSample {
  float out = 0, z = 0;
};

struct LateralBoundary {
  float x = 0;          // canonical x of the shoulder boundary plane
  float underside = 0;  // height of the arm's underside just outside it
  // Outward from the boundary, past the kUndersidePlanes next to it (which can hold the
  // trunk's flank): an arm held below horizontal hangs lower towards the hand.
  std::vector<UndersideSample> outward;
};

// Planes past the hand before the lateral sweep tests for the trunk's jump in area.
constexpr size_t kMinArmPlanes = 3;
// The arm's underside is its lowest point on the plane just outside the boundary, unless
// that lies more than kUndersideJump (fraction of stature, about an arm's radius) from the
// median of the last kUndersidePlanes planes: then that plane's arm region took in a loop
// of a clothing shell or a torn armpit hanging below the arm (seen 0.1 H low), or lost its
// lower side to a hole, and the median stands. Five planes, since the last two can both
// be wrong: across a hole in the armpit, the trunk's flank joins the arm's section on them
// (seen down to the hip, 0.13 H low). The median itself is not the underside: towards the
// trunk the arm flares into the armpit, and the last plane reaches about 1 % of stature
// lower.
constexpr uint32_t kUndersidePlanes = 5;
constexpr float kUndersideJump = 0.03f;

// Lateral sweep from one side's extreme inward: the plane where the hand's component is
// joined by a part of the body born well after it (not a finger) is the shoulder
// boundary.
std::optional<LateralBoundary> lateral_boundary(const Mesh& mesh, const LevelSetEngine& engine, int side, float stature,
                                                const SegmentationOptions& opt) {
  const Vec3 dir = side == kRight ? Vec3(-Vec3::UnitX()) : Vec3(Vec3::UnitX());
  const SweepRun run = sweep_along(mesh, engine, dir, opt.lateral_planes, stature, opt.sections);
  const auto& comps = run.sweep.components;
  if (comps.empty()) return std::nullopt;
  uint32_t hand = 0;
  for (uint32_t c = 1; c < comps.size(); ++c)
    if (comps[c].birth_plane < comps[hand].birth_plane) hand = c;
  const float arm_span = opt.min_arm_length * stature / run.spacing.step;
  const float hand_span = opt.lateral_hand_length * stature / run.spacing.step;
  const float e2z = PlaneBasis::for_direction(dir).e2.z();
  // The arm ends at the plane where a part of the body born well after the hand (not a
  // finger) joins it, or where its cross-section jumps to several times the median it had
  // past the hand (the trunk's side reached without a merge event), or where it stops.
  // The median, not the largest so far: where the trunk's side is reached over two or
  // three planes (clothes over the shoulder, a trunk widest at the armpit), each plane
  // grows by less than the jump, and the largest-so-far grows along with it.
  std::vector<float> arm_areas;  // past the hand
  for (uint32_t k = comps[hand].birth_plane + 1; k < run.spacing.count; ++k) {
    const uint32_t family = run.sweep.owner(hand, k), before = run.sweep.owner(hand, k - 1);
    const bool past_hand = static_cast<float>(k - comps[hand].birth_plane) >= arm_span;
    bool joined = false;
    for (uint32_t c = 0; c < comps.size() && !joined; ++c)
      joined = comps[c].birth_plane < k && run.sweep.owner(c, k) == family && run.sweep.owner(c, k - 1) != before &&
               static_cast<float>(comps[c].birth_plane - comps[hand].birth_plane) >= hand_span;
    const float area = run.family_area(k, family);
    bool jumped = false;
    if (arm_areas.size() >= kMinArmPlanes) {
      std::vector<float> sorted = arm_areas;
      std::nth_element(sorted.begin(), sorted.begin() + static_cast<long>(sorted.size() / 2), sorted.end());
      jumped = area > opt.trunk_area_jump * sorted[sorted.size() / 2];
    }
    // An arm whose cross-sections stop past the hand ran into a hole at the armpit too
    // large to bridge: it ends there.
    const bool ended = past_hand && area == 0;
    if (!joined && !jumped && !ended) {
      if (past_hand) arm_areas.push_back(area);
      continue;
    }
    // The arm's regions on the planes before (in-plane axes (y, z) for x slices). The
    // sweep runs inward, so a plane's value is minus its distance from the mirror plane.
    std::vector<float> lows;
    LateralBoundary out{side == kRight ? -run.spacing.value(k) : run.spacing.value(k), 0, {}};
    for (uint32_t i = k - 1; i > comps[hand].birth_plane; --i) {
      float low = std::numeric_limits<float>::infinity();
      // e2 is +z or -z depending on the sweep's direction.
      run.for_family(i, run.sweep.owner(hand, i),
                     [&](const Region& r) { low = std::min({low, r.lo.y() * e2z, r.hi.y() * e2z}); });
      if (low == std::numeric_limits<float>::infinity()) continue;
      if (lows.size() < kUndersidePlanes) {
        lows.push_back(low);
      } else {
        out.outward.push_back({-run.spacing.value(i), out.outward.empty() ? low : std::min(low, out.outward.back().z)});
      }
    }
    if (lows.empty()) return std::nullopt;
    const float last = lows.front();
    std::nth_element(lows.begin(), lows.begin() + static_cast<long>(lows.size() / 2), lows.end());
    const float median = lows[lows.size() / 2];
    out.underside = std::abs(last - median) > kUndersideJump * stature ? median : last;
    return out;
  }
  return std::nullopt;
}

// Labels every vertex from the regions of the planes: the triangles a region's loops run
// through give their vertices its part (the nearest plane wins); the rest take the part of
// a labelled mesh neighbour, round by round.
void label_from_regions(const Mesh& mesh, const Csr& adjacency, const SweepRun& run,
                        const std::vector<std::vector<uint8_t>>& region_part, std::vector<uint8_t>& part) {
  const uint32_t nv = mesh.vertex_count();
  std::vector<float> best(nv, std::numeric_limits<float>::infinity());
  part.assign(nv, kNoPart);
  for (uint32_t k = 0; k < run.planes.size(); ++k) {
    const PlaneSection& plane = run.planes[k];
    for (size_t j = 0; j < plane.regions.size(); ++j) {
      const uint8_t p = region_part[k][j];
      if (p == kNoPart) continue;
      for (uint32_t l : plane.regions[j].loops)
        for (uint32_t t : plane.loops[l].triangles)
          for (uint32_t v : mesh.triangles[t]) {
            const float d = std::abs(mesh.positions[v].z() - plane.value);
            if (d < best[v]) best[v] = d, part[v] = p;
          }
    }
  }
  std::vector<uint8_t> next = part;
  for (bool changed = true; changed;) {
    std::atomic<bool> any{false};
    tbb::parallel_for(uint32_t(0), nv, [&](uint32_t v) {
      if (part[v] != kNoPart) return;
      for (uint32_t u : adjacency.row(v))
        if (part[u] != kNoPart) {
          next[v] = part[u];
          any.store(true, std::memory_order_relaxed);
          return;
        }
    });
    changed = any.load();
    part = next;
  }
}

uint32_t extreme_vertex(const Mesh& mesh, const std::vector<uint8_t>& part, Part p, const Vec3& direction) {
  uint32_t best = kNone;
  float best_value = -std::numeric_limits<float>::infinity();
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
    if (part[v] == static_cast<uint8_t>(p)) {
      const float s = direction.dot(mesh.positions[v]);
      if (s > best_value) best_value = s, best = v;
    }
  return best;
}

// The toe: the foremost vertex of a leg within 4 % of the stature of its sole.
uint32_t foot_tip(const Mesh& mesh, const std::vector<uint8_t>& part, Part leg, float sole, float stature) {
  uint32_t best = kNone;
  for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
    if (part[v] == static_cast<uint8_t>(leg) && mesh.positions[v].z() < sole + 0.04f * stature &&
        (best == kNone || mesh.positions[v].y() > mesh.positions[best].y()))
      best = v;
  return best;
}

// Whether a and b (of two sweeps of the same planes) are one piece of the body.
bool same_piece(const SweepComponent& a, const SweepComponent& b) {
  return a.birth_plane == b.birth_plane && a.merge_plane == b.merge_plane && a.birth_centroid == b.birth_centroid;
}

// Arms that touch the body below the armpit (a hand resting on a thigh, an elbow on the
// waist). Above the contact the arm's section stays in the touched part's component, so the
// slices see no arm (hand on a thigh) or only its piece below the contact (elbow on the
// waist: the armpit read at the elbow). (Legs that touch below the crotch the first
// reading's crotch_over_pressed_thighs reads.) The planes are swept again with splits
// (SweepOptions::splits), and that reading is returned, with run.sweep and its options left
// as its own, where both read the legs and it finds on a side a new arm that hangs
// (kMinHangingArmSpan) and takes in the first's arm there, if any, and neither side's arms
// contradict the first's (the same arm or none in both, or such a new arm). Otherwise
// nullopt, and run.sweep and its options as they were.
std::optional<VerticalReading> read_touching_limbs(SweepRun& run, const VerticalReading& plain,
                                                   const SegmentationOptions& opt) {
  const SweepOptions plain_options = run.sweep_options;
  run.sweep_options.splits = true;
  Sweep first = std::exchange(run.sweep, sweep_components(run.planes, run.spacing.step, run.sweep_options));
  const VerticalReading split = read_vertical(run, opt);
  const auto& comps = run.sweep.components;
  // Short legs, short arms (kMinHangingArmSpan).
  const uint32_t min_span = run.planes_over(
      kMinHangingArmSpan * std::min(1.0f, split.crotch_height(run.spacing.count) / opt.proportional_crotch));
  bool explains = plain.crotch_ok() && split.crotch_ok();
  bool more = false;
  for (int side : {kLeft, kRight}) {
    if (!explains) break;
    const uint32_t was = plain.arm[side], arm = split.arm[side], piece = split.hand[side];
    if (was == kNone && arm == kNone) continue;
    if (was != kNone && arm != kNone && same_piece(first.components[was], comps[arm])) continue;
    // The split arm must take in the first's: as its piece below the contact (an elbow on
    // the waist), or as its part above a hole that the first sweep could not bridge (the
    // arm's sections there were the touched part's component; the armpit may come a plane
    // or two apart, where the splits change which sections merge first).
    const auto takes_in = [&](const SweepComponent& w) {
      const uint32_t m = comps[arm].merge_plane;
      return (piece != kNone && same_piece(w, comps[piece])) ||
             (w.merge_plane + 2 >= m && w.merge_plane <= m + 2 && w.birth_plane > comps[arm].birth_plane);
    };
    const bool touching = arm != kNone &&
                          comps[arm].merge_plane - comps[piece != kNone ? piece : arm].birth_plane >= min_span &&
                          (was == kNone || takes_in(first.components[was]));
    explains = explains && touching;
    more = more || touching;
  }
  if (explains && more) return split;
  run.sweep = std::move(first);
  run.sweep_options = plain_options;
  return std::nullopt;
}

// The planes over which an arm's piece below a contact and the part it touches share one
// region (read_touching_limbs), which the regions give whole to the touched part. There each
// vertex goes to the surface it lies nearer to, each taken as a round section of its own
// area round its centroid, interpolated between the planes just below and just above.
struct Contact {
  float z0 = 0, z1 = 0;  // heights of the planes below and above
  SweepRun::RoundSection arm0, arm1, touched0, touched1;
  uint8_t arm = kNoPart, leg = kNoPart;  // the arm's part, and its side's leg

  static std::optional<Contact> of(const SweepRun& run, const VerticalReading& reading, int side) {
    const uint32_t piece = reading.hand[side], a = reading.arm[side];
    if (piece == kNone) return std::nullopt;
    const SweepComponent& below = run.sweep.components[piece];
    const SweepComponent& above = run.sweep.components[a];
    const uint32_t k0 = run.last_section_plane(piece), k1 = above.birth_plane;
    Contact c;
    c.z0 = run.spacing.value(k0), c.z1 = run.spacing.value(k1);
    c.arm0 = run.family_section(k0, piece), c.arm1 = run.family_section(k1, a);
    const uint32_t touched = run.sweep.owner(piece, below.merge_plane);
    c.touched0 = run.family_section(k0, touched);
    c.touched1 = run.family_section(k1, run.sweep.owner(touched, k1));
    c.arm = static_cast<uint8_t>(arm_part(side));
    c.leg = static_cast<uint8_t>(leg_part(side));
    return c;
  }
  // Whether p, labelled `label` (the touched part's: that side's leg or the torso) and
  // between the planes, lies nearer to the arm's surface than to the touched part's.
  bool takes(const Vec3& p, uint8_t label) const {
    if ((label != leg && label != static_cast<uint8_t>(Part::Torso)) || !(p.z() > z0 && p.z() < z1)) return false;
    const float t = (p.z() - z0) / (z1 - z0);
    const Vec2 q(p.x(), p.y());
    const auto gap = [&](const SweepRun::RoundSection& a, const SweepRun::RoundSection& b) {
      return (q - ((1 - t) * a.centre + t * b.centre)).norm() - ((1 - t) * a.radius + t * b.radius);
    };
    return gap(arm0, arm1) < gap(touched0, touched1);
  }
};

}  // namespace

Segmentation segment_body(const Mesh& mesh, float stature, const LevelSetEngine& engine,
                          const SegmentationOptions& opt) {
  return segment_body(mesh, vertex_adjacency(mesh), stature, engine, opt);
}

Segmentation segment_body(const Mesh& mesh, const Csr& adjacency, float stature, const LevelSetEngine& engine,
                          const SegmentationOptions& opt) {
  if (mesh.triangles.empty()) throw NotHumanoidError("segmentation", "the mesh has no triangles");
  Segmentation seg;
  float floor = std::numeric_limits<float>::infinity();
  for (const Vec3& p : mesh.positions) floor = std::min(floor, p.z());

  SweepRun run = sweep_along(mesh, engine, Vec3::UnitZ(), opt.planes, stature, opt.sections);
  VerticalReading reading = read_vertical(run, opt);
  seg.crotch_source = "slices";
  const auto read_touching = [&] {
    std::optional<VerticalReading> touching = read_touching_limbs(run, reading, opt);
    if (!touching) return;
    for (int side : {kLeft, kRight})
      if (touching->hand[side] != kNone ||
          (touching->arm[side] != kNone && run.sweep.components[touching->arm[side]].split_from != kNone)) {
        seg.warnings.push_back("an arm touches the body below its armpit (a hand on a thigh, an elbow on the "
                               "waist?): it was read from where it parts from the body; check preview.svg");
        break;
      }
    reading = *touching;
  };
  read_touching();
  if (!reading.crotch_ok()) {
    // Maybe a skirt or coat: look for the legs inside it.
    CrossSectionOptions inner = opt.sections;
    inner.inner = true;
    inner.inner_below = floor + opt.max_crotch * stature;
    SweepRun inner_run = sweep_along(mesh, engine, Vec3::UnitZ(), opt.planes, stature, inner);
    VerticalReading inner_reading = read_vertical(inner_run, opt);
    if (inner_reading.crotch_ok()) {
      seg.warnings.push_back("the legs are hidden by an outer shell (skirt or coat): they were found inside it");
      seg.crotch_source = "inner shell";
      run = std::move(inner_run);
      reading = inner_reading;
      read_touching();
    }
  }
  if (reading.thighs_pressed && reading.crotch_ok())
    seg.warnings.push_back("the legs touch below the crotch (knees or thighs pressed together): the crotch was read "
                           "where their section stops showing two thighs; check preview.svg");
  const uint32_t n = run.spacing.count;
  if (reading.crotch_ok()) {
    seg.crotch_z = run.spacing.value(reading.crotch_plane);
  } else if (opt.hip_height) {
    // The crotch sits about 5 % of stature below the hip joints.
    seg.crotch_z = floor + (*opt.hip_height - 0.05f) * stature;
    seg.crotch_source = "hip height";
    seg.warnings.push_back(reading.problem + ": legs split below the given hip height");
  } else if (reading.garment_possible) {
    // A skirt or coat may hide the crotch; a sphere or box has no arms either, which
    // the arm search below catches.
    seg.crotch_z = floor + opt.proportional_crotch * stature;
    seg.crotch_source = "proportions";
    seg.warnings.push_back(reading.problem +
                           " (a skirt or long coat hides the crotch?): hip height estimated from proportions; "
                           "pass --hip-height to fix");
  } else {
    throw NotHumanoidError("segmentation", reading.problem);
  }
  const uint32_t crotch_plane = run.plane_of(seg.crotch_z);

  // Arms: vertical where the sweep found them and they hang below raised_arm_degrees;
  // the shoulder boundary from the lateral sweep otherwise. Two arms within
  // kMirroredArmsDegrees of each other are held alike (a symmetric pose): their mean slant
  // decides for both, so that noise near the gate does not cut them two ways.
  const bool sliced[2] = {reading.crotch_ok() && reading.arm[kLeft] != kNone,
                          reading.crotch_ok() && reading.arm[kRight] != kNone};
  std::optional<float> slant[2];
  for (int side : {kLeft, kRight})
    if (sliced[side]) {
      slant[side] = reading.slant[side];
      if (slant[side]) seg.arm_degrees[side] = *slant[side];
    }
  const bool mirrored =
      slant[kLeft] && slant[kRight] && std::abs(*slant[kLeft] - *slant[kRight]) < kMirroredArmsDegrees;
  if (mirrored) slant[kLeft] = slant[kRight] = 0.5f * (*slant[kLeft] + *slant[kRight]);
  bool refused[2] = {false, false};
  std::vector<UndersideSample> outward_underside[2];  // lateral arms'
  for (int side : {kLeft, kRight}) {
    if (sliced[side]) {
      seg.armpit_z[side] = run.spacing.value(run.sweep.components[reading.arm[side]].merge_plane);
      seg.arm_method[side] = ArmMethod::Vertical;
      if (!slant[side] || *slant[side] <= opt.raised_arm_degrees) continue;
    }
    std::optional<LateralBoundary> boundary = lateral_boundary(mesh, engine, side, stature, opt);
    // A raised arm's shoulder lies medial of its armpit crease; a lateral boundary out
    // beyond it ended early (at a hole, a cuff): refused, as if there were none (the cut
    // stays, unless its twin lends its boundary below).
    if (sliced[side] && (!boundary || std::abs(boundary->x) > arm_inner_x(run, reading.arm[side]))) {
      refused[side] = true;
      continue;
    }
    if (!boundary)
      throw NotHumanoidError("segmentation", std::string("no ") + (side == kLeft ? "left" : "right") +
                                                 " arm: neither horizontal nor lateral slices cut one off the trunk");
    seg.arm_method[side] = sliced[side] ? ArmMethod::Raised : ArmMethod::Lateral;
    seg.shoulder_boundary_x[side] = boundary->x;
    if (!sliced[side]) {
      seg.armpit_z[side] = boundary->underside;
      outward_underside[side] = std::move(boundary->outward);
    }
  }
  // A raised arm whose own boundary was refused takes its mirrored twin's, reflected in
  // the mirror plane (x = 0), where that lies medial of its own armpit crease.
  for (int side : {kLeft, kRight}) {
    const int other = 1 - side;
    if (refused[side] && mirrored && seg.arm_method[other] == ArmMethod::Raised &&
        std::abs(seg.shoulder_boundary_x[other]) <= arm_inner_x(run, reading.arm[side])) {
      seg.arm_method[side] = ArmMethod::Raised;
      seg.shoulder_boundary_x[side] = -seg.shoulder_boundary_x[other];
    }
  }

  // An armpit kMaxArmpitSkew below its mirrored twin's takes the twin's height: the
  // shoulder then sits over the arm's top, not at the elbow.
  if (mirrored && seg.arm_method[kLeft] == ArmMethod::Vertical && seg.arm_method[kRight] == ArmMethod::Vertical) {
    const float top = std::max(seg.armpit_z[kLeft], seg.armpit_z[kRight]);
    for (int side : {kLeft, kRight})
      if (top - seg.armpit_z[side] > kMaxArmpitSkew * stature) seg.armpit_z[side] = top;
  }

  // Where a lateral (T-pose) or raised arm is: beyond its shoulder boundary; a T-pose arm
  // down to just below its underside there (not the hips, which can reach as far out as
  // the armpit), or farther out below the underside towards the hand of an arm held below
  // horizontal (LateralBoundary::outward); a raised arm down to its horizontal cut (below
  // it the cut arm's regions hold it, and the chest's side beyond the boundary stays
  // torso).
  auto lateral_arm = [&](float x, float z) -> std::optional<int> {
    for (int side : {kLeft, kRight}) {
      if (seg.arm_method[side] == ArmMethod::Vertical) continue;
      const float out = side == kRight ? x : -x;  // distance from the mirror plane on the arm's side
      if (!(out > (side == kRight ? seg.shoulder_boundary_x[side] : -seg.shoulder_boundary_x[side]))) continue;
      float lowest = seg.armpit_z[side] - 0.5f * run.spacing.step;
      if (seg.arm_method[side] == ArmMethod::Lateral) {
        const std::vector<UndersideSample>& under = outward_underside[side];
        // The last sample at or inside x (the samples run outward).
        const auto past =
            std::partition_point(under.begin(), under.end(), [&](const UndersideSample& u) { return u.out <= out; });
        lowest = std::min(seg.armpit_z[side], past == under.begin() ? seg.armpit_z[side] : std::prev(past)->z) -
                 opt.armpit_margin * stature;
      }
      if (z > lowest) return side;
    }
    return std::nullopt;
  };

  // Part of every kept region. A component the sweep did not link to the legs is body when
  // it starts near the mirror plane, or where its region lies there (a head above a
  // shoulder level torn by holes and clothing seams: torso, even when the pieces of a torn
  // shoulder it merged with started off to the side), or where the lateral sweep found an
  // arm (planes along a T-pose arm in clothing shells can lose the trunk's section, and
  // the arm's regions are left unlinked); off to the side it is something else (a prop, a
  // loose shell) and gets no part.
  const auto& comps = run.sweep.components;
  uint32_t body = kNone;  // the component the legs end up in
  if (reading.crotch_ok()) body = run.last_owner(reading.leg[kLeft]);
  std::vector<std::vector<uint8_t>> region_part(n);
  for (uint32_t k = 0; k < n; ++k) {
    const PlaneSection& plane = run.planes[k];
    region_part[k].assign(plane.regions.size(), kNoPart);
    for (size_t j = 0; j < plane.regions.size(); ++j) {
      const uint32_t c = run.sweep.region_component[k][j];
      if (c == kNone) continue;
      const uint32_t owner = run.sweep.owner(c, k);
      if (body != kNone && run.last_owner(c) != body &&
          std::abs(comps[owner].birth_centroid.x()) > kUnlinkedOffCentre * stature &&
          std::abs(plane.regions[j].centroid.x()) > kUnlinkedOffCentre * stature &&
          !lateral_arm(plane.regions[j].centroid.x(), plane.value))
        continue;
      uint8_t p = static_cast<uint8_t>(Part::Torso);
      for (int side : {kLeft, kRight}) {
        // (A thigh parted from the other above a contact split off the legs, in a sweep with
        // splits; a leg's label above the join is split at the mirror plane below.)
        if (reading.crotch_ok() && k < crotch_plane &&
            (owner == run.sweep.owner(reading.leg[side], k) || run.split_off_from(c, k, reading.leg[side])))
          p = static_cast<uint8_t>(leg_part(side));
        if (seg.arm_method[side] == ArmMethod::Lateral) continue;
        for (uint32_t piece : {reading.arm[side], reading.hand[side]})
          if (piece != kNone && owner == run.sweep.owner(piece, k) && k < comps[piece].merge_plane)
            p = static_cast<uint8_t>(arm_part(side));
      }
      if (!reading.crotch_ok() && k < crotch_plane) p = static_cast<uint8_t>(leg_part(side_of(plane.regions[j].centroid.x())));
      region_part[k][j] = p;
    }
  }
  label_from_regions(mesh, adjacency, run, region_part, seg.vertex_part);
  // Legs in one region below the crotch, where a hole there moved the crotch above the
  // sweep's join (crotch_within_hole): from the join up, split at the mirror plane.
  const float legs_split_z = reading.crotch_ok() && reading.legs_join_plane < crotch_plane
                                 ? run.spacing.value(reading.legs_join_plane) - 0.5f * run.spacing.step
                                 : std::numeric_limits<float>::infinity();
  const std::optional<Contact> contact[2] = {Contact::of(run, reading, kLeft), Contact::of(run, reading, kRight)};
  // Legs hidden in one region (proportions or hip height): split at the mirror plane.
  // Lateral arms: the trunk where the arm is. Contacts: the arm's side of them.
  tbb::parallel_for(uint32_t(0), mesh.vertex_count(), [&](uint32_t v) {
    const Vec3& p = mesh.positions[v];
    uint8_t& label = seg.vertex_part[v];
    if (label == kNoPart) return;
    // The legs split before the contacts: a hand resting on its thigh at the legs' join is
    // its own side's leg only after the split.
    if (p.z() >= legs_split_z && (label == static_cast<uint8_t>(Part::LeftLeg) || label == static_cast<uint8_t>(Part::RightLeg)))
      label = static_cast<uint8_t>(leg_part(side_of(p.x())));
    for (const std::optional<Contact>& c : contact)
      if (c && c->takes(p, label)) label = c->arm;
    if (!reading.crotch_ok() && p.z() < seg.crotch_z) label = static_cast<uint8_t>(leg_part(side_of(p.x())));
    if (label == static_cast<uint8_t>(Part::Torso))
      if (const std::optional<int> side = lateral_arm(p.x(), p.z())) label = static_cast<uint8_t>(arm_part(*side));
  });

  // End points.
  for (int side : {kLeft, kRight}) {
    const Vec3 outward = side == kRight ? Vec3(Vec3::UnitX()) : Vec3(-Vec3::UnitX());
    const Vec3 tip_dir = seg.arm_method[side] == ArmMethod::Lateral ? outward : Vec3(-Vec3::UnitZ());
    seg.hand_tip[side] = extreme_vertex(mesh, seg.vertex_part, arm_part(side), tip_dir);
    const uint32_t sole = extreme_vertex(mesh, seg.vertex_part, leg_part(side), -Vec3::UnitZ());
    seg.sole_z[side] = sole == kNone ? std::numeric_limits<float>::infinity() : mesh.positions[sole].z();
    seg.foot_tip[side] = foot_tip(mesh, seg.vertex_part, leg_part(side), seg.sole_z[side], stature);
    if (seg.hand_tip[side] == kNone || seg.foot_tip[side] == kNone)
      throw NotHumanoidError("segmentation", std::string("the ") + (side == kLeft ? "left" : "right") +
                                                 (seg.hand_tip[side] == kNone ? " arm" : " leg") +
                                                 " has no vertices after labelling");
  }
  seg.head_top = extreme_vertex(mesh, seg.vertex_part, Part::Torso, Vec3::UnitZ());
  if (seg.head_top == kNone) throw NotHumanoidError("segmentation", "no torso vertices after labelling");

  seg.profile.resize(n);
  for (uint32_t k = 0; k < n; ++k) {
    SlicePlaneStats& s = seg.profile[k];
    s.height = run.planes[k].value;
    s.loops = static_cast<int>(run.planes[k].loops.size());
    std::vector<const Region*> kept;
    for (const Region& r : run.planes[k].regions)
      if (r.kept) kept.push_back(&r);
    std::sort(kept.begin(), kept.end(), [](const Region* a, const Region* b) { return a->area > b->area; });
    for (const Region* r : kept) s.region_areas.push_back(r->area), s.region_centroids.push_back(r->centroid);
    s.regions = static_cast<int>(s.region_areas.size());
  }
  return seg;
}

}  // namespace bodyskel
