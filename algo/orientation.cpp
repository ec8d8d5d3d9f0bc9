#include "algo/orientation.h"

#include "core/error.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <vector>

namespace bodyskel {

namespace {

// Enough points to see the gross shape; dense scans are subsampled with a fixed stride.
constexpr size_t kMaxSamples = 40000;

std::vector<Vec3> sample_points(const Mesh& mesh) {
  const size_t n = mesh.positions.size();
  const size_t stride = std::max<size_t>(1, n / kMaxSamples);
  std::vector<Vec3> out;
  out.reserve(n / stride + 1);
  for (size_t i = 0; i < n; i += stride) out.push_back(mesh.positions[i]);
  return out;
}

// Intersection over union of the occupancy grid of `points` (in the frame of the three
// axes) with its mirror image across the plane axes[0] = median. High for the sagittal
// plane of a body, low across its height.
double mirror_symmetry(const std::vector<Vec3>& points, const std::array<Vec3, 3>& axes, int cells) {
  std::vector<float> c0(points.size());
  Aabb box;
  std::vector<Vec3> local(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    local[i] = Vec3(axes[0].dot(points[i]), axes[1].dot(points[i]), axes[2].dot(points[i]));
    c0[i] = local[i].x();
    box.extend(local[i]);
  }
  auto mid = c0.begin() + c0.size() / 2;
  std::nth_element(c0.begin(), mid, c0.end());
  const float plane = *mid;
  // Cubic cells sized by the largest extent, grid centred on the mirror plane.
  const float size = box.extent().maxCoeff() / static_cast<float>(cells) * 1.0001f;
  const float half_width = std::max(plane - box.lo.x(), box.hi.x() - plane);
  const int nx = 2 * static_cast<int>(std::ceil(half_width / size)) + 1;
  const int ny = static_cast<int>(box.extent().y() / size) + 1;
  const int nz = static_cast<int>(box.extent().z() / size) + 1;
  std::vector<uint8_t> grid(static_cast<size_t>(nx) * ny * nz, 0);
  auto index = [&](int ix, int iy, int iz) { return (static_cast<size_t>(iz) * ny + iy) * nx + ix; };
  for (const Vec3& p : local) {
    int ix = static_cast<int>(std::floor((p.x() - plane) / size + 0.5f)) + nx / 2;
    int iy = static_cast<int>((p.y() - box.lo.y()) / size);
    int iz = static_cast<int>((p.z() - box.lo.z()) / size);
    grid[index(std::clamp(ix, 0, nx - 1), std::min(iy, ny - 1), std::min(iz, nz - 1))] = 1;
  }
  size_t both = 0, any = 0;
  for (int iz = 0; iz < nz; ++iz)
    for (int iy = 0; iy < ny; ++iy)
      for (int ix = 0; ix < nx; ++ix) {
        uint8_t a = grid[index(ix, iy, iz)], b = grid[index(nx - 1 - ix, iy, iz)];
        both += a & b;
        any += a | b;
      }
  return any ? static_cast<double>(both) / static_cast<double>(any) : 0.0;
}

// Connected pieces of the mesh restricted to vertices with `in_band`, ignoring crumbs
// under 5 % of the band's vertices (specks, a stray fold).
int band_pieces(const Mesh& mesh, const std::vector<uint8_t>& in_band) {
  std::vector<uint32_t> parent(mesh.positions.size());
  std::iota(parent.begin(), parent.end(), 0u);
  auto find = [&](uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const Tri& t : mesh.triangles)
    for (int k = 0; k < 3; ++k) {
      uint32_t a = t[k], b = t[(k + 1) % 3];
      if (in_band[a] && in_band[b]) parent[find(a)] = find(b);
    }
  std::vector<uint32_t> size(mesh.positions.size(), 0);
  uint32_t total = 0;
  for (uint32_t v = 0; v < in_band.size(); ++v)
    if (in_band[v]) ++size[find(v)], ++total;
  int pieces = 0;
  for (uint32_t s : size)
    if (s > 0 && s >= total / 20) ++pieces;
  return pieces;
}

// Centre of the cross-section curve at height h (length-weighted mean of the slice
// segments' midpoints). Works on low-poly meshes, where vertex bands may be empty.
Vec3 section_centre(const Mesh& mesh, const LevelSetEngine& engine, const Vec3& up, float h) {
  const LevelSets sets = engine.compute(LevelSetQuery::slices(mesh, up, LevelSpacing{h, 1.0f, 1}));
  Vec3d sum = Vec3d::Zero();
  double length = 0;
  for (const LevelSegment& s : sets.segments) {
    const double l = (s.b - s.a).norm();
    sum += 0.5 * l * (s.a + s.b).cast<double>();
    length += l;
  }
  return length > 0 ? Vec3((sum / length).cast<float>()) : Vec3(Vec3::Zero());
}

// Pieces of the bands at both ends of axis `a` (3 % of the extent each).
std::pair<int, int> end_pieces(const Mesh& mesh, const Aabb& box, int a) {
  const float lo = box.lo[a], hi = box.hi[a], band = 0.03f * (hi - lo);
  std::vector<uint8_t> low(mesh.positions.size()), high(mesh.positions.size());
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    low[v] = mesh.positions[v][a] <= lo + band;
    high[v] = mesh.positions[v][a] >= hi - band;
  }
  return {band_pieces(mesh, low), band_pieces(mesh, high)};
}

bool two_feet_at_one_end(std::pair<int, int> ends) {
  return ends.first != ends.second && (ends.first == 2 || ends.second == 2);
}

SignedAxis detect_up(const Mesh& mesh, const std::vector<Vec3>& pts, const OrientationOptions& opt,
                     std::string& source) {
  const Aabb box = bounds(mesh);
  const Vec3 ext = box.extent();
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ext[a] > ext[b]; });
  int up = order[0];
  std::pair<int, int> ends = end_pieces(mesh, box, up);
  // Arm span is about the stature, so a T-pose can be as wide as tall. Then the up axis
  // is the one with two feet at one end and a head at the other (the arm span has a hand
  // at each end); failing that, the one across which the body is not mirror-symmetric.
  if (ext[order[0]] < 1.15f * ext[order[1]]) {
    const std::pair<int, int> other = end_pieces(mesh, box, order[1]);
    if (two_feet_at_one_end(other) && !two_feet_at_one_end(ends)) {
      up = order[1];
      ends = other;
    } else if (two_feet_at_one_end(ends) == two_feet_at_one_end(other)) {
      auto axis = [](int i) { return Vec3(Vec3::Unit(i)); };
      const double sym0 = mirror_symmetry(pts, {axis(order[0]), axis(order[1]), axis(order[2])}, opt.symmetry_grid);
      const double sym1 = mirror_symmetry(pts, {axis(order[1]), axis(order[0]), axis(order[2])}, opt.symmetry_grid);
      if (sym0 > sym1) {
        up = order[1];
        ends = other;
      }
    }
  }
  // Sign: two feet at the bottom, one head at the top.
  source = "geometry";
  if (two_feet_at_one_end(ends)) return SignedAxis{static_cast<Axis>(up), ends.first == 2 ? 1 : -1};
  if (mesh.meta.declared_up && static_cast<int>(mesh.meta.declared_up->axis) == up) {
    source = "file";
    return *mesh.meta.declared_up;
  }
  // Last resort: torso, arms and head put more of the surface above mid-height than below.
  double mean = 0;
  for (const Vec3& p : pts) mean += p[up];
  mean /= static_cast<double>(std::max<size_t>(1, pts.size()));
  return SignedAxis{static_cast<Axis>(up), mean >= 0.5 * (box.lo[up] + box.hi[up]) ? 1 : -1};
}

// Normal of the body's mirror plane: the horizontal direction of best mirror symmetry,
// searched within 40 degrees of the direction of widest spread (shoulders and arms make
// a body wider than deep; without that bound a body that is nearly front-back symmetric,
// or asymmetric in its limbs, can pass its frontal plane off as the mirror plane).
Vec3 detect_lateral(const std::vector<Vec3>& pts, const Vec3& up, int cells) {
  const Vec3 u = up.unitOrthogonal(), v = up.cross(u);
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const Vec3& p : pts) mean += Eigen::Vector2d(u.dot(p), v.dot(p));
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Vec3& p : pts) {
    const Eigen::Vector2d d = Eigen::Vector2d(u.dot(p), v.dot(p)) - mean;
    cov += d * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const double widest = std::atan2(eig.eigenvectors()(1, 1), eig.eigenvectors()(0, 1));
  auto score = [&](double angle) {
    Vec3 n = static_cast<float>(std::cos(angle)) * u + static_cast<float>(std::sin(angle)) * v;
    return mirror_symmetry(pts, {n, up.cross(n), up}, cells);
  };
  constexpr int kCoarse = 27;  // 3 degree steps over +-40 degrees
  std::vector<double> coarse(kCoarse);
  auto coarse_angle = [&](int i) { return widest + (i - kCoarse / 2) * (M_PI / 60.0); };
  tbb::parallel_for(0, kCoarse, [&](int i) { coarse[i] = score(coarse_angle(i)); });
  const int best = static_cast<int>(std::max_element(coarse.begin(), coarse.end()) - coarse.begin());
  double best_angle = coarse_angle(best), best_score = coarse[best];
  for (int k = -5; k <= 5; ++k) {  // refine to half a degree
    const double a = coarse_angle(best) + k * (M_PI / 360.0);
    const double s = score(a);
    if (s > best_score) best_score = s, best_angle = a;
  }
  return static_cast<float>(std::cos(best_angle)) * u + static_cast<float>(std::sin(best_angle)) * v;
}

}  // namespace

BodyFrame find_body_frame(const Mesh& mesh, const LevelSetEngine& engine, const OrientationOptions& opt) {
  if (mesh.positions.empty() || mesh.triangles.empty())
    throw NotHumanoidError("orientation", "the mesh has no triangles");
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite())
      throw InputError(mesh.meta.source_path.empty() ? "(mesh)" : mesh.meta.source_path,
                       "a vertex has a NaN or infinite coordinate");
  const std::vector<Vec3> pts = sample_points(mesh);
  BodyFrame frame;
  if (opt.up) {
    frame.up = *opt.up;
    frame.up_source = "override";
  } else {
    frame.up = detect_up(mesh, pts, opt, frame.up_source);
  }
  const Vec3 up = frame.up.vector();
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const Vec3& p : mesh.positions) lo = std::min(lo, up.dot(p)), hi = std::max(hi, up.dot(p));
  frame.stature = hi - lo;
  if (!(frame.stature > 0)) throw NotHumanoidError("orientation", "the mesh is flat along its up axis");

  Vec3 forward;
  if (opt.forward) {
    forward = *opt.forward - opt.forward->dot(up) * up;
    if (forward.norm() < 1e-6f)
      throw NotHumanoidError("orientation", "the forward override is parallel to the up axis");
    frame.forward_source = "override";
  } else {
    const Vec3 lateral = detect_lateral(pts, up, opt.symmetry_grid);
    forward = up.cross(lateral);
    // Feet point forward: the lowest band (feet) sits ahead of the band above the ankles.
    const float h = frame.stature;
    const Vec3 feet = section_centre(mesh, engine, up, lo + 0.02f * h);
    const Vec3 shins = section_centre(mesh, engine, up, lo + 0.10f * h);
    if ((feet - shins).dot(forward) < 0) forward = -forward;
    frame.forward_source = "feet";
  }
  frame.forward = forward.normalized();
  frame.left = up.cross(frame.forward);
  frame.rotation.row(0) = -frame.left.transpose();
  frame.rotation.row(1) = frame.forward.transpose();
  frame.rotation.row(2) = up.transpose();
  // Origin: mirror plane (median lateral coordinate), median depth, floor.
  std::vector<float> lateral(pts.size()), depth(pts.size());
  for (size_t i = 0; i < pts.size(); ++i) lateral[i] = frame.left.dot(pts[i]), depth[i] = frame.forward.dot(pts[i]);
  auto median = [](std::vector<float>& v) {
    std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
    return v[v.size() / 2];
  };
  frame.origin = median(lateral) * frame.left + median(depth) * frame.forward + lo * up;
  return frame;
}

Mesh canonical_copy(const Mesh& mesh, const BodyFrame& frame) {
  Mesh out;
  out.triangles = mesh.triangles;
  out.meta = mesh.meta;
  out.positions.resize(mesh.positions.size());
  tbb::parallel_for(size_t(0), mesh.positions.size(),
                    [&](size_t i) { out.positions[i] = frame.to_canonical(mesh.positions[i]); });
  return out;
}

}  // namespace bodyskel
