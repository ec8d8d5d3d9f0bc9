#include "algo/ground_plane.h"

#include <tbb/blocked_range.h>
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

// The normal with its first non-zero component positive: a scan's floor may be wound
// either way, and both windings are one plane.
Vec3 canonical_sign(const Vec3& n) {
  for (int i = 0; i < 3; ++i)
    if (n[i] != 0) return n[i] > 0 ? n : Vec3(-n);
  return n;
}

// Area sums of the full pass.
struct Areas {
  double on = 0, above = 0, below = 0;
  uint32_t triangles = 0;
  Areas operator+(const Areas& o) const { return {on + o.on, above + o.above, below + o.below, triangles + o.triangles}; }
};

}  // namespace

std::optional<GroundPlane> find_ground_plane(const Mesh& mesh, const GroundPlaneOptions& opt) {
  const uint32_t n = mesh.triangle_count();
  const float diagonal = n ? bounds(mesh).diagonal() : 0.0f;
  if (!(diagonal > 0) || !std::isfinite(diagonal)) return std::nullopt;
  const float tolerance = opt.tolerance * diagonal;

  // The candidate: the cell of (normal, offset) holding the most area of the sampled
  // triangles. Normal cells of ~7 degrees (components rounded at 1/8), offset cells of
  // four tolerances; sequential, over at most `sample` triangles.
  const uint32_t stride = std::max<uint32_t>(1, n / std::max<uint32_t>(opt.sample, 1));
  const double cell_width = 4.0 * static_cast<double>(tolerance);
  auto cell_of = [&](const Vec3& normal, const Vec3& centroid) {
    uint64_t key = 0;
    for (int i = 0; i < 3; ++i) key = key << 5 | static_cast<uint64_t>(std::lround(normal[i] * 8.0f) + 8);
    const double d = std::floor(static_cast<double>(normal.dot(centroid)) / cell_width);
    return key << 40 | (static_cast<uint64_t>(static_cast<int64_t>(std::clamp(d, -1e11, 1e11)) + (int64_t(1) << 39)) & ((uint64_t(1) << 40) - 1));
  };
  std::unordered_map<uint64_t, double> cells;
  uint64_t best = 0;
  double best_area = 0, sampled = 0;
  for (uint32_t t = 0; t < n; t += stride) {
    const Face f = face(mesh, t);
    if (!(f.area > 0)) continue;
    const uint64_t key = cell_of(canonical_sign(f.normal), f.centroid);
    double& area = cells[key];
    area += f.area;
    sampled += f.area;
    if (area > best_area) best_area = area, best = key;
  }
  // Far too little in the best cell for the share, even if a plane's triangles fell into
  // two offset cells: no plane (the common case, a body alone, ends here).
  if (!(best_area > 0) || best_area < 0.5 * static_cast<double>(opt.min_share) * sampled) return std::nullopt;
  // The cell's plane: its sampled triangles' area-weighted normal and offset.
  Vec3 normal_sum = Vec3::Zero();
  double offset_sum = 0, weight = 0;
  for (uint32_t t = 0; t < n; t += stride) {
    const Face f = face(mesh, t);
    const Vec3 normal = canonical_sign(f.normal);
    if (!(f.area > 0) || cell_of(normal, f.centroid) != best) continue;
    normal_sum += f.area * normal;
    offset_sum += static_cast<double>(f.area) * normal.dot(f.centroid);
    weight += f.area;
  }
  GroundPlane plane;
  plane.normal = normal_sum.normalized();
  plane.offset = static_cast<float>(offset_sum / weight);
  if (!plane.normal.allFinite()) return std::nullopt;

  // Every triangle: on the plane (either winding), or the side its centroid is on.
  const float min_cos = std::cos(opt.max_angle_deg * static_cast<float>(M_PI) / 180.0f);
  plane.on_plane.assign(n, 0);
  const Areas areas = tbb::parallel_reduce(
      tbb::blocked_range<uint32_t>(0, n), Areas{},
      [&](const tbb::blocked_range<uint32_t>& r, Areas acc) {
        for (uint32_t t = r.begin(); t != r.end(); ++t) {
          const Face f = face(mesh, t);
          bool on = std::abs(f.normal.dot(plane.normal)) >= min_cos;
          for (uint32_t v : mesh.triangles[t])
            on = on && std::abs(plane.normal.dot(mesh.positions[v]) - plane.offset) <= tolerance;
          if (on) {
            plane.on_plane[t] = 1;
            acc.on += f.area;
            ++acc.triangles;
          } else {
            (plane.normal.dot(f.centroid) > plane.offset ? acc.above : acc.below) += f.area;
          }
        }
        return acc;
      },
      std::plus<Areas>());
  const double total = areas.on + areas.above + areas.below;
  plane.share = total > 0 ? areas.on / total : 0;
  plane.triangles = areas.triangles;
  const double rest = areas.above + areas.below;
  if (plane.share < opt.min_share || !(rest > 0)) return std::nullopt;
  if (areas.below >= opt.one_side * rest) {
    plane.normal = -plane.normal;
    plane.offset = -plane.offset;
  } else if (areas.above < opt.one_side * rest) {
    return std::nullopt;  // the rest on both sides: a flat face through the body
  }
  // Where the rest meets the plane: the corners the plane's and the other triangles share,
  // boxed in the plane. None: the plane is a piece of its own (drop_specks' sheets). A box
  // as large as the plane's own area: a face of a convex body, met by the rest all round
  // its rim, not a floor under the feet.
  std::vector<uint8_t> on_vertex(mesh.vertex_count(), 0);
  for (uint32_t t = 0; t < n; ++t)
    if (plane.on_plane[t])
      for (uint32_t v : mesh.triangles[t]) on_vertex[v] = 1;
  const Vec3 u = plane.normal.unitOrthogonal(), w = plane.normal.cross(u);
  Eigen::AlignedBox2f contact;
  for (uint32_t t = 0; t < n; ++t)
    if (!plane.on_plane[t])
      for (uint32_t v : mesh.triangles[t])
        if (on_vertex[v]) contact.extend(Eigen::Vector2f(u.dot(mesh.positions[v]), w.dot(mesh.positions[v])));
  if (contact.isEmpty() || static_cast<double>(contact.volume()) * opt.min_overhang > areas.on) return std::nullopt;
  return plane;
}

}  // namespace bodyskel
