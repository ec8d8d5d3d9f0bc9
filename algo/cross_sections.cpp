#include "algo/cross_sections.h"

#include "algo/polylines.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <limits>
#include <numeric>

namespace bodyskel {

namespace {

constexpr int kOverlapSamples = 16;  // points of one polygon tested inside the other

void compute_metrics(Loop& loop) {
  const size_t n = loop.points.size();
  double area2 = 0, perimeter = 0, cx = 0, cy = 0;
  loop.lo = loop.hi = n ? loop.points[0] : Vec2::Zero();
  const Vec2 m = n ? loop.points[0] : Vec2::Zero();  // shoelace about a point of the loop (eq. 2's M)
  for (size_t i = 0; i < n; ++i) {
    const Vec2 a = loop.points[i] - m, b = loop.points[(i + 1) % n] - m;
    const double cross = double(a.x()) * b.y() - double(a.y()) * b.x();
    area2 += cross;
    cx += (a.x() + b.x()) * cross;
    cy += (a.y() + b.y()) * cross;
    perimeter += (b - a).norm();
    loop.lo = loop.lo.cwiseMin(loop.points[i]);
    loop.hi = loop.hi.cwiseMax(loop.points[i]);
  }
  loop.area = static_cast<float>(std::abs(area2) / 2);
  loop.perimeter = static_cast<float>(perimeter);
  loop.circularity = perimeter > 0 ? static_cast<float>(4 * M_PI * loop.area / (perimeter * perimeter)) : 0.f;
  if (std::abs(area2) > 1e-30)
    loop.centroid = m + Vec2(static_cast<float>(cx / (3 * area2)), static_cast<float>(cy / (3 * area2)));
  else
    loop.centroid = 0.5f * (loop.lo + loop.hi);
}

bool boxes_overlap(const Vec2& alo, const Vec2& ahi, const Vec2& blo, const Vec2& bhi, float margin = 0) {
  return alo.x() <= bhi.x() + margin && blo.x() <= ahi.x() + margin && alo.y() <= bhi.y() + margin &&
         blo.y() <= ahi.y() + margin;
}

// Some of a's points (or its centroid) inside b.
bool any_inside(const Loop& a, const Loop& b) {
  if (point_in_polygon(b.points, a.centroid)) return true;
  const size_t n = a.points.size(), step = std::max<size_t>(1, n / kOverlapSamples);
  for (size_t i = 0; i < n; i += step)
    if (point_in_polygon(b.points, a.points[i])) return true;
  return false;
}

bool loops_overlap(const Loop& a, const Loop& b) {
  return boxes_overlap(a.lo, a.hi, b.lo, b.hi) && (any_inside(a, b) || any_inside(b, a));
}

// b lies within a: a is an outer shell around b (skirt around legs, coat around torso).
bool contains(const Loop& a, const Loop& b) {
  if (a.area <= b.area || b.lo.x() < a.lo.x() || b.lo.y() < a.lo.y() || b.hi.x() > a.hi.x() ||
      b.hi.y() > a.hi.y())
    return false;
  const size_t n = b.points.size(), step = std::max<size_t>(1, n / kOverlapSamples);
  for (size_t i = 0; i < n; i += step)
    if (!point_in_polygon(a.points, b.points[i])) return false;
  return true;
}

struct OpenChain {
  std::vector<Vec2> points;
  std::vector<uint32_t> triangles;
  float bridged = 0;  // length of the gaps joined inside it
};

float chain_length(const std::vector<Vec2>& points) {
  float length = 0;
  for (size_t i = 1; i < points.size(); ++i) length += (points[i] - points[i - 1]).norm();
  return length;
}

// A loop at least this much of whose perimeter is bridged gaps is mostly made up, not
// the surface's: short scraps round a hole, or the zigzag where a plane runs along the rim
// of an open shell (a sleeve's end in a plane across the arm), which closed into a crumb
// that the lateral sweep took for the trunk. A limb torn by a hole still keeps most of
// its outline (the wide-hole rule of close_gaps bridges at most a fifth of it).
constexpr float kMaxBridgedFraction = 0.5f;

void close_chain(OpenChain& chain, std::vector<Loop>& out) {
  if (chain.points.size() < 3) return;
  const float closing = (chain.points.back() - chain.points.front()).norm();
  if (chain.bridged + closing >= kMaxBridgedFraction * (chain_length(chain.points) + closing)) return;
  Loop loop;
  loop.points = std::move(chain.points);
  loop.triangles = std::move(chain.triangles);
  loop.gap_closed = true;
  out.push_back(std::move(loop));
}

// The direction from *first towards the nearest of the following points at least `length`
// away from it, or the last one: a chain's direction at one of its ends, read over more
// than one mesh edge (an edge's zigzag at a hole's rim is not a direction).
template <typename It>
Vec2 direction_from(It first, It last, float length) {
  for (It p = std::next(first); p != last; ++p)
    if ((*p - *first).norm() >= length || std::next(p) == last) return (*p - *first).normalized();
  return Vec2::Zero();
}
// Out of the chain at its end, and into it at its start.
Vec2 end_direction(const std::vector<Vec2>& points, float length) {
  return -direction_from(points.rbegin(), points.rend(), length);
}
Vec2 start_direction(const std::vector<Vec2>& points, float length) {
  return direction_from(points.begin(), points.end(), length);
}

// Reverses a chain in place (its points and its triangles, which run along them).
void reverse_chain(OpenChain& chain) {
  std::reverse(chain.points.begin(), chain.points.end());
  std::reverse(chain.triangles.begin(), chain.triangles.end());
}

// The cost of bridging from `end` (leaving its chain along `out`) to `start` (entering the
// other chain along `in`): the gap, divided by how well the bridge continues both
// directions (the cosines with it, each at least kMinBridgeCos). The nearest end is often
// not the one a surface would continue to:
//  - overlapping clothing shells give two near copies of a section's arcs, whose ends lie
//    side by side: joining them is a hairpin that turns back at both ends, and the
//    section comes out as a sliver of no area;
//  - just below a saddle with a hole in it (a crotch, an armpit) each limb's section is an
//    arc open towards the other, and the two limbs' facing ends, across a gap narrower
//    than the hole, are joined with a turn of about 90 degrees at both ends.
// A gap under a tenth of `length` has no direction to judge and costs its length.
constexpr float kMinBridgeCos = 0.1f;
float bridge_cost(const Vec2& end, const Vec2& out, const Vec2& start, const Vec2& in, float length) {
  const Vec2 bridge = start - end;
  const float gap = bridge.norm();
  if (gap < 0.1f * length) return gap;
  const Vec2 along = bridge / gap;
  return gap / (std::max(kMinBridgeCos, along.dot(out)) * std::max(kMinBridgeCos, along.dot(in)));
}

// A chain that can close on itself is one section; joining it to another chain instead
// merges two sections into one, which the slices read as a crotch or an armpit. Where a
// plane passes just below such a saddle with a hole in it, the limb's own closure and a
// bridge to the trunk or the other leg cost about the same (4 and 9 % apart where measured,
// holes at an armpit and at a crotch): the closure's cost counts this much, so that a join
// must be clearly better to merge.
constexpr float kSelfClosingDiscount = 0.5f;

// An end-to-end join (the other chain reversed) counts this many times its cost. The
// slicing orients each segment by its triangle's winding, so on a consistently oriented
// mesh every section runs the same way round and joining two chains end to end makes a
// figure eight (a leg's section lost at a crotch hole). But meshes whose winding is not
// consistent need such joins, and the chains' directions (bridge_cost) judge them alike
// either way round: allowed only where no forward join was in reach, they left two of 40
// bodies with half their triangles flipped with the chest 20-28 % of stature off, at
// double cost one (2026-12-25; nearest-first joining had neither).
constexpr float kReversedJoinPenalty = 2.0f;

// Lengths of close_gaps, absolute.
struct GapClosing {
  float max_gap = 0, max_hole = 0, tangent_length = 0;
};

// Joins open chains end to end, cheapest bridge (bridge_cost) first, while the gap is under
// max_gap; a chain whose best bridge is to its own start is closed; a chain's end may be
// joined to another's end, that chain reversed (kReversedJoinPenalty). A chain left
// open whose ends are within max_hole of each other and within a quarter of its length is
// closed too (a wide hole in a big section). Other chains left open are dropped: an open
// sheet (a skirt's hem, a cape) has no inside.
void close_gaps(std::vector<OpenChain> chains, const GapClosing& opt, std::vector<Loop>& out) {
  while (!chains.empty()) {
    // The best join from the end of chain i to the start of chain j (j may be i), and the
    // best reversed one: from the end of chain i to the end of another chain j walked
    // backwards, or from the start of chain i walked backwards to the start of j.
    const size_t n = chains.size();
    std::vector<Vec2> out_dir(n), in_dir(n);
    for (size_t i = 0; i < n; ++i) {
      out_dir[i] = end_direction(chains[i].points, opt.tangent_length);
      in_dir[i] = start_direction(chains[i].points, opt.tangent_length);
    }
    float best = std::numeric_limits<float>::infinity(), best_reversed = best;
    size_t bi = SIZE_MAX, bj = SIZE_MAX, ri = SIZE_MAX, rj = SIZE_MAX;
    bool reverse_i = false;
    for (size_t i = 0; i < n; ++i) {
      const Vec2& end = chains[i].points.back();
      const Vec2& own_start = chains[i].points.front();
      for (size_t j = 0; j < n; ++j) {
        const Vec2& start = chains[j].points.front();
        const Vec2& other_end = chains[j].points.back();
        if ((end - start).norm() < opt.max_gap) {
          const float c = bridge_cost(end, out_dir[i], start, in_dir[j], opt.tangent_length) *
                          (i == j ? kSelfClosingDiscount : 1.0f);
          if (c < best) best = c, bi = i, bj = j;
        }
        if (j != i && (end - other_end).norm() < opt.max_gap) {
          const float c = bridge_cost(end, out_dir[i], other_end, -out_dir[j], opt.tangent_length);
          if (c < best_reversed) best_reversed = c, ri = i, rj = j, reverse_i = false;
        }
        if (j != i && (own_start - start).norm() < opt.max_gap) {
          const float c = bridge_cost(own_start, -in_dir[i], start, in_dir[j], opt.tangent_length);
          if (c < best_reversed) best_reversed = c, ri = i, rj = j, reverse_i = true;
        }
      }
    }
    const bool reversed = kReversedJoinPenalty * best_reversed < best;
    if (reversed) bi = ri, bj = rj;
    if (bi == SIZE_MAX) break;
    if (bi == bj) {
      close_chain(chains[bi], out);
      chains.erase(chains.begin() + static_cast<long>(bi));
      continue;
    }
    OpenChain& a = chains[bi];
    OpenChain& b = chains[bj];
    if (reversed) reverse_chain(reverse_i ? a : b);
    a.bridged += b.bridged + (b.points.front() - a.points.back()).norm();
    a.points.insert(a.points.end(), b.points.begin(), b.points.end());
    a.triangles.insert(a.triangles.end(), b.triangles.begin(), b.triangles.end());
    chains.erase(chains.begin() + static_cast<long>(bj));
  }
  for (OpenChain& chain : chains) {
    const float gap = (chain.points.back() - chain.points.front()).norm();
    if (gap <= opt.max_hole && gap <= 0.25f * chain_length(chain.points)) close_chain(chain, out);
  }
}

uint32_t find_root(std::vector<uint32_t>& parent, uint32_t x) {
  while (parent[x] != x) x = parent[x] = parent[parent[x]];
  return x;
}

void build_regions(PlaneSection& plane, float scale, const CrossSectionOptions& opt) {
  const size_t n = plane.loops.size();
  std::vector<uint8_t> dropped(n, 0);
  if (opt.inner && plane.value < opt.inner_below)
    for (size_t a = 0; a < n; ++a) {
      // An outer shell is dropped only when what it holds is more than a crumb.
      float held = 0;
      for (size_t b = 0; b < n; ++b)
        if (a != b && contains(plane.loops[a], plane.loops[b])) held += plane.loops[b].area;
      dropped[a] = held >= opt.inner_fill * plane.loops[a].area;
    }
  std::vector<uint32_t> parent(n);
  std::iota(parent.begin(), parent.end(), 0u);
  for (size_t a = 0; a < n; ++a)
    for (size_t b = a + 1; b < n; ++b)
      if (!dropped[a] && !dropped[b] && loops_overlap(plane.loops[a], plane.loops[b]))
        parent[find_root(parent, static_cast<uint32_t>(b))] = find_root(parent, static_cast<uint32_t>(a));
  std::vector<int> region_of(n, -1);
  for (size_t a = 0; a < n; ++a) {
    if (dropped[a]) continue;
    uint32_t r = find_root(parent, static_cast<uint32_t>(a));
    if (region_of[r] < 0) {
      region_of[r] = static_cast<int>(plane.regions.size());
      plane.regions.emplace_back();
    }
    plane.regions[region_of[r]].loops.push_back(static_cast<uint32_t>(a));
  }
  const float s2 = scale * scale;
  for (Region& region : plane.regions) {
    std::sort(region.loops.begin(), region.loops.end(),
              [&](uint32_t a, uint32_t b) { return plane.loops[a].area > plane.loops[b].area; });
    const Loop& big = plane.loops[region.loops[0]];
    region.area = big.area;
    region.centroid = big.centroid;
    region.lo = big.lo;
    region.hi = big.hi;
    for (uint32_t l : region.loops) {
      region.lo = region.lo.cwiseMin(plane.loops[l].lo);
      region.hi = region.hi.cwiseMax(plane.loops[l].hi);
    }
    region.kept = region.area >= opt.min_area * s2 &&
                  !(big.circularity < opt.min_circularity && region.area < opt.small_region_area * s2);
  }
}

}  // namespace

int PlaneSection::kept_regions() const {
  return static_cast<int>(std::count_if(regions.begin(), regions.end(), [](const Region& r) { return r.kept; }));
}

PlaneBasis PlaneBasis::for_direction(const Vec3& dir) {
  const Vec3 d = dir.normalized();
  // Keep canonical axes where they fit: z slices map to (x, y), x slices to (y, z), and
  // any other direction (y slices) gets x as its first axis.
  const Vec3 hint = std::abs(d.z()) > 0.9f || std::abs(d.x()) < 0.9f ? Vec3::UnitX() : Vec3::UnitY();
  PlaneBasis b;
  b.e1 = (hint - hint.dot(d) * d).normalized();
  b.e2 = d.cross(b.e1);
  return b;
}

bool point_in_polygon(const std::vector<Vec2>& poly, const Vec2& q) {
  bool inside = false;
  const size_t n = poly.size();
  for (size_t i = 0, j = n - 1; i < n; j = i++) {
    const Vec2& a = poly[i];
    const Vec2& b = poly[j];
    if ((a.y() > q.y()) != (b.y() > q.y()) &&
        q.x() < (b.x() - a.x()) * (q.y() - a.y()) / (b.y() - a.y()) + a.x())
      inside = !inside;
  }
  return inside;
}

std::vector<PlaneSection> build_cross_sections(const LevelSets& sets, const PlaneBasis& basis, float scale,
                                               const CrossSectionOptions& opt) {
  const std::vector<std::vector<Polyline>> polylines = chain_polylines(sets);
  std::vector<PlaneSection> planes(sets.spacing.count);
  tbb::parallel_for(uint32_t(0), sets.spacing.count, [&](uint32_t k) {
    PlaneSection& plane = planes[k];
    plane.value = sets.spacing.value(k);
    std::vector<OpenChain> open;
    for (const Polyline& line : polylines[k]) {
      std::vector<Vec2> pts(line.points.size());
      for (size_t i = 0; i < pts.size(); ++i) pts[i] = Vec2(basis.e1.dot(line.points[i]), basis.e2.dot(line.points[i]));
      if (line.closed) {
        if (pts.size() < 3) continue;
        Loop loop;
        loop.points = std::move(pts);
        loop.triangles = line.triangles;
        plane.loops.push_back(std::move(loop));
      } else if (pts.size() >= 2) {
        open.push_back({std::move(pts), line.triangles});
      }
    }
    close_gaps(std::move(open), {opt.max_gap * scale, opt.max_hole * scale, opt.tangent_length * scale}, plane.loops);
    for (Loop& loop : plane.loops) compute_metrics(loop);
    build_regions(plane, scale, opt);
  });
  return planes;
}

namespace {

bool regions_overlap(const PlaneSection& pa, const Region& a, const PlaneSection& pb, const Region& b) {
  if (!boxes_overlap(a.lo, a.hi, b.lo, b.hi)) return false;
  for (uint32_t la : a.loops)
    for (uint32_t lb : b.loops)
      if (loops_overlap(pa.loops[la], pb.loops[lb])) return true;
  return false;
}

// A region of plane k-1 that no region of plane k overlaps, but whose centre lies in the
// box of one of them, was swallowed by it (its loops ran into a hole the gap closing could
// not bridge, so the polygons do not overlap): its component joins that region's. Without
// this a T-pose arm with a hole at the armpit would never join the trunk.
void absorb_swallowed(const std::vector<PlaneSection>& planes, size_t k, Sweep& sweep) {
  const PlaneSection& below = planes[k - 1];
  const PlaneSection& plane = planes[k];
  for (size_t i = 0; i < below.regions.size(); ++i) {
    const uint32_t c = sweep.region_component[k - 1][i];
    if (c == UINT32_MAX) continue;
    const uint32_t alive = sweep.owner(c, static_cast<uint32_t>(k));
    bool continues = false;
    for (uint32_t comp : sweep.region_component[k])
      continues = continues || (comp != UINT32_MAX && sweep.owner(comp, static_cast<uint32_t>(k)) == alive);
    if (continues) continue;
    const Vec2& q = below.regions[i].centroid;
    for (size_t j = 0; j < plane.regions.size(); ++j) {
      const uint32_t into = sweep.region_component[k][j];
      const Region& r = plane.regions[j];
      if (into == UINT32_MAX || q.x() < r.lo.x() || q.x() > r.hi.x() || q.y() < r.lo.y() || q.y() > r.hi.y()) continue;
      const uint32_t target = sweep.owner(into, static_cast<uint32_t>(k));
      sweep.components[alive].merge_plane = static_cast<uint32_t>(k);
      sweep.components[alive].merged_into = target;
      sweep.components[target].volume += sweep.components[alive].volume;
      break;
    }
  }
}

// SweepOptions::splits on plane k: of the regions that each go on from one component
// (`continued`), all but the largest of each component (the largest of all its regions on
// the plane, merging ones included) start components of their own.
void split_off(const PlaneSection& plane, uint32_t k, float spacing, const std::vector<uint32_t>& continued,
               Sweep& sweep) {
  std::vector<uint32_t>& at = sweep.region_component[k];
  for (uint32_t j : continued) {
    const uint32_t comp = at[j];
    bool largest = true;
    for (size_t i = 0; i < at.size() && largest; ++i)
      if (i != j && at[i] == comp)
        largest = plane.regions[i].area < plane.regions[j].area || (plane.regions[i].area == plane.regions[j].area && i > j);
    if (largest) continue;
    SweepComponent born;
    born.birth_plane = k;
    born.birth_centroid = plane.regions[j].centroid;
    born.split_from = comp;
    born.volume = static_cast<double>(plane.regions[j].area) * spacing;
    sweep.components[comp].volume -= born.volume;
    at[j] = static_cast<uint32_t>(sweep.components.size());
    sweep.components.push_back(born);
  }
}

}  // namespace

uint32_t Sweep::owner(uint32_t c, uint32_t plane) const {
  while (components[c].merged_into != UINT32_MAX && components[c].merge_plane <= plane) c = components[c].merged_into;
  return c;
}

Sweep sweep_components(const std::vector<PlaneSection>& planes, float spacing, const SweepOptions& options) {
  Sweep sweep;
  sweep.region_component.resize(planes.size());
  for (size_t k = 0; k < planes.size(); ++k) {
    const PlaneSection& plane = planes[k];
    sweep.region_component[k].assign(plane.regions.size(), UINT32_MAX);
    // Links to plane k-1 first: they tell which components go on into this plane.
    std::vector<std::vector<uint32_t>> below_links(plane.regions.size());
    std::vector<bool> continues(sweep.components.size(), false);
    if (k > 0) {
      const PlaneSection& below = planes[k - 1];
      for (size_t j = 0; j < plane.regions.size(); ++j) {
        if (!plane.regions[j].kept) continue;
        for (size_t i = 0; i < below.regions.size(); ++i) {
          const uint32_t c = sweep.region_component[k - 1][i];
          if (c == UINT32_MAX || !regions_overlap(plane, plane.regions[j], below, below.regions[i])) continue;
          below_links[j].push_back(c);
          continues[sweep.owner(c, static_cast<uint32_t>(k - 1))] = true;
        }
      }
    }
    std::vector<uint32_t> continued;  // regions of plane k that go on from exactly one component
    for (size_t j = 0; j < plane.regions.size(); ++j) {
      const Region& region = plane.regions[j];
      if (!region.kept) continue;
      std::vector<uint32_t> linked;
      for (uint32_t c : below_links[j]) linked.push_back(sweep.owner(c, static_cast<uint32_t>(k)));
      // Planes further down, for components that do not go on through plane k-1.
      for (size_t d = 2; d <= std::min<size_t>(k, options.bridged_planes + 1); ++d) {
        const PlaneSection& lower = planes[k - d];
        for (size_t i = 0; i < lower.regions.size(); ++i) {
          const uint32_t c = sweep.region_component[k - d][i];
          if (c == UINT32_MAX || continues[sweep.owner(c, static_cast<uint32_t>(k - 1))]) continue;
          if (regions_overlap(plane, region, lower, lower.regions[i])) linked.push_back(sweep.owner(c, static_cast<uint32_t>(k)));
        }
      }
      std::sort(linked.begin(), linked.end());
      linked.erase(std::unique(linked.begin(), linked.end()), linked.end());
      uint32_t comp;
      if (linked.empty()) {
        comp = static_cast<uint32_t>(sweep.components.size());
        SweepComponent born;
        born.birth_plane = static_cast<uint32_t>(k);
        born.birth_centroid = region.centroid;
        sweep.components.push_back(born);
      } else {
        comp = *std::max_element(linked.begin(), linked.end(), [&](uint32_t a, uint32_t b) {
          return sweep.components[a].volume < sweep.components[b].volume;
        });
        for (uint32_t other : linked)
          if (other != comp) {
            sweep.components[other].merge_plane = static_cast<uint32_t>(k);
            sweep.components[other].merged_into = comp;
            sweep.components[comp].volume += sweep.components[other].volume;
          }
      }
      sweep.region_component[k][j] = comp;
      sweep.components[comp].volume += static_cast<double>(region.area) * spacing;
      if (linked.size() == 1) continued.push_back(static_cast<uint32_t>(j));
    }
    if (options.splits) split_off(plane, static_cast<uint32_t>(k), spacing, continued, sweep);
    // After the splits: a split-off section's area is its own component's.
    for (size_t j = 0; j < plane.regions.size(); ++j)
      if (const uint32_t comp = sweep.region_component[k][j]; comp != UINT32_MAX)
        sweep.components[comp].max_area = std::max(sweep.components[comp].max_area, plane.regions[j].area);
    if (k > 0) absorb_swallowed(planes, k, sweep);
  }
  return sweep;
}

}  // namespace bodyskel
