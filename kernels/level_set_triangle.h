// Per-triangle level-set logic, written once for both backends: compiled as OpenCL C
// ahead of kernels/level_sets.cl (cmake/embed_kernels.cmake puts kernels/*.h first) and
// included as C++ by the TBB twin (algo/level_sets.cpp). Only the common subset of the
// two languages is used; the few differences (address-space qualifiers, integer type
// names, the segment store) are macros in the preamble below.
//
// Conventions (core/level_sets.h): level k has value v_k = first + float(k) * step and
// cuts triangle t iff min(s) < v_k <= max(s); a vertex is "above" iff s >= v_k. The point
// on edge (i, j), i < j, is p_i + ((v - s_i) / (s_j - s_i)) * (p_j - p_i), always from
// the lower vertex index, so both triangles of an edge give the same bits. Segment
// orientation: `a` lies on the triangle edge that runs from an above vertex to a below
// vertex in winding order, `b` on the one that runs from below to above. With n the
// winding normal and g the scalar's gradient this makes b - a point along g x n, so a
// closed outward surface sliced by height gives loops counter-clockwise seen from above.
//
// Identical cut decisions on every backend: s = (x*dx + y*dy) + z*dz and v_k are computed
// by the same IEEE operations in the same order, without contraction into FMA (the
// pragma below for OpenCL; -ffp-contract=off for the C++ twin, see CMakeLists.txt).
// Level searches start from an estimate with 1 / step and are then corrected by exact
// comparisons against v_k, so the estimate's rounding never decides a cut.
//
// Vertex bins: bin(s) = the number of levels with v_k <= s = the first k with v_k > s.
// As v_k does not decrease with k, level k cuts a triangle iff
//   min(bin) <= k < max(bin)   over its three corners,
// so with bins computed once per vertex a triangle needs no float work to find its
// levels. The OpenCL backend computes them (a vectorised kernel) when the query covers
// at least about half the mesh (LevelSetPlan::use_bins); otherwise, and always in the
// scalar TBB twin, each triangle searches its own levels.
//
// Passes, no atomics: [bins (per vertex)], count (each chunk of consecutive items
// builds its per-level histogram row and lists its cut items), scan
// (each level scans its column over the chunks, giving each chunk's first slot inside
// the level), write (each chunk writes the segments of its listed items; within a
// level, chunks and items are in ascending order, so the output is grouped by level
// then by triangle, deterministically). Usually only a small share of the triangles is
// cut, so the write pass revisits only those.
#ifndef BODYSKEL_KERNELS_LEVEL_SET_TRIANGLE_H
#define BODYSKEL_KERNELS_LEVEL_SET_TRIANGLE_H

#ifdef __OPENCL_VERSION__
#pragma OPENCL FP_CONTRACT OFF
#define BS_GLOBAL __global
// PoCL runs un-inlined helper calls per work-item slowly, and it compiles with
// -Dinline= (C99 inline semantics), so `inline` alone does nothing: force inlining.
// (Checked: the compiled kernels in the PoCL cache contain no call instructions.)
#define BS_INLINE static inline __attribute__((always_inline))
#define BS_FLT_MAX FLT_MAX
typedef uint bs_uint;
typedef int bs_int;
typedef ulong bs_ulong;
// Same layout as bodyskel::LevelSegment (48 bytes; checked by a static_assert in C++).
typedef struct {
  float a[3];
  float b[3];
  ulong edge_a;
  ulong edge_b;
  uint level;
  uint triangle;
} bs_segment;
#define BS_STORE_SEGMENT(dst, pa, pb, ea, eb, k, t)                   \
  do {                                                                \
    (dst)->a[0] = (pa)[0]; (dst)->a[1] = (pa)[1]; (dst)->a[2] = (pa)[2]; \
    (dst)->b[0] = (pb)[0]; (dst)->b[1] = (pb)[1]; (dst)->b[2] = (pb)[2]; \
    (dst)->edge_a = (ea); (dst)->edge_b = (eb);                       \
    (dst)->level = (k); (dst)->triangle = (t);                        \
  } while (0)
#else
#include "core/level_sets.h"

#include <cfloat>
#include <cstddef>
#include <cstdint>
#define BS_GLOBAL
#define BS_INLINE inline __attribute__((always_inline))
#define BS_FLT_MAX FLT_MAX
namespace bodyskel::level_set_kernel {
typedef uint32_t bs_uint;
typedef int32_t bs_int;
typedef uint64_t bs_ulong;
typedef bodyskel::LevelSegment bs_segment;
static_assert(sizeof(LevelSegment) == 48 && offsetof(LevelSegment, edge_a) == 24 &&
                  offsetof(LevelSegment, level) == 40 && offsetof(LevelSegment, triangle) == 44,
              "LevelSegment must match bs_segment in kernels/level_set_triangle.h");
#define BS_STORE_SEGMENT(dst, pa, pb, ea, eb, k, t)   \
  do {                                                \
    (dst)->a = bodyskel::Vec3((pa)[0], (pa)[1], (pa)[2]); \
    (dst)->b = bodyskel::Vec3((pb)[0], (pb)[1], (pb)[2]); \
    (dst)->edge_a = (ea);                             \
    (dst)->edge_b = (eb);                             \
    (dst)->level = (k);                               \
    (dst)->triangle = (t);                            \
  } while (0)
#endif

// One query as the passes see it. `field` null: slicing, s = dot(p, d); `subset` null:
// item i is triangle i.
typedef struct {
  BS_GLOBAL const float* positions;  // x y z per vertex
  BS_GLOBAL const bs_uint* indices;  // 3 per triangle, winding order
  BS_GLOBAL const float* field;      // one per vertex, or null
  BS_GLOBAL const bs_uint* subset;   // triangle per item, or null
  BS_GLOBAL const bs_uint* bins;     // bin per vertex (see above), or null
  bs_uint items;                     // number of items
  bs_uint chunk;                     // items per chunk (the last chunk may be shorter)
  bs_uint levels;                    // spacing.count
  bs_uint stride;                    // histogram row length: levels + 1
  float dx, dy, dz;                  // slicing direction
  float first, step;                 // spacing
  float inv_step;                    // 1 / step, for estimates only
} bs_query;

// One triangle with its scalars and the range of levels cutting it.
typedef struct {
  bs_uint triangle;
  bs_uint v[3];  // vertex indices, winding order
  float s[3];    // scalar per vertex
  bs_int lo, hi; // levels lo..hi cut the triangle; none when hi < lo
} bs_tri;

BS_INLINE float bs_level_value(const bs_query* q, bs_int k) {
  return q->first + (float)k * q->step;
}

BS_INLINE float bs_scalar(const bs_query* q, bs_uint v) {
  if (q->field) return q->field[v];
  BS_GLOBAL const float* p = q->positions + 3 * (size_t)v;
  return (p[0] * q->dx + p[1] * q->dy) + p[2] * q->dz;
}

// Smallest and largest of a triangle's three scalars.
typedef struct {
  float lo, hi;
} bs_span;

BS_INLINE bs_span bs_scalar_span(const bs_tri* t) {
  bs_span r;
  r.lo = t->s[0] < t->s[1] ? t->s[0] : t->s[1];
  r.lo = t->s[2] < r.lo ? t->s[2] : r.lo;
  r.hi = t->s[0] > t->s[1] ? t->s[0] : t->s[1];
  r.hi = t->s[2] > r.hi ? t->s[2] : r.hi;
  return r;
}

// Written so that NaN fails too.
BS_INLINE int bs_finite(float x) { return x >= -BS_FLT_MAX && x <= BS_FLT_MAX; }

// Item `item`'s triangle and corner indices; scalars zero, no levels (lo > hi).
BS_INLINE bs_tri bs_load_indices(const bs_query* q, bs_uint item) {
  bs_tri t;
  t.triangle = q->subset ? q->subset[item] : item;
  BS_GLOBAL const bs_uint* idx = q->indices + 3 * (size_t)t.triangle;
  t.v[0] = idx[0];
  t.v[1] = idx[1];
  t.v[2] = idx[2];
  t.s[0] = t.s[1] = t.s[2] = 0.0f;
  t.lo = 0;
  t.hi = -1;
  return t;
}

// bs_load_indices plus the corner scalars.
BS_INLINE bs_tri bs_load_corners(const bs_query* q, bs_uint item) {
  bs_tri t = bs_load_indices(q, item);
  t.s[0] = bs_scalar(q, t.v[0]);
  t.s[1] = bs_scalar(q, t.v[1]);
  t.s[2] = bs_scalar(q, t.v[2]);
  return t;
}

// The first k with v_k > x (levels when there is none), for a finite x. The estimate
// is clamped before the float-to-int conversion; the loops make it exact (they rarely
// iterate: only where rounding puts x next to a level, or where consecutive levels round
// to the same float).
BS_INLINE bs_int bs_first_above(const bs_query* q, float x) {
  const bs_int n = (bs_int)q->levels;
  float e = (x - q->first) * q->inv_step + 1.0f;
  e = e < 0.0f ? 0.0f : (e > (float)n ? (float)n : e);
  bs_int k = (bs_int)e;
  while (k > 0 && bs_level_value(q, k - 1) > x) --k;
  while (k < n && bs_level_value(q, k) <= x) ++k;
  return k;
}

// Finds the levels cutting t from its scalars. A triangle with a non-finite scalar
// (+inf marks vertices outside an isoline domain) is cut by none.
BS_INLINE void bs_find_levels(const bs_query* q, bs_tri* t) {
  const bs_span span = bs_scalar_span(t);
  if (!bs_finite(span.lo) || !bs_finite(span.hi) || q->levels == 0) return;
  const bs_int lo = bs_first_above(q, span.lo);
  t->lo = lo;
  // Most triangles lie between two levels: then v_lo > hi_s and there is nothing to cut.
  if (lo == (bs_int)q->levels || bs_level_value(q, lo) > span.hi) return;
  t->hi = bs_first_above(q, span.hi) - 1;
}

// bs_load_corners and bs_find_levels.
BS_INLINE bs_tri bs_load_triangle(const bs_query* q, bs_uint item) {
  bs_tri t = bs_load_corners(q, item);
  bs_find_levels(q, &t);
  return t;
}

// Bins of vertices with a non-finite scalar, and of those whose quick bin below was not
// settled (rare; their triangles take bs_find_levels).
#define BS_BIN_OUTSIDE 0xFFFFFFFFu
#define BS_BIN_UNKNOWN 0xFFFFFFFEu

// v_k for an integer-valued float k: the same operations as bs_level_value.
BS_INLINE float bs_level_valuef(const bs_query* q, float k) { return q->first + k * q->step; }

// Vertex v's bin without loops or data-dependent branches, so that PoCL vectorises the
// bins kernel: one correction step each way from the estimate, then a check that the
// result is exact (BS_BIN_UNKNOWN where it is not). The bin is an integer-valued float
// here (exact below 2^24).
BS_INLINE bs_uint bs_vertex_bin_quick(const bs_query* q, bs_uint v) {
  const float s = bs_scalar(q, v);
  const int finite = bs_finite(s);
  const float x = finite ? s : 0.0f;  // keeps the arithmetic below defined
  const float n = (float)q->levels;
  float b = (x - q->first) * q->inv_step + 1.0f;
  b = b < 0.0f ? 0.0f : (b > n ? n : b);
  b = (float)(bs_int)b;
  b = b > 0.0f && bs_level_valuef(q, b - 1.0f) > x ? b - 1.0f : b;
  b = b < n && bs_level_valuef(q, b) <= x ? b + 1.0f : b;
  const int exact = (b == 0.0f || bs_level_valuef(q, b - 1.0f) <= x) &&
                    (b == n || bs_level_valuef(q, b) > x);
  return !finite ? BS_BIN_OUTSIDE : (exact ? (bs_uint)b : BS_BIN_UNKNOWN);
}

// Sets t's levels from the bins of its corners t->v. Returns 0, leaving t unchanged,
// when a bin is unknown: the caller then takes bs_find_levels.
BS_INLINE int bs_levels_from_bins(const bs_query* q, bs_tri* t) {
  const bs_uint b0 = q->bins[t->v[0]], b1 = q->bins[t->v[1]], b2 = q->bins[t->v[2]];
  if (b0 == BS_BIN_OUTSIDE || b1 == BS_BIN_OUTSIDE || b2 == BS_BIN_OUTSIDE) return 1;
  if (b0 == BS_BIN_UNKNOWN || b1 == BS_BIN_UNKNOWN || b2 == BS_BIN_UNKNOWN) return 0;
  bs_uint lo = b0 < b1 ? b0 : b1;
  lo = b2 < lo ? b2 : lo;
  bs_uint end = b0 > b1 ? b0 : b1;
  end = b2 > end ? b2 : end;
  t->lo = (bs_int)lo;
  t->hi = (bs_int)end - 1;
  return 1;
}

// The levels cutting `item` (scalars only loaded where the bins cannot tell).
BS_INLINE bs_tri bs_item_levels(const bs_query* q, bs_uint item) {
  if (q->bins) {
    bs_tri t = bs_load_indices(q, item);
    if (bs_levels_from_bins(q, &t)) return t;
  }
  return bs_load_triangle(q, item);
}

// The point where level value v crosses the edge between vertices va and vb (scalars
// sa, sb), and the edge's key. Computed from the lower vertex index to the higher.
BS_INLINE bs_ulong bs_edge_point(const bs_query* q, bs_uint va, float sa, bs_uint vb, float sb,
                                 float v, float* out) {
  if (vb < va) {
    const bs_uint tv = va; va = vb; vb = tv;
    const float ts = sa; sa = sb; sb = ts;
  }
  // In [0, 1] with correctly rounded division; the clamp guards devices without it.
  float f = (v - sa) / (sb - sa);
  f = f < 0.0f ? 0.0f : (f > 1.0f ? 1.0f : f);
  BS_GLOBAL const float* pa = q->positions + 3 * (size_t)va;
  BS_GLOBAL const float* pb = q->positions + 3 * (size_t)vb;
  out[0] = pa[0] + f * (pb[0] - pa[0]);
  out[1] = pa[1] + f * (pb[1] - pa[1]);
  out[2] = pa[2] + f * (pb[2] - pa[2]);
  return ((bs_ulong)va << 32) | (bs_ulong)vb;
}

// Writes the segment of level k (which cuts t) to *dst, oriented by the rule above.
BS_INLINE void bs_emit_segment(const bs_query* q, const bs_tri* t, bs_int k,
                               BS_GLOBAL bs_segment* dst) {
  const float v = bs_level_value(q, k);
  const int m = (t->s[0] >= v ? 1 : 0) | (t->s[1] >= v ? 2 : 0) | (t->s[2] >= v ? 4 : 0);
  // Exactly one corner differs from the other two: the lone one, above or below.
  // Rotate the corners (selects, not indexing) so that it comes first: c0, c1, c2.
  const int lone_above = (m == 1 || m == 2 || m == 4);
  const int lm = lone_above ? m : (7 & ~m);
  const bs_uint v0 = lm == 1 ? t->v[0] : (lm == 2 ? t->v[1] : t->v[2]);
  const bs_uint v1 = lm == 1 ? t->v[1] : (lm == 2 ? t->v[2] : t->v[0]);
  const bs_uint v2 = lm == 1 ? t->v[2] : (lm == 2 ? t->v[0] : t->v[1]);
  const float s0 = lm == 1 ? t->s[0] : (lm == 2 ? t->s[1] : t->s[2]);
  const float s1 = lm == 1 ? t->s[1] : (lm == 2 ? t->s[2] : t->s[0]);
  const float s2 = lm == 1 ? t->s[2] : (lm == 2 ? t->s[0] : t->s[1]);
  // Edge (c0, c1) runs above->below when c0 is above; (c2, c0) then runs below->above.
  // A lone corner below swaps the two roles.
  float p01[3], p20[3];
  const bs_ulong e01 = bs_edge_point(q, v0, s0, v1, s1, v, p01);
  const bs_ulong e20 = bs_edge_point(q, v2, s2, v0, s0, v, p20);
  if (lone_above) {
    BS_STORE_SEGMENT(dst, p01, p20, e01, e20, (bs_uint)k, t->triangle);
  } else {
    BS_STORE_SEGMENT(dst, p20, p01, e20, e01, (bs_uint)k, t->triangle);
  }
}

BS_INLINE bs_uint bs_chunk_end(const bs_query* q, bs_uint c) {
  const bs_uint begin = c * q->chunk;
  return q->items - begin < q->chunk ? q->items : begin + q->chunk;
}

// Pass 1: row[k] = number of segments chunk c has in level k (k < levels), and
// row[levels] = how many of its items are cut, listed ascending in cut[first item of
// the chunk ...]. The row (stride entries) and that part of `cut` belong to this chunk
// alone. The row is built as a difference array, then prefix-summed; unsigned
// wrap-around in the differences is harmless.
BS_INLINE void bs_count_chunk(const bs_query* q, bs_uint c, BS_GLOBAL bs_uint* row,
                              BS_GLOBAL bs_uint* cut) {
  for (bs_uint k = 0; k < q->stride; ++k) row[k] = 0;
  const bs_uint begin = c * q->chunk, end = bs_chunk_end(q, c);
  bs_uint listed = 0;
  for (bs_uint item = begin; item < end; ++item) {
    const bs_tri t = bs_item_levels(q, item);
    if (t.hi < t.lo) continue;
    row[t.lo] += 1;
    row[t.hi + 1] -= 1;
    cut[begin + listed++] = item;
  }
  bs_uint running = 0;
  for (bs_uint k = 0; k < q->levels; ++k) {
    running += row[k];
    row[k] = running;
  }
  row[q->levels] = listed;
}

// Pass 2: turns column k of the chunks x stride table into exclusive prefix sums over the
// chunks (each chunk's first slot within level k) and returns the level's total.
BS_INLINE bs_uint bs_scan_level(bs_uint k, bs_uint chunks, bs_uint stride,
                                BS_GLOBAL bs_uint* table) {
  bs_uint running = 0;
  for (bs_uint c = 0; c < chunks; ++c) {
    const bs_uint n = table[(size_t)c * stride + k];
    table[(size_t)c * stride + k] = running;
    running += n;
  }
  return running;
}

// Pass 3: writes chunk c's segments. `cursor` is the chunk's row after pass 2, `cut` as
// pass 1 left it; level_offsets[k] is where level k starts in `out`.
BS_INLINE void bs_write_chunk(const bs_query* q, bs_uint c, BS_GLOBAL bs_uint* cursor,
                              BS_GLOBAL const bs_uint* cut,
                              BS_GLOBAL const bs_uint* level_offsets,
                              BS_GLOBAL bs_segment* out) {
  for (bs_uint k = 0; k < q->levels; ++k) cursor[k] += level_offsets[k];
  const bs_uint begin = c * q->chunk, listed = cursor[q->levels];
  for (bs_uint j = 0; j < listed; ++j) {
    bs_tri t = bs_load_corners(q, cut[begin + j]);
    if (!q->bins || !bs_levels_from_bins(q, &t)) bs_find_levels(q, &t);
    for (bs_int k = t.lo; k <= t.hi; ++k) {
      const bs_uint slot = cursor[k];
      cursor[k] = slot + 1;
      bs_emit_segment(q, &t, k, out + slot);
    }
  }
}

#ifndef __OPENCL_VERSION__
}  // namespace bodyskel::level_set_kernel
#endif

#endif  // BODYSKEL_KERNELS_LEVEL_SET_TRIANGLE_H
