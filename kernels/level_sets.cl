// Entry points of the level-set passes; the logic is in level_set_triangle.h, which the
// embedding puts ahead of this file. One work-item per item (range: global size = items
// rounded up to the work-group size), per chunk (count, write: global size = chunks) or
// per level (scan: levels rounded up). field and subset may be null buffers.

#define BS_QUERY_PARAMS                                                            \
  __global const float *positions, __global const uint *indices,                   \
      __global const float *field, __global const uint *subset, uint items,        \
      uint chunk, uint levels, float dx, float dy, float dz, float first, float step

#define BS_MAKE_QUERY(q)                                  \
  bs_query q;                                             \
  q.positions = positions;                                \
  q.indices = indices;                                    \
  q.field = field;                                        \
  q.subset = subset;                                      \
  q.items = items;                                        \
  q.chunk = chunk;                                        \
  q.levels = levels;                                      \
  q.stride = levels + 1;                                  \
  q.dx = dx;                                              \
  q.dy = dy;                                              \
  q.dz = dz;                                              \
  q.first = first;                                        \
  q.step = step;                                          \
  q.inv_step = 1.0f / step

// One range kernel per (field?, subset?) combination: with the unused pointers constant
// null, the per-vertex and per-item branches fold away and PoCL vectorises the body.
#define BS_RANGE_KERNEL(name, field_ptr, subset_ptr)                 \
  __kernel void name(BS_QUERY_PARAMS, __global uint *ranges) {       \
    BS_MAKE_QUERY(q);                                                \
    q.field = field_ptr;                                             \
    q.subset = subset_ptr;                                           \
    const uint item = (uint)get_global_id(0);                        \
    if (item < q.items) ranges[item] = bs_item_range(&q, item);      \
  }
BS_RANGE_KERNEL(level_sets_range_slices, 0, 0)
BS_RANGE_KERNEL(level_sets_range_field, field, 0)
BS_RANGE_KERNEL(level_sets_range_slices_subset, 0, subset)
BS_RANGE_KERNEL(level_sets_range_field_subset, field, subset)

__kernel void level_sets_count(BS_QUERY_PARAMS, __global const uint *ranges,
                               __global uint *table, __global uint *cut) {
  BS_MAKE_QUERY(q);
  const uint c = (uint)get_global_id(0);
  bs_count_chunk(&q, c, ranges, table + (size_t)c * q.stride, cut);
}

__kernel void level_sets_scan(uint chunks, uint levels, __global uint *table,
                              __global uint *totals) {
  const uint k = (uint)get_global_id(0);
  if (k < levels) totals[k] = bs_scan_level(k, chunks, levels + 1, table);
}

__kernel void level_sets_write(BS_QUERY_PARAMS, __global const uint *ranges,
                               __global uint *table, __global const uint *cut,
                               __global const uint *level_offsets,
                               __global bs_segment *out) {
  BS_MAKE_QUERY(q);
  const uint c = (uint)get_global_id(0);
  bs_write_chunk(&q, c, ranges, table + (size_t)c * q.stride, cut, level_offsets, out);
}
