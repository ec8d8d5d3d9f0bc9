#include "algo/orientation.h"

#include "algo/cross_sections.h"
#include "core/error.h"
#include "core/line_fit.h"
#include "core/median.h"
#include "core/radix_sort.h"

#include <tbb/parallel_for.h>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <numeric>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

namespace bodyskel {

namespace {

// Area samples per mesh: enough to see the gross shape, and to cover every voxel of the
// grid below.
constexpr size_t kAreaSamples = 40000;
// Voxels along the bounding box's diagonal for the surface points.
constexpr float kVoxelsPerDiagonal = 256.0f;

// About kAreaSamples points spread over the surface by area: a densely scanned patch
// weighs what its area does, not what its vertex count does. Deterministic: a triangle
// gets a point each time the running area passes another quantum, placed by the R2
// low-discrepancy sequence.
std::vector<Vec3> area_samples(const Mesh& mesh) {
  std::vector<double> area(mesh.triangle_count());
  tbb::parallel_for(uint32_t(0), mesh.triangle_count(), [&](uint32_t t) { area[t] = mesh.triangle_area(t); });
  double total = 0;
  for (double a : area) total += a;
  const double quantum = total / static_cast<double>(kAreaSamples);
  // The sequence repeats every 4096 points: a table, since fmodf cost 8 % of the
  // orientation at 100k triangles.
  static const std::array<std::array<float, 2>, 4096> r2 = [] {
    std::array<std::array<float, 2>, 4096> t;
    for (size_t k = 0; k < t.size(); ++k) {
      float u = std::fmod(0.5f + 0.75487766f * static_cast<float>(k), 1.0f);
      float v = std::fmod(0.5f + 0.56984029f * static_cast<float>(k), 1.0f);
      if (u + v > 1) u = 1 - u, v = 1 - v;
      t[k] = {u, v};
    }
    return t;
  }();
  std::vector<Vec3> out;
  out.reserve(kAreaSamples + mesh.triangles.size() / 64);
  double running = 0;
  size_t emitted = 0;
  for (uint32_t i = 0; i < mesh.triangle_count(); ++i) {
    const Tri& t = mesh.triangles[i];
    running += area[i];
    if (static_cast<double>(emitted) * quantum >= running) continue;
    const Vec3 &a = mesh.positions[t[0]], &b = mesh.positions[t[1]], &c = mesh.positions[t[2]];
    for (; static_cast<double>(emitted) * quantum < running; ++emitted) {
      const auto [u, v] = r2[emitted % r2.size()];
      out.push_back(a + u * (b - a) + v * (c - a));
    }
  }
  if (out.empty()) out = mesh.positions;  // all triangles degenerate
  return out;
}

// What orientation measures the body by (see area_samples, voxel_points).
struct SurfacePoints {
  std::vector<Vec3> area;    // area_samples
  std::vector<Vec3> voxels;  // voxel_points
};

// The surface as one point per occupied voxel (its centre): the voxels the mesh's
// vertices or the area samples fall in. A crumpled noisy patch, whose area can be ten
// times its extent, weighs its extent, not its area, in the medians, the spread and the
// symmetry grid: with area samples alone such a patch took most of them and turned the
// mirror plane by 90 degrees. Deterministic.
std::vector<Vec3> voxel_points(const Mesh& mesh, const std::vector<Vec3>& samples) {
  const Aabb box = bounds(mesh);  // holds the samples too: they lie on its triangles
  const float voxel = std::max(box.diagonal() / kVoxelsPerDiagonal, 1e-30f);
  std::array<uint64_t, 3> n;
  for (int k = 0; k < 3; ++k) n[k] = static_cast<uint64_t>(box.extent()[k] / voxel) + 1;
  const size_t nv = mesh.positions.size();
  std::vector<uint64_t> keys(nv + samples.size());
  tbb::parallel_for(size_t(0), keys.size(), [&](size_t i) {
    const Vec3& p = i < nv ? mesh.positions[i] : samples[i - nv];
    std::array<uint64_t, 3> c;
    for (int k = 0; k < 3; ++k) c[k] = std::min(n[k] - 1, static_cast<uint64_t>(std::max(0.0f, p[k] - box.lo[k]) / voxel));
    keys[i] = (c[2] * n[1] + c[1]) * n[0] + c[0];
  });
  radix_sort_bits(keys, 0, std::max(1, static_cast<int>(std::bit_width(n[0] * n[1] * n[2]))));
  keys.erase(std::unique(keys.begin(), keys.end()), keys.end());
  std::vector<Vec3> out(keys.size());
  for (size_t i = 0; i < keys.size(); ++i) {
    const uint64_t k = keys[i];
    const Vec3 cell(static_cast<float>(k % n[0]), static_cast<float>((k / n[0]) % n[1]),
                    static_cast<float>(k / (n[0] * n[1])));
    out[i] = box.lo + voxel * (cell + Vec3::Constant(0.5f));
  }
  return out;
}

float median_along(const std::vector<Vec3>& points, const Vec3& axis) {
  std::vector<float> c(points.size());
  for (size_t i = 0; i < points.size(); ++i) c[i] = axis.dot(points[i]);
  return median(c);
}

// Occupancy of `points` in cubic cells sized by their largest extent / `cells`, in the
// frame of the three axes (local x = axes[0]). Along x the cells start at x0; along y
// and z at the points' box. Occupancy, not counts, so a densely sampled or crumpled patch
// weighs no more than its extent.
struct OccupancyGrid {
  int nx = 0, ny = 0, nz = 0;
  std::vector<uint8_t> cells;
  size_t occupied = 0;
  uint8_t at(int ix, int iy, int iz) const { return cells[(static_cast<size_t>(iz) * ny + iy) * nx + ix]; }

  // Intersection over union with the grid's mirror image across the plane at half-cell h
  // from x0 (cell i maps to h - 1 - i; |mirror(A)| = |A|, cells mirrored off the grid
  // being empty there).
  double mirrored_iou(int h) const {
    size_t both = 0;
    for (int iz = 0; iz < nz; ++iz)
      for (int iy = 0; iy < ny; ++iy)
        for (int ix = std::max(0, h - nx); ix < std::min(nx, h); ++ix) both += at(ix, iy, iz) & at(h - 1 - ix, iy, iz);
    return occupied ? static_cast<double>(both) / static_cast<double>(2 * occupied - both) : 0.0;
  }
};

struct GridFrame {
  std::vector<Vec3> local;  // points in the axes' frame
  Aabb box;                 // of `local`
  float size = 0;           // cell edge
  // median_along(points, axes[0]), from the projections already made.
  float median_x() const {
    std::vector<float> x(local.size());
    for (size_t i = 0; i < local.size(); ++i) x[i] = local[i].x();
    return median(x);
  }
};

GridFrame grid_frame(const std::vector<Vec3>& points, const std::array<Vec3, 3>& axes, int cells) {
  GridFrame f;
  f.local.resize(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    f.local[i] = Vec3(axes[0].dot(points[i]), axes[1].dot(points[i]), axes[2].dot(points[i]));
    f.box.extend(f.local[i]);
  }
  f.size = f.box.extent().maxCoeff() / static_cast<float>(cells) * 1.0001f;
  return f;
}

// nx cells along x from x0 (points beyond fall into the end cells).
OccupancyGrid occupancy(const GridFrame& f, float x0, int nx) {
  OccupancyGrid g;
  g.nx = nx;
  g.ny = static_cast<int>(f.box.extent().y() / f.size) + 1;
  g.nz = static_cast<int>(f.box.extent().z() / f.size) + 1;
  g.cells.assign(static_cast<size_t>(g.nx) * g.ny * g.nz, 0);
  for (const Vec3& p : f.local) {
    const int ix = std::clamp(static_cast<int>(std::floor((p.x() - x0) / f.size)), 0, nx - 1);
    const int iy = std::min(static_cast<int>((p.y() - f.box.lo.y()) / f.size), g.ny - 1);
    const int iz = std::min(static_cast<int>((p.z() - f.box.lo.z()) / f.size), g.nz - 1);
    g.cells[(static_cast<size_t>(iz) * g.ny + iy) * nx + ix] = 1;
  }
  g.occupied = static_cast<size_t>(std::count(g.cells.begin(), g.cells.end(), 1));
  return g;
}

// Mirror symmetry of `points` across the plane axes[0] = median: high for the sagittal
// plane of a body, low across its height. The grid is centred on the plane (an odd
// number of cells along x, the middle one straddling it), so the mirror is exact.
double mirror_symmetry(const std::vector<Vec3>& points, const std::array<Vec3, 3>& axes, int cells) {
  const GridFrame f = grid_frame(points, axes, cells);
  const float plane = f.median_x();
  const float half_width = std::max(plane - f.box.lo.x(), f.box.hi.x() - plane);
  const int nx = 2 * static_cast<int>(std::ceil(half_width / f.size)) + 1;
  return occupancy(f, plane - (static_cast<float>(nx / 2) + 0.5f) * f.size, nx).mirrored_iou(nx);
}

// Planes across `dir` at `spacing`, sliced and read into regions that keep any outline (a
// noisy scan's foot outline is ragged, but still a foot), with the raw slice segments.
// `inner`: a loop around others is dropped, not merged with them (CrossSectionOptions::inner).
struct LooseSections {
  LevelSets sets;
  std::vector<PlaneSection> planes;
};
LooseSections loose_sections(const Mesh& mesh, const LevelSetEngine& engine, const Vec3& dir,
                             const LevelSpacing& spacing, float scale, bool inner) {
  LooseSections out;
  out.sets = engine.compute(LevelSetQuery::slices(mesh, dir, spacing));
  CrossSectionOptions options;
  options.min_circularity = 0;
  options.inner = inner;
  out.planes = build_cross_sections(out.sets, PlaneBasis::for_direction(dir), scale, options);
  return out;
}

// The body's cross-sections at heights lo and lo + step along `up`, from one slicing
// pass: the area-weighted mean of the regions' centroids (area, not curve length: a
// crumpled noisy contour, a densely meshed shoe, is many times longer than its outline),
// and their area. Where a plane has no closed region (a low-poly or torn mesh), the
// length-weighted mean of its slice segments, area 0. A skirt's or dress's loop around
// the legs is dropped: the legs inside it count (with their hem below the knees, 37 of 240
// generated bodies with a skirt and the soles cut 1-8 % up faced backwards, 7 without it,
// as without the skirt; the MakeHuman dress's shins outweighed its feet).
struct SectionCentre {
  Vec3 centre = Vec3::Zero();
  float area = 0;
};

std::array<SectionCentre, 2> section_centres(const Mesh& mesh, const LevelSetEngine& engine, const Vec3& up,
                                             float lo, float step, float stature) {
  const auto [sets, planes] = loose_sections(mesh, engine, up, LevelSpacing{lo, step, 2}, stature, true);
  const PlaneBasis basis = PlaneBasis::for_direction(up);
  std::array<SectionCentre, 2> out;
  for (uint32_t k = 0; k < 2; ++k) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    double area = 0;
    for (const Region& r : planes[k].regions)
      if (r.kept) sum += static_cast<double>(r.area) * r.centroid.cast<double>(), area += r.area;
    if (area > 0) {
      const Vec2 c = (sum / area).cast<float>();
      out[k] = {c.x() * basis.e1 + c.y() * basis.e2 + planes[k].value * up, static_cast<float>(area)};
      continue;
    }
    Vec3d curve = Vec3d::Zero();
    double length = 0;
    for (const LevelSegment& s : sets.level(k)) {
      const double l = (s.b - s.a).norm();
      curve += 0.5 * l * (s.a + s.b).cast<double>();
      length += l;
    }
    if (length > 0) out[k].centre = (curve / length).cast<float>();
  }
  return out;
}

// Cross-sections near both ends of an axis: how many separate regions each plane shows
// (body_region_areas) and the largest one's area.
struct EndSections {
  std::array<int, 2> regions{};    // low end, high end
  std::array<float, 2> largest{};  // area of the largest region
  bool two_feet_at_one_end() const {
    return regions[0] != regions[1] && (regions[0] == 2 || regions[1] == 2);
  }
  float area() const { return largest[0] + largest[1]; }
};

// Areas of a plane's kept regions, largest first, without crumbs under a tenth of the
// largest.
std::vector<float> body_region_areas(const PlaneSection& plane) {
  std::vector<float> areas;
  for (const Region& r : plane.regions)
    if (r.kept) areas.push_back(r.area);
  std::sort(areas.rbegin(), areas.rend());
  while (!areas.empty() && areas.back() < 0.1f * areas.front()) areas.pop_back();
  return areas;
}

// End sections of axis `a`, 3 % of the extent in. Regions, not mesh pieces: shoes or
// clothes as separate shells, a hole, or a densely scanned patch do not change what a
// slice through two feet shows.
EndSections end_sections(const Mesh& mesh, const LevelSetEngine& engine, const Aabb& box, int a) {
  const float extent = box.hi[a] - box.lo[a];
  const Vec3 dir = Vec3::Unit(a);
  const LevelSpacing spacing{box.lo[a] + 0.03f * extent, 0.94f * extent, 2};
  const std::vector<PlaneSection> planes = loose_sections(mesh, engine, dir, spacing, extent, false).planes;
  EndSections out;
  for (int end = 0; end < 2; ++end) {
    const std::vector<float> areas = body_region_areas(planes[end]);
    out.regions[end] = static_cast<int>(areas.size());
    out.largest[end] = areas.empty() ? 0.0f : areas.front();
  }
  return out;
}

// Planes this far in from each end of the up axis (fractions of its extent) where a
// standing body shows its two legs at one end and its head and neck at the other.
constexpr std::array<float, 4> kLegPlanes = {0.05f, 0.10f, 0.15f, 0.20f};
// Two regions are a pair of legs when the smaller has at least this share of the larger
// (not a torso and an arm).
constexpr float kLegPairRatio = 0.3f;

// +1 when the low end of axis `a` holds the legs, -1 the high end: two regions of like
// size on at least two of the kLegPlanes planes at that end and on none at the other.
// Empty otherwise (legs together or under a dress to the floor). Catches what the two
// end sections miss: a foot lifted off the floor, shoes fused by a skirt.
std::optional<int> legs_end(const Mesh& mesh, const LevelSetEngine& engine, const Aabb& box, int a) {
  const float extent = box.hi[a] - box.lo[a];
  const float step = kLegPlanes[1] - kLegPlanes[0];
  std::array<int, 2> pairs{};  // low end, high end
  for (int end = 0; end < 2; ++end) {
    const float first = end == 0 ? box.lo[a] + kLegPlanes.front() * extent : box.hi[a] - kLegPlanes.back() * extent;
    const LevelSpacing spacing{first, step * extent, static_cast<uint32_t>(kLegPlanes.size())};
    for (const PlaneSection& plane : loose_sections(mesh, engine, Vec3::Unit(a), spacing, extent, false).planes) {
      const std::vector<float> areas = body_region_areas(plane);
      pairs[end] += areas.size() == 2 && areas[1] >= kLegPairRatio * areas[0];
    }
  }
  if (pairs[0] >= 2 && pairs[1] == 0) return 1;
  if (pairs[1] >= 2 && pairs[0] == 0) return -1;
  return std::nullopt;
}

// Up to this ratio of the two longest extents, either may be the stature (see detect_up).
constexpr float kSpanOverStature = 1.3f;
// End sections this many times larger along one axis than along the other mark it as
// the stature's (see detect_up).
constexpr float kEndAreaRatio = 3.0f;

SignedAxis detect_up(const Mesh& mesh, const LevelSetEngine& engine, const SurfacePoints& surface,
                     const OrientationOptions& opt, std::string& source) {
  const std::vector<Vec3>& pts = surface.voxels;
  const Aabb box = bounds(mesh);
  const Vec3 ext = box.extent();
  std::array<int, 3> order = {0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return ext[a] > ext[b]; });
  int up = order[0];
  EndSections ends = end_sections(mesh, engine, box, up);
  // Arm span is about the stature, so a T-pose can be as wide as tall, or wider: up to
  // 1.15 x on the generator's long-armed bodies, more with spread fingers. Then the up
  // axis is the one with two feet at one end and a head at the other (the arm span has a
  // hand at each end); failing that (feet together, or fused by a skirt or shoe shells),
  // the one whose end sections are much the larger (a head and feet against two sets of
  // finger tips); failing that, the one across which the body is not mirror-symmetric.
  // Standing bodies with lowered arms are over twice as tall as wide.
  if (ext[order[0]] < kSpanOverStature * ext[order[1]]) {
    const EndSections other = end_sections(mesh, engine, box, order[1]);
    bool swap = false;
    if (other.two_feet_at_one_end() != ends.two_feet_at_one_end()) {
      swap = other.two_feet_at_one_end();
    } else if (std::max(ends.area(), other.area()) > kEndAreaRatio * std::min(ends.area(), other.area())) {
      swap = other.area() > ends.area();
    } else {
      auto axis = [](int i) { return Vec3(Vec3::Unit(i)); };
      const double sym0 = mirror_symmetry(pts, {axis(order[0]), axis(order[1]), axis(order[2])}, opt.symmetry_grid);
      const double sym1 = mirror_symmetry(pts, {axis(order[1]), axis(order[0]), axis(order[2])}, opt.symmetry_grid);
      swap = sym0 > sym1;
    }
    if (swap) {
      up = order[1];
      ends = other;
    }
  }
  // Sign: two feet at the bottom, one head at the top; else two legs above the bottom.
  source = "geometry";
  if (ends.two_feet_at_one_end()) return SignedAxis{static_cast<Axis>(up), ends.regions[0] == 2 ? 1 : -1};
  if (const std::optional<int> sign = legs_end(mesh, engine, box, up)) return SignedAxis{static_cast<Axis>(up), *sign};
  if (mesh.meta.declared_up && static_cast<int>(mesh.meta.declared_up->axis) == up) {
    source = "file";
    return *mesh.meta.declared_up;
  }
  // Last resort: torso, arms and head put more of the surface above mid-height than below
  // (a guess: a dress to the floor puts more below; see BodyFrame::up_sign_guessed).
  source = "surface";
  double mean = 0;
  for (const Vec3& p : surface.area) mean += p[up];
  mean /= static_cast<double>(std::max<size_t>(1, surface.area.size()));
  return SignedAxis{static_cast<Axis>(up), mean >= 0.5 * (box.lo[up] + box.hi[up]) ? 1 : -1};
}

// The angle of the highest score: a coarse scan, then a finer one around the coarse best,
// each TBB-parallel. Ties go to the coarse best, then to the first fine angle.
struct AngleSearch {
  double centre = 0;       // radians
  double coarse_step = 0;  // coarse_count angles at this step, centred on `centre`
  int coarse_count = 1;    // odd
  double fine_step = 0;    // 2 * fine_reach + 1 angles at this step around the coarse best
  int fine_reach = 0;
};

template <typename Score>
double best_angle(const AngleSearch& s, const Score& score) {
  auto scan = [&](double centre, double step, int count) {
    std::vector<double> values(count);
    tbb::parallel_for(0, count, [&](int i) { values[i] = score(centre + (i - count / 2) * step); });
    return values;
  };
  const std::vector<double> coarse = scan(s.centre, s.coarse_step, s.coarse_count);
  const int best = static_cast<int>(std::max_element(coarse.begin(), coarse.end()) - coarse.begin());
  const double coarse_best = s.centre + (best - s.coarse_count / 2) * s.coarse_step;
  const std::vector<double> fine = scan(coarse_best, s.fine_step, 2 * s.fine_reach + 1);
  double angle = coarse_best, value = coarse[best];
  for (int k = 0; k <= 2 * s.fine_reach; ++k)
    if (fine[k] > value) value = fine[k], angle = coarse_best + (k - s.fine_reach) * s.fine_step;
  return angle;
}

constexpr double kDegree = M_PI / 180.0;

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
  // +-40 degrees in 3 degree steps, refined to half a degree.
  const double angle = best_angle({widest, 3 * kDegree, 27, 0.5 * kDegree, 5}, [&](double a) {
    Vec3 n = static_cast<float>(std::cos(a)) * u + static_cast<float>(std::sin(a)) * v;
    return mirror_symmetry(pts, {n, up.cross(n), up}, cells);
  });
  return static_cast<float>(std::cos(angle)) * u + static_cast<float>(std::sin(angle)) * v;
}

// The mirror plane across `lateral`: the median of the surface samples, moved to the
// offset of best mirror symmetry within 15 % of stature. A large patch off to one side (a
// crumpled noisy scan patch, a bag) pulls the median; the occupancy does not care. One
// occupancy grid, planes tried at half-cell steps: mirroring across the plane at half-cell
// h maps lateral cell i to h - 1 - i, and |mirror(A)| = |A|.
struct MirrorPlane {
  float offset = 0;     // along lateral
  double symmetry = 0;  // the occupancy's intersection over union with its mirror image
};

MirrorPlane mirror_plane(const std::vector<Vec3>& pts, const Vec3& lateral, const Vec3& up, float stature, int cells) {
  const GridFrame f = grid_frame(pts, {lateral, up.cross(lateral), up}, cells);
  const OccupancyGrid grid = occupancy(f, f.box.lo.x(), static_cast<int>(f.box.extent().x() / f.size) + 1);
  const int centre = static_cast<int>(std::lround(2 * (f.median_x() - f.box.lo.x()) / f.size));
  const int reach = static_cast<int>(std::ceil(2 * 0.15f * stature / f.size));
  std::vector<double> score(2 * reach + 1);
  tbb::parallel_for(0, 2 * reach + 1, [&](int i) { score[i] = grid.mirrored_iou(centre - reach + i); });
  // Ties (a flat optimum) go to the plane nearest the median.
  int best = reach;
  for (int i = 0; i <= 2 * reach; ++i)
    if (score[i] > score[best] || (score[i] == score[best] && std::abs(i - reach) < std::abs(best - reach))) best = i;
  return {f.box.lo.x() + 0.5f * static_cast<float>(centre - reach + best) * f.size, score[best]};
}

// The roll that makes `lateral`, turned towards `up` by it, the normal of the best mirror
// plane (which then holds up turned by as much): a body leaning sideways in the input's
// frame, whose mirror plane, held square to an up off by the lean, cuts it aslant. Each
// roll scored at its plane's best offset: at the median a patch beside the body pulled
// the plane off it, and a roll that moved the median back looked better. Searched over
// +-16 degrees in 2 degree steps, refined to half a degree (7-9 ms: the surface points
// are one per voxel, ~25k whatever the mesh's size).
double mirror_roll(const std::vector<Vec3>& pts, const Vec3& up, const Vec3& lateral, float stature, int cells) {
  return best_angle({0.0, 2 * kDegree, 17, 0.5 * kDegree, 2}, [&](double roll) {
    const float c = static_cast<float>(std::cos(roll)), s = static_cast<float>(std::sin(roll));
    return mirror_plane(pts, c * lateral + s * up, c * up - s * lateral, stature, cells).symmetry;
  });
}

// The points' principal axes (rows, by decreasing spread, unit, right-handed), the
// variance along each and the points' mean.
struct PrincipalAxes {
  Eigen::Matrix3f axes;
  Vec3 variance;
  Vec3 mean;
};

PrincipalAxes principal_axes(const std::vector<Vec3>& pts) {
  const PointSpread<double> s = point_spread<double>(pts);  // eigenvalues ascending
  PrincipalAxes out;
  out.axes.row(0) = s.axes.col(2).cast<float>().transpose();
  out.axes.row(1) = s.axes.col(1).cast<float>().transpose();
  out.axes.row(2) = out.axes.row(0).cross(out.axes.row(1));
  out.variance = s.eigenvalues.reverse().cast<float>() / static_cast<float>(std::max<size_t>(1, pts.size()));
  out.mean = s.mean.cast<float>();
  return out;
}

// The body's axes, with what lies far from its length left out: twice, the principal
// axes of the three quarters of the points nearest the longest axis' line. A prop or a
// debris patch beside the body (or a T-pose's arms) leans the plain principal axes (a
// crumpled sheet beside mh_male's hip, half the body's area: 9 degrees), the trunk and
// legs do not.
PrincipalAxes body_axes(const std::vector<Vec3>& pts) {
  PrincipalAxes pa = principal_axes(pts);
  std::vector<std::pair<float, size_t>> off(pts.size());
  std::vector<Vec3> near;
  for (int pass = 0; pass < 2 && pts.size() >= 16; ++pass) {
    const Vec3 dir = pa.axes.row(0).transpose();
    for (size_t i = 0; i < pts.size(); ++i) {
      const Vec3 d = pts[i] - pa.mean;
      off[i] = {(d - d.dot(dir) * dir).squaredNorm(), i};
    }
    const size_t keep = pts.size() * 3 / 4;
    std::nth_element(off.begin(), off.begin() + static_cast<std::ptrdiff_t>(keep), off.end());
    near.clear();
    for (size_t k = 0; k < keep; ++k) near.push_back(pts[off[k].second]);
    pa = principal_axes(near);
  }
  return pa;
}

// A longest axis this much the longest (variance over the next one's) is the body's length;
// below it (a sphere, a cube, a blob) the axes are a matter of chance and the input's own
// axes stand. A standing body's trimmed length: 5-32 times (the variance) its width, on
// the seven real models and 240 generated bodies (2026-12-13).
constexpr float kLengthOverWidth = 1.5f;

// How far (fraction of stature) the feet's section centre must lie ahead of the shins' to
// show the facing direction. Measured 2026-12-24: 0.023-0.036 on the seven real models (the
// same as dense scans), 0.019-0.045 on 220 generated bodies (every pose, trait, artefact
// and frame); with the soles cut off 2-6 % of stature up (scanners that lose the feet at
// the floor), 0.002-0.007 or the wrong way, and the shanks decide.
constexpr float kFeetAheadMin = 0.012f;
// The feet are there when their section (kFeetHeight above the lowest point) has at least
// this many times the area of the shins' (kShinsHeight). A foot's section is some three
// times a shin's; where the feet are cut off, the lowest section is an ankle's stub, about
// half the shin's, and the centres' offset reads the shank's slant instead, which points
// the other way (measured 2026-12-24 on 60 generated bodies and the seven real models:
// intact 2.4-6.4 for nine in ten, the lowest 0.15 under a floor-length dress before
// section_centres dropped the dress's loop; soles cut 2-8 % of stature up, 0.4-0.6 for
// most, at most 3.0, and the feet's offset wrong in one in three, cesiumman's and ninja's
// by more than kFeetAheadMin). A feet section that closes nowhere (area 0: torn, by a
// hole in each sole, or a low-poly mesh) leaves it to the feet's offset too: a stub left
// by cut soles closes (the harness of kShanksLeanMin's figures never saw one open), and the
// shanks can lean the wrong way (an adult with its thighs pressed together and holes of
// 3.3 % of stature in both soles: feet 0.037 ahead, shanks 0.006 back).
constexpr float kFeetAreaOverShins = 1.5f;
constexpr float kFeetHeight = 0.02f, kShinsHeight = 0.10f;
// Without the feet, the knees (kKneesHeight above the lowest point) lie ahead of the
// ankles' stubs (kAnklesHeight): a standing body's shanks lean forward, and the calves bulge
// behind the ankles. Measured 2026-12-24 on the same bodies with the soles cut 1-8 % of
// stature up: 1 of 67 facing backwards at each cut height up to 6 %, 3 at 8 % (the feet's
// offset alone: 13-21 of the 60 generated bodies wrong from 2 % up).
constexpr float kAnklesHeight = 0.07f, kKneesHeight = 0.28f;
// Shanks that lean less than kShanksLeanMin (fraction of stature) say little; there the
// feet's offset decides where it is kFeetAheadMin or more and their section is at least
// kNoStubAreaOverShins times the shins' (an ankle's stub is about half). A cartoon's thick
// shins fail the area test above (its foot, 0.1 of the stature long, has 1.2 times the
// shin's section) with the feet well ahead (0.027), and its short legs put kKneesHeight on
// the thigh, 0.0003 ahead of the ankles, the wrong way once in two. Measured 2026-12-25 on
// 40 generated bodies (half cartoons) intact and with the soles cut 1-8 % of stature up,
// and the seven real models cut so: where the shanks leaned under 0.004 and the feet's
// offset reached kFeetAheadMin, the offset was wrong only on cesiumman cut 6 % up, whose
// stub has 0.89 of the shins' section.
constexpr float kShanksLeanMin = 0.004f;
constexpr float kNoStubAreaOverShins = 1.0f;

// Turns the orthonormal pair (a, b) by `angle` in their plane, a towards b.
void turn_pair(Vec3& a, Vec3& b, double angle) {
  const float c = static_cast<float>(std::cos(angle)), s = static_cast<float>(std::sin(angle));
  const Vec3 turned_a = (c * a + s * b).normalized();
  b = (c * b - s * a).normalized();
  a = turned_a;
}

// The body's forward lean, radians: the angle at the centre of its shins' section between
// up and the body's centre (the mean of its surface points), in the plane of up and
// forward (both unit).
double balance_lean(const std::vector<Vec3>& pts, const Vec3& shins, const Vec3& up, const Vec3& forward) {
  Vec3d centre = Vec3d::Zero();
  for (const Vec3& p : pts) centre += p.cast<double>();
  const Vec3 v = (centre / static_cast<double>(std::max<size_t>(pts.size(), 1))).cast<float>() - shins;
  return std::atan2(v.dot(forward), v.dot(up));
}

// Up for a body whose principal axes are tilted off the input's: detect_up on a copy
// turned onto those axes (so its axis-aligned slices and extents see the body upright),
// turned back.
Vec3 tilted_up(const Mesh& mesh, const LevelSetEngine& engine, const Eigen::Matrix3f& axes,
               const OrientationOptions& opt, std::string& source) {
  Mesh turned;
  turned.triangles = mesh.triangles;
  turned.positions.resize(mesh.positions.size());
  tbb::parallel_for(size_t(0), mesh.positions.size(), [&](size_t i) { turned.positions[i] = axes * mesh.positions[i]; });
  SurfacePoints surface;
  surface.area = area_samples(turned);
  surface.voxels = voxel_points(turned, surface.area);
  const SignedAxis up = detect_up(turned, engine, surface, opt, source);
  source += ", tilted";
  return axes.transpose() * up.vector();
}

// The lowest and the highest of the vertices along `dir`.
std::pair<float, float> span_along(const Mesh& mesh, const Vec3& dir) {
  float lo = std::numeric_limits<float>::infinity(), hi = -lo;
  for (const Vec3& p : mesh.positions) lo = std::min(lo, dir.dot(p)), hi = std::max(hi, dir.dot(p));
  return {lo, hi};
}

// The input axis nearest to a direction.
SignedAxis nearest_axis(const Vec3& d) {
  Eigen::Index i;
  d.cwiseAbs().maxCoeff(&i);
  return SignedAxis{static_cast<Axis>(i), d[i] >= 0 ? 1 : -1};
}

}  // namespace

BodyFrame find_body_frame(const Mesh& mesh, const LevelSetEngine& engine, const OrientationOptions& opt) {
  if (mesh.positions.empty() || mesh.triangles.empty())
    throw NotHumanoidError("orientation", "the mesh has no triangles");
  for (const Vec3& p : mesh.positions)
    if (!p.allFinite())
      throw InputError(mesh.meta.source_path.empty() ? "(mesh)" : mesh.meta.source_path,
                       "a vertex has a NaN or infinite coordinate");
  SurfacePoints surface;
  surface.area = area_samples(mesh);
  surface.voxels = voxel_points(mesh, surface.area);
  const std::vector<Vec3>& pts = surface.voxels;
  BodyFrame frame;
  Vec3 up;
  const PrincipalAxes body = body_axes(pts);
  const bool has_length = body.variance[0] >= kLengthOverWidth * body.variance[1];
  if (opt.up) {
    frame.up = *opt.up;
    frame.up_source = "override";
    up = frame.up.vector();
  } else if (!has_length ||
             body.axes.row(0).cwiseAbs().maxCoeff() >= std::cos(opt.axis_snap_deg * static_cast<float>(M_PI) / 180.0f)) {
    frame.up = detect_up(mesh, engine, surface, opt, frame.up_source);
    up = frame.up.vector();
  } else {
    up = tilted_up(mesh, engine, body.axes, opt, frame.up_source);
    frame.up = nearest_axis(up);
  }
  // A floor's normal near the detected up is up (OrientationOptions::floor_normal).
  bool on_floor = false;
  if (!opt.up && opt.floor_normal) {
    const Vec3 floor = opt.floor_normal->normalized();
    if (std::abs(floor.dot(up)) >= std::cos(opt.floor_max_deg * kDegree)) {
      // A guessed sign yields to the side of the floor the body is on.
      const bool guessed = frame.up_sign_guessed();
      up = floor.dot(up) >= 0 || guessed ? floor : Vec3(-floor);
      frame.up = nearest_axis(up);
      frame.up_source = guessed ? "floor" : frame.up_source + ", floor";
      on_floor = true;
    }
  }
  // Not a structured binding: the lambda below captures them (older compilers refuse).
  float lo = 0, hi = 0;
  std::tie(lo, hi) = span_along(mesh, up);
  if (!(hi > lo)) throw NotHumanoidError("orientation", "the mesh is flat along its up axis");
  frame.stature = hi - lo;
  // After up has turned: its nearest axis, why it turned, the body's extent along it.
  const auto turned = [&](const char* why) {
    frame.up = nearest_axis(up);
    frame.up_source += why;
    std::tie(lo, hi) = span_along(mesh, up);
    frame.stature = hi - lo;
  };
  // The mirror plane's normal: detected square to up, or square to the forward override.
  Vec3 lateral;
  if (opt.forward) {
    const Vec3 f = *opt.forward - opt.forward->dot(up) * up;
    if (f.norm() < 1e-6f) throw NotHumanoidError("orientation", "the forward override is parallel to the up axis");
    lateral = f.cross(up).normalized();
  } else {
    lateral = detect_lateral(pts, up, opt.symmetry_grid);
  }
  // A detected up leaning sideways (see OrientationOptions::roll_snap_deg) turns, with the
  // detected mirror plane's normal, by the roll that makes the body symmetric across it;
  // not a blob's (a sphere is as symmetric rolled as not).
  if (!opt.up && !opt.forward && !on_floor && has_length) {
    const double roll = mirror_roll(pts, up, lateral, frame.stature, opt.symmetry_grid);
    if (std::abs(roll) >= opt.roll_snap_deg * kDegree) {
      turn_pair(lateral, up, roll);
      turned(", rolled");
    }
  }

  Vec3 forward = up.cross(lateral).normalized();
  // Feet point forward: the lowest band (feet) sits ahead of the band above the ankles,
  // whose centre is also where the balance check stands the body. Without feet, the knees
  // lean ahead of the ankles.
  const bool balance = !opt.up && !on_floor && has_length;
  const float h = frame.stature;
  std::array<SectionCentre, 2> bands{};
  if (!opt.forward || balance)
    bands = section_centres(mesh, engine, up, lo + kFeetHeight * h, (kShinsHeight - kFeetHeight) * h, h);
  const Vec3 shins = bands[1].centre;
  if (opt.forward) {
    frame.forward_source = "override";
  } else {
    const float ahead = (bands[0].centre - shins).dot(forward);
    const bool feet_shown = bands[0].area >= kFeetAreaOverShins * bands[1].area || !(bands[0].area > 0);
    if (feet_shown && std::abs(ahead) >= kFeetAheadMin * h) {
      if (ahead < 0) forward = -forward;
      frame.forward_source = "feet";
    } else {
      const auto [ankles, knees] =
          section_centres(mesh, engine, up, lo + kAnklesHeight * h, (kKneesHeight - kAnklesHeight) * h, h);
      const float lean = (knees.centre - ankles.centre).dot(forward);
      const bool feet = std::abs(lean) < kShanksLeanMin * h && std::abs(ahead) >= kFeetAheadMin * h &&
                        bands[0].area >= kNoStubAreaOverShins * bands[1].area;
      if ((feet ? ahead : lean) < 0) forward = -forward;
      frame.forward_source = feet ? "feet" : "shanks";
    }
  }
  // A standing body's centre above its feet (OrientationOptions::balance_max_deg).
  if (balance) {
    const double turn = balance_lean(pts, shins, up, forward) - opt.balance_nominal_deg * kDegree;
    if (std::abs(turn) > opt.balance_max_deg * kDegree) {
      turn_pair(up, forward, turn);
      turned(", balanced");
    }
  }
  frame.forward = forward;
  frame.left = up.cross(frame.forward);
  frame.rotation.row(0) = -frame.left.transpose();
  frame.rotation.row(1) = frame.forward.transpose();
  frame.rotation.row(2) = up.transpose();
  // Origin: mirror plane (best symmetry near the median lateral coordinate), median
  // depth, floor.
  const float mirror = mirror_plane(pts, frame.left, up, frame.stature, opt.symmetry_grid).offset;
  frame.origin = mirror * frame.left + median_along(pts, frame.forward) * frame.forward + lo * up;
  return frame;
}

BodyFrame reversed_facing(BodyFrame frame) {
  frame.forward = -frame.forward;
  frame.left = -frame.left;
  frame.rotation.row(0) = -frame.rotation.row(0);
  frame.rotation.row(1) = -frame.rotation.row(1);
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
