#include "algo/limb_flesh.h"

#include "core/line_fit.h"
#include "core/segment.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace bodyskel {

namespace {

struct Bone {
  Vec3 a, b;
};

// The upper bone a -> b moved onto the line through the limb's round axis nodes along it
// (see LimbFleshOptions); the bone itself when too few qualify.
Bone flesh_axis(const PartSkeleton& limb, const Bone& bone, const LimbFleshOptions& opt) {
  std::vector<Vec3> nodes;
  for (size_t i = 0, n = limb.axis_count(); i < n; ++i) {
    const SkeletonNode& node = limb.nodes[i];
    const float t = nearest_on_segment(node.position, bone.a, bone.b).t;
    if (t >= opt.axis_from && t <= opt.axis_to && node.round(opt.max_spread))
      nodes.push_back(node.position);
  }
  if (nodes.size() < opt.min_axis_nodes) return bone;
  const std::optional<Line> line = fit_line(nodes);
  if (!line) return bone;
  return {line->project(bone.a), line->project(bone.b)};
}

// Area by distance from a limb's bone, in kBins bins of bone length / kBins (~0.01 % of
// stature): the weighted median without sorting millions of samples. Farther samples fall
// into the last bin; they never hold the median of a limb's own surface.
constexpr size_t kBins = 4096;
using Histogram = std::array<double, kBins>;

// The distance below which half of the histogram's weight lies (0 when it is empty).
float weighted_median(const Histogram& h, float bin_width) {
  double total = 0;
  for (double w : h) total += w;
  double below = 0;
  for (size_t i = 0; i < kBins; ++i)
    if (total > 0 && (below += h[i]) >= 0.5 * total) return (static_cast<float>(i) + 0.5f) * bin_width;
  return 0.0f;
}

// A limb's upper bone with the frame its angular sectors are counted in: e1, e2 span the
// plane across the bone (any fixed pair does; the sectors only need to be the same for
// the measuring and the labelling pass).
struct SectorFrame {
  Bone bone;
  Vec3 e1 = Vec3::UnitX(), e2 = Vec3::UnitY();
  uint32_t sectors = 1;

  SectorFrame() = default;
  SectorFrame(const Bone& b, uint32_t count) : bone(b), sectors(count) {  // count >= 1
    const Vec3 axis = (b.b - b.a).normalized();
    if (!axis.allFinite()) return;
    // Canonical x across the bone, or y for a bone that runs along x (a T-pose arm).
    Vec3 across = Vec3::UnitX() - axis.x() * axis;
    if (across.norm() < 0.5f) across = Vec3::UnitY() - axis.y() * axis;
    e1 = across.normalized();
    e2 = axis.cross(e1);
  }
  // The sector of p, whose nearest point on the bone is s: equal steps of the diamond
  // angle (0..4 round the bone, monotonic in the angle and equal to it at multiples of 45
  // degrees, so 4 or 8 sectors are exact quadrants or octants) instead of atan2, which
  // doubled the cost of the pass over the vertices (10 -> 20 ms at 1M triangles).
  uint32_t sector(const Vec3& p, const SegmentPoint& s) const {
    const Vec3 w = p - (bone.a + s.t * (bone.b - bone.a));
    const float x = w.dot(e1), y = w.dot(e2), l1 = std::abs(x) + std::abs(y);
    if (!(l1 > 0)) return 0;
    const float diamond = y >= 0 ? (x >= 0 ? y / l1 : 1 - x / l1) : (x < 0 ? 2 - y / l1 : 3 + x / l1);
    return std::min(sectors - 1, static_cast<uint32_t>(diamond * 0.25f * static_cast<float>(sectors)));
  }
};

// The five parts' upper bones (in their sector frames) and the joints that end the next
// bone; slot 0, the torso, is unused.
struct Limbs {
  std::array<SectorFrame, kPartCount> upper;
  std::array<Vec3, kPartCount> narrow;
  uint32_t sectors = 1;
};

// Where along the upper bone a radius is measured, and its factor over the median.
struct Window {
  float from, to, tolerance;
};

// The capsules' radii, radius[q * sectors + k]; least and most over each limb's sectors.
struct Radii {
  std::vector<float> radius;
  std::array<bool, kPartCount> measured{};
  std::array<float, kPartCount> least{}, most{};
};

// Per limb, the least t along its upper bone of its labelled vertices (1 where it has
// none), in one parallel pass.
std::array<float, kPartCount> surface_starts(const Mesh& mesh, const Limbs& limbs, const std::vector<uint8_t>& labels) {
  using Starts = std::array<float, kPartCount>;
  Starts none;
  none.fill(1.0f);
  tbb::enumerable_thread_specific<Starts> local(none);
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, mesh.vertex_count()), [&](const tbb::blocked_range<uint32_t>& r) {
    Starts& mine = local.local();
    for (uint32_t v = r.begin(); v != r.end(); ++v) {
      const uint8_t q = labels[v];
      if (q == static_cast<uint8_t>(Part::Torso) || q >= kPartCount) continue;
      const Bone& bone = limbs.upper[q].bone;
      mine[q] = std::min(mine[q], nearest_on_segment(mesh.positions[v], bone.a, bone.b).t);
    }
  });
  Starts out = none;
  for (const Starts& s : local)
    for (int q = 0; q < kPartCount; ++q) out[q] = std::min(out[q], s[q]);
  return out;
}

// Each limb's surface in the window, whose end moves down the bone where less than half
// of the window's length lies past the start of the limb's labelled surface
// (surface_starts): an arm hanging against the flank parts from the trunk low, and its
// planar cut at the armpit can lie 0.45 of the bone under the shoulder, past the whole
// default window. A third of each of its triangles' area (all three corners on the limb)
// at each corner's distance from the bone, by sector, all limbs in one parallel pass. A
// limb without surface there (or with a degenerate bone) has no median and is not
// measured: its labels stay.
Radii measure(const Mesh& mesh, const Limbs& limbs, const std::vector<uint8_t>& labels, const Window& window) {
  constexpr uint8_t torso = static_cast<uint8_t>(Part::Torso);
  const uint32_t sectors = limbs.sectors;
  std::array<float, kPartCount> bin_width{}, to{};
  const std::array<float, kPartCount> starts = surface_starts(mesh, limbs, labels);
  for (int q = 1; q < kPartCount; ++q) {
    bin_width[q] = (limbs.upper[q].bone.b - limbs.upper[q].bone.a).norm() / static_cast<float>(kBins);
    to[q] = std::max(window.to, std::max(window.from, starts[q]) + 0.5f * (window.to - window.from));
  }
  // Histograms [part][sector], flattened.
  using Histograms = std::vector<Histogram>;
  tbb::enumerable_thread_specific<Histograms> local([&] { return Histograms(kPartCount * sectors, Histogram{}); });
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, mesh.triangle_count()), [&](const tbb::blocked_range<uint32_t>& r) {
    Histograms& mine = local.local();
    for (uint32_t t = r.begin(); t != r.end(); ++t) {
      const Tri& f = mesh.triangles[t];
      const uint8_t q = labels[f[0]];
      if (q == torso || q >= kPartCount || labels[f[1]] != q || labels[f[2]] != q || !(bin_width[q] > 0)) continue;
      const double third = mesh.triangle_area(t) / 3.0;
      const SectorFrame& frame = limbs.upper[q];
      for (uint32_t v : f) {
        const Vec3& p = mesh.positions[v];
        const SegmentPoint s = nearest_on_segment(p, frame.bone.a, frame.bone.b);
        if (s.t >= window.from && s.t <= to[q])
          mine[q * sectors + frame.sector(p, s)][std::min(kBins - 1, static_cast<size_t>(s.distance / bin_width[q]))] += third;
      }
    }
  });
  Radii out;
  out.radius.assign(kPartCount * sectors, 0.0f);
  for (int q = 1; q < kPartCount; ++q) {
    Histograms sum(sectors, Histogram{});
    Histogram whole{};
    for (const Histograms& h : local)
      for (uint32_t k = 0; k < sectors; ++k)
        for (size_t i = 0; i < kBins; ++i) {
          sum[k][i] += h[q * sectors + k][i];
          whole[i] += h[q * sectors + k][i];
        }
    const float limb = weighted_median(whole, bin_width[q]);
    out.measured[q] = limb > 0;
    out.least[q] = std::numeric_limits<float>::infinity(), out.most[q] = 0;
    for (uint32_t k = 0; k < sectors; ++k) {
      const float own = weighted_median(sum[k], bin_width[q]);
      const float r = window.tolerance * (own > 0 ? own : limb);
      out.radius[q * sectors + k] = r;
      out.least[q] = std::min(out.least[q], r), out.most[q] = std::max(out.most[q], r);
    }
  }
  return out;
}

// The capsule rule of the header, per vertex, limbs one after another: each reads and
// writes only its own and torso labels, so one pass over the vertices does what a pass per
// limb would.
void relabel(const Mesh& mesh, const Limbs& limbs, const Radii& radii, std::vector<uint8_t>& labels) {
  constexpr uint8_t torso = static_cast<uint8_t>(Part::Torso);
  tbb::parallel_for(uint32_t(0), mesh.vertex_count(), [&](uint32_t v) {
    uint8_t label = labels[v];
    const Vec3& p = mesh.positions[v];
    for (int q = 1; q < kPartCount; ++q) {
      if (!radii.measured[q] || (label != torso && label != q)) continue;
      const SectorFrame& frame = limbs.upper[q];
      const SegmentPoint s = nearest_on_segment(p, frame.bone.a, frame.bone.b);
      // The sector only where it decides: between the smallest and the largest radius.
      if ((label == torso && s.distance >= radii.most[q]) || (label == q && s.distance <= radii.least[q])) continue;
      const float r = radii.radius[q * limbs.sectors + frame.sector(p, s)];
      if (label == torso && s.distance < r) {
        label = static_cast<uint8_t>(q);
      } else if (label == q && s.distance > r && s.t < 0.5f &&
                 s.distance < nearest_on_segment(p, frame.bone.b, limbs.narrow[q]).distance) {
        label = torso;
      }
    }
    labels[v] = label;
  });
}

}  // namespace

void follow_limb_flesh(const Mesh& mesh, const JointPositions& joints, const CurveSkeleton& skeleton,
                       std::vector<uint8_t>& labels, const LimbFleshOptions& opt) {
  // Root, middle and narrow joint of each limb: shoulder elbow wrist, hip knee ankle. The
  // upper bone on the limb's axis; the narrow joint ends the next bone.
  Limbs limbs;
  limbs.sectors = std::max<uint32_t>(opt.sectors, 1);
  for (int q = 1; q < kPartCount; ++q) {
    const std::span<const Joint> chain = limb_chain(static_cast<Part>(q));
    limbs.upper[q] = SectorFrame(
        flesh_axis(skeleton[static_cast<Part>(q)], {joints[chain[0]], joints[chain[1]]}, opt), limbs.sectors);
    limbs.narrow[q] = joints[chain[2]];
  }
  const Radii first = measure(mesh, limbs, labels, {opt.radius_from, opt.radius_to, opt.tolerance});
  if (!(opt.root_tolerance > 0)) {
    relabel(mesh, limbs, first, labels);
    return;
  }
  // The second pass measures on the first pass's labels and relabels the labels as given.
  std::vector<uint8_t> taken = labels;
  relabel(mesh, limbs, first, taken);
  relabel(mesh, limbs, measure(mesh, limbs, taken, {opt.root_from, opt.radius_to, opt.root_tolerance}), labels);
}

}  // namespace bodyskel
