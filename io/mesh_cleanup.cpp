#include "io/mesh_cleanup.h"

#include "core/error.h"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace bodyskel {

namespace {

constexpr uint32_t kNone = UINT32_MAX;
constexpr size_t kGrain = 1 << 14;

Aabb parallel_bounds(std::span<const Vec3> pts) {
  return tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, pts.size(), kGrain), Aabb{},
      [&](const tbb::blocked_range<size_t>& r, Aabb box) {
        for (size_t i = r.begin(); i < r.end(); ++i) box.extend(pts[i]);
        return box;
      },
      [](Aabb a, const Aabb& b) {
        a.lo = a.lo.cwiseMin(b.lo);
        a.hi = a.hi.cwiseMax(b.hi);
        return a;
      });
}

double diagonal(const Aabb& box) {
  if (!(box.lo.array() <= box.hi.array()).all()) return 0.0;  // empty
  return (box.hi.cast<double>() - box.lo.cast<double>()).norm();
}

double dist2(const Vec3& a, const Vec3& b) { return (a.cast<double>() - b.cast<double>()).squaredNorm(); }

struct Cell {
  int32_t x, y, z;
  bool operator==(const Cell&) const = default;
};

// Open-addressing table from grid cell to the newest kept vertex in it; older kept
// vertices of the cell are chained through `next`. Grows with the number of occupied
// cells (not the number of points) so that it stays as cache-resident as it can.
class CellTable {
 public:
  // Starts at about half a slot per point: room for meshes without duplicates to grow
  // into with one rehash, and enough for STL-like inputs (6 copies a vertex) as is.
  explicit CellTable(size_t points) : slots_(std::bit_ceil(std::max<size_t>(1024, points / 2))) {}

  // Hint that `c` will be looked up soon: the probes are cache misses otherwise.
  void prefetch(const Cell& c) const { __builtin_prefetch(&slots_[hash(c)]); }

  uint32_t head(const Cell& c) const {
    for (size_t i = hash(c);; i = (i + 1) & mask()) {
      const Slot& s = slots_[i];
      if (s.head == kNone) return kNone;
      if (s.cell == c) return s.head;
    }
  }
  uint32_t& head_for_insert(const Cell& c) {
    if (2 * (used_ + 1) > slots_.size()) grow();
    for (size_t i = hash(c);; i = (i + 1) & mask()) {
      Slot& s = slots_[i];
      if (s.head == kNone) {
        s.cell = c;
        ++used_;
        return s.head;
      }
      if (s.cell == c) return s.head;
    }
  }

 private:
  struct Slot {
    Cell cell{0, 0, 0};
    uint32_t head = kNone;
  };
  size_t mask() const { return slots_.size() - 1; }
  size_t hash(const Cell& c) const {
    uint64_t h = uint64_t(uint32_t(c.x)) * 0x9E3779B97F4A7C15ull;
    h ^= uint64_t(uint32_t(c.y)) * 0xC2B2AE3D27D4EB4Full;
    h ^= uint64_t(uint32_t(c.z)) * 0x165667B19E3779F9ull;
    return static_cast<size_t>(h ^ (h >> 29)) & mask();
  }
  void grow() {
    std::vector<Slot> old(slots_.size() * 2);
    old.swap(slots_);
    for (const Slot& s : old) {
      if (s.head == kNone) continue;
      size_t i = hash(s.cell);
      while (slots_[i].head != kNone) i = (i + 1) & mask();
      slots_[i] = s;
    }
  }
  std::vector<Slot> slots_;
  size_t used_ = 0;
};

}  // namespace

namespace {

std::vector<uint32_t> weld_map_in_box(std::span<const Vec3> points, double distance, const Aabb& box) {
  const size_t n = points.size();
  std::vector<uint32_t> map(n);
  if (n == 0) return map;
  const double diag = diagonal(box);
  // Cells 16x the weld distance: a vertex is within `distance` of a cell border on some
  // axis only ~1/8 of the time per axis, so it usually probes a single cell. The floor
  // keeps cell indices within int32 whatever the tolerance.
  double cell = std::max(16.0 * distance, diag * std::ldexp(1.0, -30));
  if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
  const double inv_cell = 1.0 / cell;
  const Eigen::Vector3d lo = box.lo.cast<double>();
  // A neighbour cell is probed when the vertex is within `distance` of the shared face,
  // judged on the fractional cell coordinate with a margin far above its rounding error
  // (cell coordinates stay below 2^31, so that error is below 2^-21): probing a cell
  // too many is harmless, missing one is not.
  const double near = distance * inv_cell + 1e-3;

  // Per vertex, in parallel: its cell, and which neighbour cells lie within `distance`
  // (bit 2a: below on axis a, bit 2a+1: above).
  std::vector<Cell> home(n);
  std::vector<uint8_t> reach(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kGrain), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) {
      int32_t c[3];
      uint8_t bits = 0;
      for (int a = 0; a < 3; ++a) {
        const double t = (double(points[i][a]) - lo[a]) * inv_cell;
        const double f = std::floor(t);
        c[a] = static_cast<int32_t>(f);
        if (distance > 0.0 && t - f < near) bits |= uint8_t(1u << (2 * a));
        if (distance > 0.0 && t - f > 1.0 - near) bits |= uint8_t(2u << (2 * a));
      }
      home[i] = {c[0], c[1], c[2]};
      reach[i] = bits;
    }
  });

  // Sequential: whether vertex i is kept depends on every earlier decision.
  CellTable table(n);
  std::vector<uint32_t> next(n, kNone);
  const double d2 = distance * distance;
  constexpr size_t kAhead = 16;
  for (size_t i = 0; i < n; ++i) {
    if (i + kAhead < n) table.prefetch(home[i + kAhead]);
    const Vec3& p = points[i];
    const Cell h = home[i];
    uint32_t best = kNone;
    auto scan = [&](uint32_t head) {
      for (uint32_t r = head; r != kNone; r = next[r])
        if (r < best && dist2(p, points[r]) <= d2) best = r;
    };
    if (reach[i] == 0) {
      // The common case: one cell, found or created with a single probe sequence.
      uint32_t& head = table.head_for_insert(h);
      scan(head);
      if (best == kNone) {
        next[i] = head;
        head = static_cast<uint32_t>(i);
      }
    } else {
      const uint8_t b = reach[i];
      for (int32_t x = h.x - (b & 1 ? 1 : 0); x <= h.x + (b & 2 ? 1 : 0); ++x)
        for (int32_t y = h.y - (b & 4 ? 1 : 0); y <= h.y + (b & 8 ? 1 : 0); ++y)
          for (int32_t z = h.z - (b & 16 ? 1 : 0); z <= h.z + (b & 32 ? 1 : 0); ++z) scan(table.head({x, y, z}));
      if (best == kNone) {
        uint32_t& head = table.head_for_insert(h);
        next[i] = head;
        head = static_cast<uint32_t>(i);
      }
    }
    map[i] = best == kNone ? static_cast<uint32_t>(i) : best;
  }
  return map;
}

}  // namespace

std::vector<uint32_t> weld_map(std::span<const Vec3> points, double distance) {
  return weld_map_in_box(points, distance, parallel_bounds(points));
}

std::vector<uint32_t> weld_map_reference(std::span<const Vec3> points, double distance) {
  std::vector<uint32_t> map(points.size());
  std::vector<uint32_t> kept;
  const double d2 = distance * distance;
  for (size_t i = 0; i < points.size(); ++i) {
    auto hit = std::find_if(kept.begin(), kept.end(), [&](uint32_t r) { return dist2(points[i], points[r]) <= d2; });
    if (hit != kept.end()) {
      map[i] = *hit;  // `kept` is ascending: the first hit is the lowest index
    } else {
      map[i] = static_cast<uint32_t>(i);
      kept.push_back(static_cast<uint32_t>(i));
    }
  }
  return map;
}

double zero_area_threshold(const Aabb& box, double relative_tolerance) {
  const double d = relative_tolerance * diagonal(box);
  return d * d;
}

bool is_degenerate(const Mesh& m, const Tri& t, double twice_area_threshold) {
  if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) return true;
  const Eigen::Vector3d a = m.positions[t[0]].cast<double>();
  const Eigen::Vector3d e1 = m.positions[t[1]].cast<double>() - a;
  const Eigen::Vector3d e2 = m.positions[t[2]].cast<double>() - a;
  return e1.cross(e2).norm() <= twice_area_threshold;
}

CleanupReport weld_and_clean(Mesh& m, const LoadOptions& opt) {
  if (!(opt.weld_tolerance >= 0.0) || !std::isfinite(opt.weld_tolerance))
    throw std::invalid_argument("LoadOptions::weld_tolerance must be a finite number >= 0");
  CleanupReport report;
  const uint32_t n = m.vertex_count();
  const size_t nt = m.triangles.size();
  report.input_vertices = n;
  report.input_triangles = static_cast<uint32_t>(nt);
  const std::string where = m.meta.source_path.empty() ? std::string("<mesh>") : m.meta.source_path;

  const size_t bad = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(0, n, kGrain), size_t(SIZE_MAX),
      [&](const tbb::blocked_range<size_t>& r, size_t first) {
        for (size_t i = r.begin(); i < r.end() && i < first; ++i)
          if (!m.positions[i].allFinite()) return i;
        return first;
      },
      [](size_t a, size_t b) { return std::min(a, b); });
  if (bad != SIZE_MAX) {
    const Vec3& p = m.positions[bad];
    throw InputError(where, "vertex " + std::to_string(bad) + " has a non-finite coordinate (" +
                                std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " + std::to_string(p.z()) + ")");
  }

  const Aabb box = parallel_bounds(m.positions);
  report.weld_distance = opt.weld ? opt.weld_tolerance * diagonal(box) : 0.0;
  std::vector<uint32_t> rep;
  if (opt.weld) {
    rep = weld_map_in_box(m.positions, report.weld_distance, box);
  } else {
    rep.resize(n);
    std::iota(rep.begin(), rep.end(), 0u);
  }

  // Classify and remap triangles in parallel, then compact in order.
  enum : uint8_t { kKeep = 0, kOutOfRange = 1, kDegenerate = 2 };
  std::vector<uint8_t> status(nt, kKeep);
  const double area_eps = zero_area_threshold(box, opt.weld_tolerance);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, nt, kGrain), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t < r.end(); ++t) {
      Tri f = m.triangles[t];
      if (f[0] >= n || f[1] >= n || f[2] >= n) {
        status[t] = kOutOfRange;
        continue;
      }
      for (uint32_t& v : f) v = rep[v];
      if (opt.drop_degenerate && is_degenerate(m, f, area_eps)) status[t] = kDegenerate;
      m.triangles[t] = f;
    }
  });
  size_t kept_t = 0;
  for (size_t t = 0; t < nt; ++t) {
    if (status[t] == kKeep) m.triangles[kept_t++] = m.triangles[t];
    else if (status[t] == kOutOfRange) ++report.out_of_range_triangles;
    else ++report.degenerate_triangles;
  }
  m.triangles.resize(kept_t);

  // Kept vertices: weld representatives that a kept triangle uses, in original order.
  std::vector<uint8_t> used(n, opt.drop_unreferenced ? 0 : 1);
  if (opt.drop_unreferenced)
    for (const Tri& f : m.triangles) used[f[0]] = used[f[1]] = used[f[2]] = 1;
  std::vector<uint32_t> new_index(n, kNone);
  uint32_t reps = 0, kept_v = 0;
  for (uint32_t i = 0; i < n; ++i) {
    if (rep[i] != i) continue;
    ++reps;
    if (!used[i]) continue;
    new_index[i] = kept_v;
    m.positions[kept_v++] = m.positions[i];
  }
  m.positions.resize(kept_v);
  m.positions.shrink_to_fit();
  tbb::parallel_for(tbb::blocked_range<size_t>(0, kept_t, kGrain), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t t = r.begin(); t < r.end(); ++t)
      for (uint32_t& v : m.triangles[t]) v = new_index[v];
  });

  report.welded_vertices = n - reps;
  report.unreferenced_vertices = reps - kept_v;
  m.meta.welded_vertices = report.welded_vertices;
  m.meta.dropped_triangles = report.dropped_triangles();
  return report;
}

}  // namespace bodyskel
