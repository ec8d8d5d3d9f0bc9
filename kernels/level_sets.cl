// Entry points of the level-set passes; the logic is in level_set_triangle.h, which the
// embedding puts ahead of this file. One work-item per chunk (count, write: global size
// = chunks) or per level (scan: global size = levels rounded up to the work-group
// size). field and subset may be null buffers.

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

__kernel void level_sets_count(BS_QUERY_PARAMS, __global uint *table, __global uint *cut) {
  BS_MAKE_QUERY(q);
  const uint c = (uint)get_global_id(0);
  bs_count_chunk(&q, c, table + (size_t)c * q.stride, cut);
}

__kernel void level_sets_scan(uint chunks, uint levels, __global uint *table,
                              __global uint *totals) {
  const uint k = (uint)get_global_id(0);
  if (k < levels) totals[k] = bs_scan_level(k, chunks, levels + 1, table);
}

__kernel void level_sets_write(BS_QUERY_PARAMS, __global uint *table,
                               __global const uint *cut,
                               __global const uint *level_offsets,
                               __global bs_segment *out) {
  BS_MAKE_QUERY(q);
  const uint c = (uint)get_global_id(0);
  bs_write_chunk(&q, c, table + (size_t)c * q.stride, cut, level_offsets, out);
}
