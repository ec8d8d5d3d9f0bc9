#include "algo/polylines.h"

#include "core/error.h"

#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <bit>
#include <limits>
#include <string>

namespace bodyskel {

namespace {

constexpr uint32_t kNone = std::numeric_limits<uint32_t>::max();

// Segment ends are numbered 2 * segment + (0 for a, 1 for b).
inline uint32_t seg_of(uint32_t end) { return end >> 1; }

// One open-addressing slot per edge key: the first two ends seen there (end0 == kNone:
// empty; end1 == kNone: one end so far; end1 == kMany: three or more).
constexpr uint32_t kMany = kNone - 1;
struct Slot {
  uint64_t key;
  uint32_t end0, end1;
};

// Scratch reused across the levels one thread handles: allocating it per level would
// page-fault a fresh table in every time.
struct Scratch {
  std::vector<Slot> table;
  std::vector<uint32_t> partner;  // end -> the end it joins, or kNone
  std::vector<uint8_t> visited;   // per segment
  std::vector<Vec3> back_points;  // backward half of an open chain, reversed
  std::vector<uint32_t> back_triangles;
};

// partner[] for one level. A key seen exactly twice, by two different segments, joins
// them; a key seen once is a chain end; a key seen three or more times (non-manifold
// edge) joins nothing. The outcome depends only on the multiset of keys, not the order.
void join_ends(std::span<const LevelSegment> segs, Scratch& s) {
  const uint32_t ends = static_cast<uint32_t>(2 * segs.size());
  // Capacity in (ends, 2 * ends]: always a free slot; on a closed mesh (each key twice)
  // the load is at most 1/2.
  const int bits = std::max(4, static_cast<int>(std::bit_width(ends)));
  const uint64_t mask = (uint64_t(1) << bits) - 1;
  s.table.assign(size_t(1) << bits, Slot{0, kNone, kNone});
  s.partner.assign(ends, kNone);
  for (uint32_t end = 0; end < ends; ++end) {
    const LevelSegment& seg = segs[seg_of(end)];
    const uint64_t key = (end & 1) ? seg.edge_b : seg.edge_a;
    uint64_t h = (key * 0x9E3779B97F4A7C15ull) >> (64 - bits);
    while (s.table[h].end0 != kNone && s.table[h].key != key) h = (h + 1) & mask;
    Slot& slot = s.table[h];
    if (slot.end0 == kNone) {
      slot = {key, end, kNone};
    } else if (slot.end1 == kNone) {
      slot.end1 = end;
      if (seg_of(slot.end0) != seg_of(end)) {  // a segment never joins itself
        s.partner[slot.end0] = end;
        s.partner[end] = slot.end0;
      }
    } else if (slot.end1 != kMany) {
      s.partner[slot.end0] = s.partner[slot.end1] = kNone;
      slot.end1 = kMany;
    }
  }
}

// Follows the chain from `end` (an end of an already taken segment) until it stops or
// comes back to `start`; appends the far point and the triangle of every segment taken.
// Returns true when it came back to start (the chain is closed).
bool walk(std::span<const LevelSegment> segs, Scratch& s, uint32_t end, uint32_t start,
          std::vector<Vec3>& points, std::vector<uint32_t>& triangles) {
  for (;;) {
    const uint32_t p = s.partner[end];
    if (p == kNone) return false;
    const uint32_t t = seg_of(p);
    if (t == start) return true;
    s.visited[t] = 1;
    const LevelSegment& seg = segs[t];
    triangles.push_back(seg.triangle);
    // Entered at a: the segment runs our way. Entered at b: it is reversed, so flip it.
    points.push_back((p & 1) ? seg.a : seg.b);
    end = p ^ 1;
  }
}

std::vector<Polyline> chain_level(std::span<const LevelSegment> segs, uint32_t level, Scratch& s) {
  join_ends(segs, s);
  s.visited.assign(segs.size(), 0);
  std::vector<Polyline> out;
  std::vector<uint32_t> min_triangle;
  for (uint32_t start = 0; start < segs.size(); ++start) {
    if (s.visited[start]) continue;
    s.visited[start] = 1;
    Polyline pl;
    pl.level = level;
    pl.points = {segs[start].a, segs[start].b};
    pl.triangles = {segs[start].triangle};
    pl.closed = walk(segs, s, 2 * start + 1, start, pl.points, pl.triangles);
    if (pl.closed) {
      pl.points.pop_back();  // the last segment ends on start's point a
    } else {
      // Open: also walk back from start's point a, then put that part in front. Going
      // backwards, the far point of each segment comes out already reversed.
      s.back_points.clear();
      s.back_triangles.clear();
      walk(segs, s, 2 * start, start, s.back_points, s.back_triangles);
      pl.points.insert(pl.points.begin(), s.back_points.rbegin(), s.back_points.rend());
      pl.triangles.insert(pl.triangles.begin(), s.back_triangles.rbegin(), s.back_triangles.rend());
    }
    min_triangle.push_back(*std::min_element(pl.triangles.begin(), pl.triangles.end()));
    out.push_back(std::move(pl));
  }
  // Level sets list segments by triangle, so this is usually in order already.
  if (!std::is_sorted(min_triangle.begin(), min_triangle.end())) {
    std::vector<uint32_t> order(out.size());
    for (uint32_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return min_triangle[x] < min_triangle[y]; });
    std::vector<Polyline> sorted;
    sorted.reserve(out.size());
    for (uint32_t i : order) sorted.push_back(std::move(out[i]));
    out.swap(sorted);
  }
  return out;
}

}  // namespace

std::vector<std::vector<Polyline>> chain_polylines(const LevelSets& sets) {
  const uint32_t levels = sets.spacing.count;
  if (sets.level_offsets.empty() && levels == 0 && sets.segments.empty()) return {};
  if (sets.level_offsets.size() != size_t(levels) + 1 || sets.level_offsets.front() != 0 ||
      sets.level_offsets.back() != sets.segments.size() ||
      !std::is_sorted(sets.level_offsets.begin(), sets.level_offsets.end()))
    throw Error("chain_polylines: malformed LevelSets: level_offsets must have spacing.count + 1 (" +
                std::to_string(levels + 1) + ") non-decreasing entries from 0 to segments.size() (" +
                std::to_string(sets.segments.size()) + "), it has " + std::to_string(sets.level_offsets.size()));
  std::vector<std::vector<Polyline>> out(levels);
  tbb::enumerable_thread_specific<Scratch> scratch;
  tbb::parallel_for(uint32_t(0), levels, [&](uint32_t k) { out[k] = chain_level(sets.level(k), k, scratch.local()); });
  return out;
}

}  // namespace bodyskel
