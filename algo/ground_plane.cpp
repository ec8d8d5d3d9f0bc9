#include "algo/ground_plane.h"

#include "core/line_fit.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <functional>
#include <unordered_map>

namespace bodyskel {

namespace {

struct Face {
  Vec3 normal;  // unit; zero for a degenerate triangle
  float area;
  Vec3 centroid;
};

Face face(const Mesh& mesh, uint32_t t) {
  const Tri& f = mesh.triangles[t];
  const Vec3 &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &c = mesh.positions[f[2]];
  const Vec3 cross = (b - a).cross(c - a);
  const float length = cross.norm();
  return {length > 0 ? Vec3(cross / length) : Vec3::Zero(), 0.5f * length, (a + b + c) / 3.0f};
}

// The normal with its largest component positive: a scan's floor may be wound either
// way, and both windings are one plane (the first non-zero component would split a noisy
// floor's normals, near zero across it, between the two signs).
Vec3 canonical_sign(const Vec3& n) {
  Eigen::Index largest;
  n.cwiseAbs().maxCoeff(&largest);
  return n[largest] >= 0 ? n : Vec3(-n);
}

// Sums of the full pass: area in all and on the plane, how far the rest reaches above
// and below it.
struct Areas {
  double all = 0, on = 0;
  float above = 0, below = 0;  // the farthest corner of a triangle rising off the plane
  uint32_t triangles = 0;      // on the plane
  Areas operator+(const Areas& o) const {
    return {all + o.all, on + o.on, std::max(above, o.above), std::max(below, o.below), triangles + o.triangles};
  }
};

// Sampled triangles (see sample_faces), normals with canonical_sign, area as weighed.
using Sample = std::vector<std::pair<uint32_t, Face>>;

Face signed_face(const Mesh& mesh, uint32_t t) {
  Face f = face(mesh, t);
  f.normal = canonical_sign(f.normal);
  return f;
}

float min_cos(const GroundPlaneOptions& opt) { return std::cos(opt.max_angle_deg * static_cast<float>(M_PI) / 180.0f); }

// The sample: every stride-th triangle, standing for `stride` triangles (its area counted
// that many times), and every triangle larger than that (itself): a coarse platform's top
// of two triangles under a finely meshed body must not fall between the strides.
Sample sample_faces(const Mesh& mesh, uint32_t size) {
  const uint32_t n = mesh.triangle_count();
  const uint32_t stride = std::max<uint32_t>(1, n / std::max<uint32_t>(size, 1));
  Sample sample;
  std::vector<float> areas;
  for (uint32_t t = 0; t < n; t += stride)
    if (const Face f = signed_face(mesh, t); f.area > 0) {
      areas.push_back(f.area);
      sample.emplace_back(t, f);
    }
  if (stride == 1 || sample.empty()) return sample;
  // Large: over `stride` times the strided triangles' median area (the mean would follow
  // the very triangles it is to find).
  std::nth_element(areas.begin(), areas.begin() + static_cast<std::ptrdiff_t>(areas.size() / 2), areas.end());
  const float large = areas[areas.size() / 2] * static_cast<float>(stride);
  const float large_cross2 = 4 * large * large;  // |(b - a) x (c - a)|^2 of such a triangle
  tbb::enumerable_thread_specific<Sample> found;
  tbb::parallel_for(tbb::blocked_range<uint32_t>(0, n), [&](const tbb::blocked_range<uint32_t>& r) {
    for (uint32_t t = r.begin(); t != r.end(); ++t) {
      const Tri& tri = mesh.triangles[t];
      const Vec3& a = mesh.positions[tri[0]];
      if ((mesh.positions[tri[1]] - a).cross(mesh.positions[tri[2]] - a).squaredNorm() > large_cross2 && t % stride != 0)
        found.local().emplace_back(t, signed_face(mesh, t));
    }
  });
  for (auto& [t, f] : sample)
    if (f.area <= large) f.area *= static_cast<float>(stride);
  for (const Sample& part : found) sample.insert(sample.end(), part.begin(), part.end());
  return sample;
}

// The plane through a candidate, fitted: twice, the least-squares plane (area-weighted,
// through their corners: a coarse floor of two triangles has only two centroids) of the
// sampled triangles facing it within `min_cos` and within three tolerances of it.
// Averaged normals tilt a plane by tenths of a degree (a noisy floor's normals cut by
// their cell), which at 2 m from the middle of a floor is already more than the tolerance.
void fit_plane(const Mesh& mesh, const Sample& sample, float min_cos, float tolerance, Vec3& normal, float& offset) {
  std::vector<Vec3> corners;
  std::vector<double> weights;
  for (int pass = 0; pass < 2; ++pass) {
    corners.clear(), weights.clear();
    for (const auto& [t, f] : sample)
      if (std::abs(f.normal.dot(normal)) >= min_cos && std::abs(normal.dot(f.centroid) - offset) <= 3 * tolerance)
        for (uint32_t v : mesh.triangles[t]) corners.push_back(mesh.positions[v]), weights.push_back(f.area);
    const PointSpread<double> s = point_spread<double>(corners, weights);
    if (!(s.weight > 0)) return;
    Vec3 fitted = s.axes.col(0).cast<float>();  // the least spread: the plane's normal
    if (!fitted.allFinite()) return;
    if (fitted.dot(normal) < 0) fitted = -fitted;
    normal = fitted;
    offset = static_cast<float>(normal.cast<double>().dot(s.mean));
  }
}

// The candidate plane (normal, offset), fitted, if it is the ground (the header's tests).
std::optional<GroundPlane> ground_at(const Mesh& mesh, const Sample& sample, double sampled, Vec3 normal, float offset,
                                     float tolerance, const GroundPlaneOptions& opt) {
  const float cos_limit = min_cos(opt);
  fit_plane(mesh, sample, cos_limit, tolerance, normal, offset);
  GroundPlane plane;
  plane.normal = normal;
  plane.offset = offset;
  auto facing = [&](const Face& f) { return std::abs(f.normal.dot(plane.normal)) >= cos_limit; };
  auto height = [&](uint32_t v) { return plane.normal.dot(mesh.positions[v]) - plane.offset; };
  auto lies_on = [&](const Tri& tri, const Face& f) {
    return facing(f) && std::all_of(tri.begin(), tri.end(), [&](uint32_t v) { return std::abs(height(v)) <= tolerance; });
  };
  // The sample's share on the plane under four fifths of min_share (a margin for the
  // sample): no plane. A body alone ends here, before the pass over every triangle.
  double sampled_on = 0;
  for (const auto& [t, f] : sample)
    if (lies_on(mesh.triangles[t], f)) sampled_on += f.area;
  if (sampled_on < 0.8 * static_cast<double>(opt.min_share) * sampled) return std::nullopt;

  // Every triangle: on the plane (either winding); rising off it (a corner past three
  // tolerances), as far as its farthest corner on either side; or neither, near the plane
  // (a noisy floor's own triangles that missed it), which counts for no side.
  const uint32_t n = mesh.triangle_count();
  plane.on_plane.assign(n, 0);
  auto rises = [&](const Tri& tri) {
    return std::any_of(tri.begin(), tri.end(), [&](uint32_t v) { return std::abs(height(v)) > 3 * tolerance; });
  };
  const Areas areas = tbb::parallel_reduce(
      tbb::blocked_range<uint32_t>(0, n), Areas{},
      [&](const tbb::blocked_range<uint32_t>& r, Areas acc) {
        for (uint32_t t = r.begin(); t != r.end(); ++t) {
          const Tri& tri = mesh.triangles[t];
          const Face f = face(mesh, t);
          acc.all += f.area;
          if (lies_on(tri, f)) {
            plane.on_plane[t] = 1;
            acc.on += f.area;
            ++acc.triangles;
          } else if (rises(tri)) {
            for (uint32_t v : tri) acc.above = std::max(acc.above, height(v)), acc.below = std::max(acc.below, -height(v));
          }
        }
        return acc;
      },
      std::plus<Areas>());
  plane.share = areas.all > 0 ? areas.on / areas.all : 0;
  plane.triangles = areas.triangles;
  if (plane.share < opt.min_share || !(std::max(areas.above, areas.below) > 0)) return std::nullopt;
  // The body's side: the one the rest reaches far into. What reaches a little way into the
  // other (a platform's box under the plane of its top) is not the body.
  if (areas.below > areas.above) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  }
  plane.beneath = std::min(areas.above, areas.below);
  if (plane.beneath * opt.min_height_ratio > std::max(areas.above, areas.below))
    return std::nullopt;  // the rest far on both sides: a flat face through the body
  plane.tolerance = tolerance;
  // Where the rest rises from the plane on the body's side: the corners the plane's
  // triangles share with triangles that leave it that way (a corner past three
  // tolerances: not a noisy floor's own triangle that missed the plane), boxed in it. A
  // box as large as the plane's own area: a face of a convex body, met by the rest all
  // round its rim, not a floor under the feet. None: the plane is a piece of its own or
  // joined at its own level; taking it away takes nothing of the body.
  std::vector<uint8_t> on_vertex(mesh.vertex_count(), 0);
  for (uint32_t t = 0; t < n; ++t)
    if (plane.on_plane[t])
      for (uint32_t v : mesh.triangles[t]) on_vertex[v] = 1;
  const Vec3 u = plane.normal.unitOrthogonal(), w = plane.normal.cross(u);
  auto rises_above = [&](const Tri& tri) {
    return std::any_of(tri.begin(), tri.end(), [&](uint32_t v) { return height(v) > 3 * tolerance; });
  };
  Eigen::AlignedBox2f contact;
  for (uint32_t t = 0; t < n; ++t)
    if (!plane.on_plane[t] && rises_above(mesh.triangles[t]))
      for (uint32_t v : mesh.triangles[t])
        if (on_vertex[v]) contact.extend(Eigen::Vector2f(u.dot(mesh.positions[v]), w.dot(mesh.positions[v])));
  if (!contact.isEmpty() && static_cast<double>(contact.volume()) * opt.min_overhang > areas.on) return std::nullopt;
  return plane;
}

}  // namespace

std::optional<GroundPlane> find_ground_plane(const Mesh& mesh, const GroundPlaneOptions& opt) {
  const uint32_t n = mesh.triangle_count();
  const float diagonal = n ? bounds(mesh).diagonal() : 0.0f;
  if (!(diagonal > 0) || !std::isfinite(diagonal)) return std::nullopt;
  const float tolerance = opt.tolerance * diagonal;

  // Candidates: first the direction, the cell of normals (components rounded at 1/4, ~14
  // degrees) holding the most sampled area, and its area-weighted mean normal; then, over
  // the triangles within max_angle_deg of that, the offset bins (two tolerances wide: a
  // plane's own triangles lie within one of it) holding the most area with their
  // neighbours: two, since a platform's top and bottom face the same way and hold the same
  // area. Bins of four tolerances took the top of a turntable 2 % of the stature thick
  // for its bottom's neighbour and never tried it (CesiumMan and q_adventurer on one stood
  // on it, 3-14 % off); a platform under about three tolerances thick (1 cm under a body
  // 1.8 m tall on a platform 1.2 m across) is still read as one plane with its bottom and
  // not found, but apart from the body it is a flat sheet (algo/specks) and goes anyway.
  // In two steps since a noisy floor's own normals scatter its offsets far from the
  // origin.
  const Sample sample = sample_faces(mesh, opt.sample);
  auto direction_cell = [](const Vec3& normal) {
    uint32_t key = 0;
    for (int i = 0; i < 3; ++i) key = key << 4 | static_cast<uint32_t>(std::lround(normal[i] * 4.0f) + 4);
    return key;
  };
  std::unordered_map<uint32_t, double> directions;
  double sampled = 0;
  for (const auto& [t, f] : sample) directions[direction_cell(f.normal)] += f.area, sampled += f.area;
  if (!(sampled > 0)) return std::nullopt;
  const uint32_t direction = std::max_element(directions.begin(), directions.end(), [](const auto& a, const auto& b) {
                               return a.second < b.second;
                             })->first;
  Vec3 normal_sum = Vec3::Zero();
  for (const auto& [t, f] : sample)
    if (direction_cell(f.normal) == direction) normal_sum += f.area * f.normal;
  const Vec3 normal = normal_sum.normalized();
  if (!normal.allFinite()) return std::nullopt;
  const float cos_limit = min_cos(opt);
  const double bin_width = 2.0 * static_cast<double>(tolerance);
  struct Bin {
    double area = 0, moment = 0;  // area, and area times offset
  };
  std::unordered_map<int64_t, Bin> bins;
  for (const auto& [t, f] : sample)
    if (std::abs(f.normal.dot(normal)) >= cos_limit) {
      const double d = normal.dot(f.centroid);
      Bin& bin = bins[static_cast<int64_t>(std::floor(d / bin_width))];
      bin.area += f.area, bin.moment += f.area * d;
    }
  auto around = [&](int64_t bin) {  // the bin with its neighbours
    Bin sum;
    for (int64_t b = bin - 1; b <= bin + 1; ++b)
      if (auto it = bins.find(b); it != bins.end()) sum.area += it->second.area, sum.moment += it->second.moment;
    return sum;
  };
  std::vector<std::pair<double, int64_t>> ranked;
  for (const auto& [bin, own] : bins) ranked.emplace_back(around(bin).area, bin);
  std::sort(ranked.begin(), ranked.end(), std::greater<>());
  std::vector<int64_t> tried;
  for (const auto& [area, bin] : ranked) {
    if (tried.size() == 2) break;
    if (std::any_of(tried.begin(), tried.end(), [&](int64_t b) { return std::abs(b - bin) <= 2; })) continue;
    tried.push_back(bin);
    const Bin sum = around(bin);
    if (std::optional<GroundPlane> plane =
            ground_at(mesh, sample, sampled, normal, static_cast<float>(sum.moment / sum.area), tolerance, opt))
      return plane;
  }
  return std::nullopt;
}

}  // namespace bodyskel
