#include "datasets_gen/body_field.h"

#include "core/error.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace bodyskel {

namespace {
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr size_t kMaxGroups = 16;
constexpr size_t kMaxNodes = 16;
constexpr size_t kMaxGroupSize = 48;

// Quadratic smooth minimum; exactly min(x, y) when |x - y| >= k (also for infinities).
float smooth_min(float x, float y, float k) {
  float d = std::abs(x - y);
  if (!(d < k)) return std::min(x, y);
  float h = (k - d) / k;
  return std::min(x, y) - 0.25f * k * h * h;
}

// Lipschitz factor of an n-member group: with x_j = 1 - (d_j - m)/k over the non-minimal
// members (sum x_j^2 < 1 where S < 1), grad G = (1 - s) grad m + sum (x_j / 2) grad d_j,
// s = sum x_j / 2 < sqrt(n - 1) / 2, so |grad G| <= max(1, 2 s - 1) * L.
float group_factor(size_t n) { return n <= 1 ? 1.0f : std::max(1.0f, std::sqrt(float(n - 1)) - 1.0f); }
}  // namespace

Primitive Primitive::capsule(Part part, uint8_t group, const Vec3& a, const Vec3& b, float ra, float rb) {
  Primitive p;
  p.kind = Kind::Capsule;
  p.part = part;
  p.group = group;
  p.a = a;
  p.b = b;
  p.ra = ra;
  p.rb = rb;
  return p;
}

Primitive Primitive::ellipsoid(Part part, uint8_t group, const Vec3& centre, const Eigen::Matrix3f& axes,
                               const Vec3& radii) {
  Primitive p;
  p.kind = Kind::Ellipsoid;
  p.part = part;
  p.group = group;
  p.a = centre;
  p.axes = axes;
  p.radii = radii;
  return p;
}

Primitive Primitive::box(Part part, uint8_t group, const Vec3& centre, const Eigen::Matrix3f& axes,
                         const Vec3& half_extents, float rounding) {
  Primitive p;
  p.kind = Kind::Box;
  p.part = part;
  p.group = group;
  p.a = centre;
  p.axes = axes;
  p.radii = half_extents;
  p.ra = rounding;
  return p;
}

float Primitive::lipschitz() const {
  if (kind != Kind::Capsule) return 1.0f;
  float len = (b - a).norm();
  float slope = len > 0.0f ? (rb - ra) / len : 0.0f;
  return std::sqrt(1.0f + slope * slope);
}

Aabb Primitive::sublevel_box(float level) const {
  Aabb box;
  if (kind == Kind::Capsule) {
    float r = std::max(ra, rb) + level;
    box.extend(a.cwiseMin(b) - Vec3::Constant(r));
    box.extend(a.cwiseMax(b) + Vec3::Constant(r));
    return box;
  }
  // Ellipsoid: {|local / radii| <= 1 + level / rmin}, the ellipsoid with radii scaled by
  // that factor. Box: the box grown by rounding + level.
  Vec3 r = kind == Kind::Box ? Vec3(radii + Vec3::Constant(std::max(0.0f, ra + level)))
                             : Vec3(radii * std::max(0.0f, 1.0f + level / radii.minCoeff()));
  Vec3 half;
  for (int w = 0; w < 3; ++w) half[w] = (axes.row(w).transpose().cwiseProduct(r)).norm();
  box.extend(a - half);
  box.extend(a + half);
  return box;
}

float BodyField::Compiled::distance(const Vec3& p) const {
  const Vec3 v = p - a;
  switch (kind) {
    case Primitive::Kind::Capsule: {
      const float t = std::clamp(v.dot(ab) * inv_len2, 0.0f, 1.0f);
      return (v - t * ab).norm() - (ra + t * dr);
    }
    case Primitive::Kind::Ellipsoid: return ((m * v).norm() - 1.0f) * scale;
    case Primitive::Kind::Box: {
      const Vec3 q = (m * v).cwiseAbs() - ab;
      return q.cwiseMax(0.0f).norm() + std::min(q.maxCoeff(), 0.0f) - ra;
    }
  }
  return 0.0f;
}

struct BodyField::Plan {
  std::array<std::array<uint16_t, kMaxGroupSize>, kMaxGroups> members;
  std::array<uint8_t, kMaxGroups> count{};
  std::array<bool, kMaxGroups> group_needed{};
  std::array<uint8_t, kMaxNodes> mode{};  // 0 unused, 1 both operands, 2 lhs only, 3 rhs only
  float lipschitz = 1.0f;
};

BodyField::BodyField(BodyShape shape) : shape_(std::move(shape)) {
  const size_t groups = shape_.group_k.size();
  if (shape_.primitives.empty() || shape_.nodes.empty() || groups == 0)
    throw InputError("body shape", "no primitives, groups or blend nodes");
  if (groups > kMaxGroups || shape_.nodes.size() > kMaxNodes)
    throw InputError("body shape", "more than 16 groups or 16 blend nodes");
  std::stable_sort(shape_.primitives.begin(), shape_.primitives.end(),
                   [](const Primitive& x, const Primitive& y) { return x.group < y.group; });
  group_begin_.assign(groups + 1, 0);
  for (const Primitive& p : shape_.primitives) {
    if (p.group >= groups) throw InputError("body shape", "primitive in an unknown group");
    ++group_begin_[p.group + 1];
  }
  for (size_t g = 0; g < groups; ++g) {
    if (group_begin_[g + 1] > kMaxGroupSize) throw InputError("body shape", "more than 48 primitives in a group");
    if (!(shape_.group_k[g] > 0.0f)) throw InputError("body shape", "group blend radius must be positive");
    group_begin_[g + 1] += group_begin_[g];
  }
  // Each operand feeds exactly one node (a tree); sum the radii from the root down.
  const size_t operands = groups + shape_.nodes.size();
  std::vector<int> parent(operands, -1);
  for (size_t n = 0; n < shape_.nodes.size(); ++n) {
    const BlendNode& nd = shape_.nodes[n];
    if (nd.lhs >= groups + n || nd.rhs >= groups + n || nd.lhs == nd.rhs || parent[nd.lhs] >= 0 ||
        parent[nd.rhs] >= 0 || !(nd.k >= 0.0f))
      throw InputError("body shape", "blend nodes do not form a tree over the groups");
    parent[nd.lhs] = parent[nd.rhs] = int(groups + n);
  }
  std::vector<float> above(operands, 0.0f);
  for (size_t o = operands - 1; o-- > 0;) {
    if (parent[o] < 0) throw InputError("body shape", "a group or blend node does not reach the root");
    above[o] = above[parent[o]] + shape_.nodes[parent[o] - groups].k;
  }
  float lip = 1.0f, factor = 1.0f;
  for (size_t g = 0; g < groups; ++g) {
    max_path_k_ = std::max(max_path_k_, above[g] + shape_.group_k[g]);
    factor = std::max(factor, group_factor(group_begin_[g + 1] - group_begin_[g]));
  }
  for (const Primitive& p : shape_.primitives) {
    lip = std::max(lip, p.lipschitz());
    Compiled c{};
    c.kind = p.kind;
    c.a = p.a;
    if (p.kind == Primitive::Kind::Capsule) {
      c.ab = p.b - p.a;
      float len2 = c.ab.squaredNorm();
      c.inv_len2 = len2 > 0.0f ? 1.0f / len2 : 0.0f;
      c.ra = p.ra;
      c.dr = p.rb - p.ra;
    } else if (p.kind == Primitive::Kind::Ellipsoid) {
      if (!(p.radii.minCoeff() > 0.0f)) throw InputError("body shape", "ellipsoid radius must be positive");
      c.m = p.radii.cwiseInverse().asDiagonal() * p.axes.transpose();
      c.scale = p.radii.minCoeff();
    } else {
      if (!(p.radii.minCoeff() >= 0.0f && p.ra >= 0.0f)) throw InputError("body shape", "negative box size");
      c.m = p.axes.transpose();
      c.ab = p.radii;
      c.ra = p.ra;
    }
    compiled_.push_back(c);
  }
  lipschitz_ = lip * factor;
  // Each smooth minimum lowers the field by at most k/4, so f <= 0 needs some primitive
  // distance <= max_path_k_ / 4: the surface can bulge that far out of the primitives.
  for (const Primitive& p : shape_.primitives) {
    Aabb b = p.sublevel_box(0.25f * max_path_k_);
    bounds_.extend(b.lo);
    bounds_.extend(b.hi);
  }
}

float BodyField::primitive_distance(size_t i, const Vec3& p) const { return compiled_[i].distance(p); }

float BodyField::evaluate(const Vec3& p, const Plan& plan) const {
  const size_t groups = shape_.group_k.size();
  std::array<float, kMaxGroups + kMaxNodes> v;
  std::array<float, kMaxGroupSize> d;
  for (size_t g = 0; g < groups; ++g) {
    v[g] = kInf;
    const size_t n = plan.count[g];
    if (!plan.group_needed[g] || n == 0) continue;
    size_t arg = 0;
    for (size_t q = 0; q < n; ++q) {
      d[q] = compiled_[plan.members[g][q]].distance(p);
      if (d[q] < d[arg]) arg = q;
    }
    const float m = d[arg], k = shape_.group_k[g];
    float s = 0.0f;
    for (size_t q = 0; q < n; ++q) {
      if (q == arg) continue;
      float t = 1.0f - (d[q] - m) / k;
      if (t > 0.0f) s += t * t;
    }
    v[g] = m - 0.25f * k * std::min(s, 1.0f);
  }
  for (size_t n = 0; n < shape_.nodes.size(); ++n) {
    const BlendNode& nd = shape_.nodes[n];
    switch (plan.mode[n]) {
      case 1: v[groups + n] = smooth_min(v[nd.lhs], v[nd.rhs], nd.k); break;
      case 2: v[groups + n] = v[nd.lhs]; break;
      case 3: v[groups + n] = v[nd.rhs]; break;
      default: v[groups + n] = kInf; break;
    }
  }
  return v[groups + shape_.nodes.size() - 1];
}

float BodyField::value(const Vec3& p) const {
  Plan all;
  for (size_t g = 0; g < shape_.group_k.size(); ++g) {
    all.group_needed[g] = true;
    all.count[g] = uint8_t(group_begin_[g + 1] - group_begin_[g]);
    for (size_t q = 0; q < all.count[g]; ++q) all.members[g][q] = uint16_t(group_begin_[g] + q);
  }
  all.mode.fill(1);
  return evaluate(p, all);
}

// Bounds over the region from each distance at its centre c: d(c) -+ L_i * r (r: the
// region's half diagonal). Group: m in [min lb, min ub], G in [m - k/4, m]. Node:
// [min lb - k/4, min ub]. Pruning needs "everywhere >= sibling + k": lb >= ub + k + margin,
// the margin covering float rounding of the distances.
BodyField::Plan BodyField::plan_for(const Aabb& region) const {
  const size_t groups = shape_.group_k.size();
  const Vec3 c = region.center();
  const float r = 0.5f * region.diagonal();
  const float margin = 1e-5f * bounds_.diagonal();
  std::array<float, kMaxGroups + kMaxNodes> lo, hi;
  Plan plan;
  std::array<std::array<float, kMaxGroupSize>, kMaxGroups> member_lo;
  for (size_t g = 0; g < groups; ++g) {
    float mlo = kInf, mhi = kInf;
    for (size_t i = group_begin_[g]; i < group_begin_[g + 1]; ++i) {
      const float dc = compiled_[i].distance(c), spread = shape_.primitives[i].lipschitz() * r;
      member_lo[g][i - group_begin_[g]] = dc - spread;
      mlo = std::min(mlo, dc - spread);
      mhi = std::min(mhi, dc + spread);
    }
    const float k = shape_.group_k[g];
    for (size_t i = group_begin_[g]; i < group_begin_[g + 1]; ++i)
      if (!(member_lo[g][i - group_begin_[g]] >= mhi + k + margin)) plan.members[g][plan.count[g]++] = uint16_t(i);
    lo[g] = mlo - 0.25f * k;
    hi[g] = mhi;
  }
  for (size_t n = 0; n < shape_.nodes.size(); ++n) {
    const BlendNode& nd = shape_.nodes[n];
    lo[groups + n] = std::min(lo[nd.lhs], lo[nd.rhs]) - 0.25f * nd.k;
    hi[groups + n] = std::min(hi[nd.lhs], hi[nd.rhs]);
  }
  std::array<bool, kMaxGroups + kMaxNodes> needed{};
  needed[groups + shape_.nodes.size() - 1] = true;
  for (size_t n = shape_.nodes.size(); n-- > 0;) {
    if (!needed[groups + n]) continue;
    const BlendNode& nd = shape_.nodes[n];
    if (lo[nd.lhs] >= hi[nd.rhs] + nd.k + margin) plan.mode[n] = 3;
    else if (lo[nd.rhs] >= hi[nd.lhs] + nd.k + margin) plan.mode[n] = 2;
    else plan.mode[n] = 1;
    needed[nd.lhs] = plan.mode[n] != 3;
    needed[nd.rhs] = plan.mode[n] != 2;
  }
  float lip = 1.0f, factor = 1.0f;
  for (size_t g = 0; g < groups; ++g) {
    plan.group_needed[g] = needed[g];
    if (!needed[g]) continue;
    factor = std::max(factor, group_factor(plan.count[g]));
    for (size_t q = 0; q < plan.count[g]; ++q) lip = std::max(lip, shape_.primitives[plan.members[g][q]].lipschitz());
  }
  plan.lipschitz = lip * factor;
  return plan;
}

float BodyField::sample(const Aabb& region, float, std::span<const Vec3> points, std::span<float> out) const {
  const Plan plan = plan_for(region);
  for (size_t i = 0; i < points.size(); ++i) out[i] = evaluate(points[i], plan);
  return plan.lipschitz;
}

uint8_t BodyField::dominant_part_reference(const Vec3& p) const {
  float best = kInf;
  uint8_t part = kNoPart;
  for (size_t i = 0; i < compiled_.size(); ++i) {
    if (!shape_.primitives[i].names_part) continue;
    float d = compiled_[i].distance(p);
    if (d < best) {
      best = d;
      part = uint8_t(shape_.primitives[i].part);
    }
  }
  return part;
}

std::vector<uint8_t> BodyField::dominant_parts(std::span<const Vec3> points) const {
  // Lists per cell of a coarse grid: every primitive with distance <= level somewhere in
  // the cell. A point whose best listed distance is <= level has its true minimum in the
  // list (anything left out is farther); other points fall back to all primitives. On the
  // surface the smallest distance is at most max_path_k_ / 4.
  const float level = max_path_k_ + 0.02f * bounds_.diagonal();
  const float cell = std::max(bounds_.diagonal() / 48.0f, 1e-6f);
  const Vec3 lo = bounds_.lo - Vec3::Constant(level);
  std::array<uint32_t, 3> n;
  for (int a = 0; a < 3; ++a) n[a] = uint32_t(std::ceil((bounds_.hi[a] + level - lo[a]) / cell)) + 1;
  std::vector<std::vector<uint16_t>> lists(size_t(n[0]) * n[1] * n[2]);
  tbb::parallel_for(size_t(0), lists.size(), [&](size_t c) {
    Vec3 idx(float(c % n[0]), float((c / n[0]) % n[1]), float(c / (size_t(n[0]) * n[1])));
    Aabb box;
    box.extend(lo + cell * idx);
    box.extend(lo + cell * (idx + Vec3::Ones()));
    for (size_t i = 0; i < shape_.primitives.size(); ++i) {
      if (shape_.primitives[i].names_part && shape_.primitives[i].sublevel_box(level).overlaps(box))
        lists[c].push_back(uint16_t(i));
    }
  });
  std::vector<uint8_t> parts(points.size(), kNoPart);
  tbb::parallel_for(size_t(0), points.size(), [&](size_t i) {
    const Vec3& p = points[i];
    const Vec3 g = (p - lo) / cell;
    if ((g.array() >= 0.0f).all() && g.x() < float(n[0]) && g.y() < float(n[1]) && g.z() < float(n[2])) {
      const size_t c = (size_t(g.z()) * n[1] + size_t(g.y())) * n[0] + size_t(g.x());
      float best = kInf;
      for (uint16_t m : lists[c]) {
        float d = compiled_[m].distance(p);
        if (d < best) {
          best = d;
          parts[i] = uint8_t(shape_.primitives[m].part);
        }
      }
      if (best <= level) return;
    }
    parts[i] = dominant_part_reference(p);
  });
  return parts;
}

}  // namespace bodyskel
