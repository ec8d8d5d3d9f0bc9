#include "io/mesh_cleanup.h"

#include "core/error.h"
#include "core/radix_sort.h"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_reduce.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <functional>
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

uint64_t cell_hash(const Cell& c) {
  uint64_t h = uint64_t(uint32_t(c.x)) * 0x9E3779B97F4A7C15ull;
  h ^= uint64_t(uint32_t(c.y)) * 0xC2B2AE3D27D4EB4Full;
  h ^= uint64_t(uint32_t(c.z)) * 0x165667B19E3779F9ull;
  return h ^ (h >> 29);
}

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
  size_t hash(const Cell& c) const { return static_cast<size_t>(cell_hash(c)) & mask(); }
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

// Every vertex by grid cell, built by all threads: the vertices sorted by the top bits of
// their cell's hash (a bucket; about one cell each), in index order within a bucket, and
// a directory to where each bucket starts. Cells whose buckets collide share them; the
// weld checks distances, so that only costs comparisons.
class CellIndex {
 public:
  // The key of vertex v in cell c.
  static uint64_t key(const Cell& c, size_t v) { return uint64_t(hash32(c)) << 32 | v; }

  // keys: key(cell of v, v) at v.
  explicit CellIndex(std::vector<uint64_t> keys)
      : keys_(std::move(keys)), bits_(std::clamp(int(std::bit_width(keys_.size())), 10, 32)),
        dir_((size_t(1) << bits_) + 1) {
    const size_t n = keys_.size();
    radix_sort_bits(keys_, 64 - bits_, bits_);  // stable: each bucket in index order
    // dir_[b] = the first position whose bucket is >= b.
    tbb::parallel_for(tbb::blocked_range<size_t>(0, n + 1, kGrain), [&](const tbb::blocked_range<size_t>& r) {
      for (size_t p = r.begin(); p < r.end(); ++p) {
        const size_t from = p == 0 ? 0 : bucket_at(p - 1) + 1, to = p == n ? dir_.size() - 1 : bucket_at(p);
        for (size_t b = from; b <= to; ++b) dir_[b] = static_cast<uint32_t>(p);
      }
    });
  }

  size_t size() const { return keys_.size(); }
  uint32_t vertex(size_t p) const { return static_cast<uint32_t>(keys_[p]); }
  size_t bucket_at(size_t p) const { return bucket(static_cast<uint32_t>(keys_[p] >> 32)); }
  // End of the bucket at p.
  size_t bucket_end(size_t p) const { return dir_[bucket_at(p) + 1]; }

  // f(v) for the vertices v of cell c (and of cells whose hash equals c's) in index
  // order while f returns true.
  template <typename F>
  void scan(const Cell& c, F&& f) const {
    const uint32_t h = hash32(c);
    const size_t b = bucket(h);
    for (size_t p = dir_[b]; p < dir_[b + 1]; ++p)
      if (static_cast<uint32_t>(keys_[p] >> 32) == h && !f(vertex(p))) return;
  }

 private:
  static uint32_t hash32(const Cell& c) { return static_cast<uint32_t>(cell_hash(c) >> 32); }
  size_t bucket(uint32_t h) const { return h >> (32 - bits_); }

  std::vector<uint64_t> keys_;  // cell hash << 32 | vertex
  int bits_;
  std::vector<uint32_t> dir_;
};

// A grid of cells `size` times the weld distance: a vertex is within the distance of a
// face on some axis only 2/size of the time per axis, so it usually looks at a single
// cell; bigger cells hold more vertices each. The floor keeps cell indices within int32
// whatever the tolerance.
class Grid {
 public:
  Grid(double distance, const Aabb& box, double size) : lo_(box.lo.cast<double>()), weld_(distance > 0.0) {
    double cell = std::max(size * distance, diagonal(box) * std::ldexp(1.0, -30));
    if (!(cell > 0.0) || !std::isfinite(cell)) cell = 1.0;
    inv_cell_ = 1.0 / cell;
    // A neighbour cell is looked at when the vertex is within the distance of the
    // shared face, judged on the fractional cell coordinate with a margin far above its
    // rounding error (cell coordinates stay below 2^31, so that error is below 2^-21):
    // looking at a cell too many is harmless, missing one is not.
    near_ = distance * inv_cell_ + 1e-3;
  }

  // p's cell; `reach` gets which neighbour cells lie within the distance (bit 2a: below
  // on axis a, bit 2a+1: above).
  Cell cell(const Vec3& p, uint8_t& reach) const {
    int32_t c[3];
    reach = 0;
    for (int a = 0; a < 3; ++a) {
      const double t = (double(p[a]) - lo_[a]) * inv_cell_;
      // floor(t), without a libm call (|t| < 2^31 + 1 here).
      double f = double(int64_t(t));
      if (f > t) f -= 1;
      c[a] = static_cast<int32_t>(f);
      if (weld_ && t - f < near_) reach |= uint8_t(1u << (2 * a));
      if (weld_ && t - f > 1.0 - near_) reach |= uint8_t(2u << (2 * a));
    }
    return {c[0], c[1], c[2]};
  }
  Cell cell(const Vec3& p) const {
    uint8_t reach;
    return cell(p, reach);
  }

 private:
  Eigen::Vector3d lo_;
  bool weld_;
  double inv_cell_ = 0, near_ = 0;
};

// f(cell) for the cells a vertex in cell h looks at (reach: bit 2a for the neighbour
// below on axis a, bit 2a+1 above), h first.
template <typename F>
void for_each_cell(const Cell& h, uint8_t reach, F&& f) {
  f(h);
  if (reach == 0) return;
  const uint8_t b = reach;
  for (int32_t x = h.x - (b & 1 ? 1 : 0); x <= h.x + (b & 2 ? 1 : 0); ++x)
    for (int32_t y = h.y - (b & 4 ? 1 : 0); y <= h.y + (b & 8 ? 1 : 0); ++y)
      for (int32_t z = h.z - (b & 16 ? 1 : 0); z <= h.z + (b & 32 ? 1 : 0); ++z)
        if (Cell{x, y, z} != h) f(Cell{x, y, z});
}

// The greedy rule one vertex after the other, each looking only at the kept vertices
// of its cells. Cells 16x the distance: a vertex looks at one cell ~2/3 of the time, and
// a cell holds at most a few hundred kept vertices of a surface.
std::vector<uint32_t> weld_sequential(std::span<const Vec3> points, double distance, const Aabb& box) {
  const size_t n = points.size();
  const Grid grid(distance, box, 16.0);
  std::vector<Cell> home(n);
  std::vector<uint8_t> reach(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kGrain), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) home[i] = grid.cell(points[i], reach[i]);
  });
  const double d2 = distance * distance;
  std::vector<uint32_t> map(n);
  CellTable table(n);
  std::vector<uint32_t> next(n, kNone);
  constexpr size_t kAhead = 16;
  for (size_t i = 0; i < n; ++i) {
    if (i + kAhead < n) table.prefetch(home[i + kAhead]);
    const Vec3& p = points[i];
    uint32_t best = kNone;
    auto scan = [&](uint32_t head) {
      for (uint32_t r = head; r != kNone; r = next[r])
        if (r < best && dist2(p, points[r]) <= d2) best = r;
    };
    if (reach[i] == 0) {
      // The common case: one cell, found or created with a single probe sequence.
      uint32_t& head = table.head_for_insert(home[i]);
      scan(head);
      if (best == kNone) {
        next[i] = head;
        head = static_cast<uint32_t>(i);
      }
    } else {
      for_each_cell(home[i], reach[i], [&](const Cell& c) { scan(table.head(c)); });
      if (best == kNone) {
        uint32_t& head = table.head_for_insert(home[i]);
        next[i] = head;
        head = static_cast<uint32_t>(i);
      }
    }
    map[i] = best == kNone ? static_cast<uint32_t>(i) : best;
  }
  return map;
}

// The parallel weld's cells, in weld distances: a vertex looks at other cells ~1/10 of
// the time (each look is a cache miss or two).
constexpr double kParallelCell = 64.0;
// Buckets holding more vertices than this on average are crowded (a weld distance far
// above the point spacing): the parallel passes, whose work grows with a bucket's
// vertices, then give way to weld_sequential, which only looks at kept ones.
constexpr size_t kCrowded = 8;

// The greedy rule (see the header), in two passes.
//  1. In parallel, each bucket of the cell index in index order: a vertex is settled
//     there when its earlier neighbours in other cells cannot change the answer (it has
//     none, or they all come after the lowest kept earlier neighbour in its bucket). For
//     most meshes that settles nearly every vertex: other cells are only looked at for
//     vertices within the distance of a cell face, and there rarely hold an earlier
//     neighbour.
//  2. The rest in index order, one thread: every earlier vertex is settled by then.
// The result is the sequential rule's on any number of threads. Crowded cells go to
// weld_sequential instead.
std::vector<uint32_t> weld_map_in_box(std::span<const Vec3> points, double distance, const Aabb& box) {
  const size_t n = points.size();
  std::vector<uint32_t> map(n);
  if (n == 0) return map;
  // Vertices a cell if the points covered a surface as big as the box: far above
  // kCrowded, the cells are crowded without building the index to count them.
  const double per_cell = double(n) * std::pow(kParallelCell * distance / std::max(diagonal(box), 1e-30), 2);
  if (per_cell > 4 * kCrowded) return weld_sequential(points, distance, box);
  const Grid grid(distance, box, kParallelCell);
  std::vector<uint8_t> reach(n);
  std::vector<uint64_t> keys(n);
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kGrain), [&](const tbb::blocked_range<size_t>& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) keys[i] = CellIndex::key(grid.cell(points[i], reach[i]), i);
  });
  const CellIndex cells(std::move(keys));
  const double d2 = distance * distance;
  auto within = [&](uint32_t a, uint32_t b) { return dist2(points[a], points[b]) <= d2; };
  const size_t buckets = tbb::parallel_reduce(
      tbb::blocked_range<size_t>(1, n, kGrain), size_t(1),
      [&](const tbb::blocked_range<size_t>& r, size_t count) {
        for (size_t p = r.begin(); p < r.end(); ++p) count += cells.bucket_at(p) != cells.bucket_at(p - 1);
        return count;
      },
      std::plus<>());
  if (n > kCrowded * buckets) return weld_sequential(points, distance, box);

  // Pass 1. map[i]: i when kept, the vertex it joins when merged, kNone when left to
  // pass 2. A chunk settles the buckets that start in it.
  struct Local {
    std::vector<uint32_t> kept, open;  // the bucket's kept and unsettled vertices so far
    std::vector<uint32_t> later;       // vertices left to pass 2
  };
  tbb::enumerable_thread_specific<Local> locals;
  constexpr size_t kAhead = 8;
  tbb::parallel_for(tbb::blocked_range<size_t>(0, n, kGrain), [&](const tbb::blocked_range<size_t>& r) {
    Local& local = locals.local();
    size_t p = r.begin();
    while (p > 0 && p < r.end() && cells.bucket_at(p) == cells.bucket_at(p - 1)) ++p;
    while (p < r.end()) {
      const size_t q = cells.bucket_end(p);
      local.kept.clear();
      local.open.clear();
      for (size_t k = p; k < q; ++k) {
        const uint32_t i = cells.vertex(k);
        // Vertices come in bucket order, scattered in memory: fetch ahead.
        if (k + kAhead < n) {
          const uint32_t ahead = cells.vertex(k + kAhead);
          __builtin_prefetch(&points[ahead]);
          __builtin_prefetch(&reach[ahead]);
        }
        // The lowest earlier neighbours in the bucket: kept, and not settled yet.
        auto first_within = [&](const std::vector<uint32_t>& in) {
          for (uint32_t r : in)
            if (within(i, r)) return r;
          return kNone;
        };
        const uint32_t kept = first_within(local.kept);
        // A copy of a vertex kept here has that vertex's earlier neighbours, and it had
        // none: it joins it.
        if (kept != kNone && points[kept] == points[i]) {
          map[i] = kept;
          continue;
        }
        uint32_t open = first_within(local.open);
        // Earlier neighbours in other cells count as not settled: only those below
        // `kept` could change the answer.
        if (reach[i] != 0) {
          const Cell home = grid.cell(points[i]);
          for_each_cell(home, reach[i], [&](const Cell& c) {
            if (c == home) return;  // in the bucket
            const uint32_t limit = std::min({i, kept, open});
            cells.scan(c, [&](uint32_t r) {
              if (r >= limit) return false;
              if (within(i, r)) {
                open = r;
                return false;
              }
              return true;
            });
          });
        }
        if (kept < open) {
          map[i] = kept;
        } else if (open == kNone) {
          map[i] = i;
          local.kept.push_back(i);
        } else {
          map[i] = kNone;
          local.open.push_back(i);
          local.later.push_back(i);
        }
      }
      p = q;
    }
  });
  std::vector<uint32_t> later;
  for (const Local& local : locals) later.insert(later.end(), local.later.begin(), local.later.end());
  std::sort(later.begin(), later.end());

  // Pass 2: the lowest kept earlier neighbour, now that every earlier vertex is settled.
  for (uint32_t i : later) {
    uint32_t best = kNone;
    for_each_cell(grid.cell(points[i]), reach[i], [&](const Cell& c) {
      cells.scan(c, [&](uint32_t r) {
        if (r >= std::min(i, best)) return false;
        if (map[r] == r && within(i, r)) {
          best = r;
          return false;
        }
        return true;
      });
    });
    map[i] = best == kNone ? i : best;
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
    const Vec3d p = m.meta.file_point(m.positions[bad]);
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
