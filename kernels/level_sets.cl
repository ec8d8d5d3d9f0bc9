// Entry points of the level-set passes; the logic is in level_set_triangle.h, which the
// embedding puts ahead of this file. One work-item per chunk: launch with global size =
// chunks (count, write) or levels (scan). field and subset may be null buffers.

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
  q.step = step

__kernel void level_sets_count(BS_QUERY_PARAMS, __global uint *table) {
  BS_MAKE_QUERY(q);
  const uint c = (uint)get_global_id(0);
  bs_count_chunk(&q, c, table + (size_t)c * q.stride);
}

__kernel void level_sets_scan(uint chunks, uint stride, __global uint *table,
                              __global uint *totals) {
  const uint k = (uint)get_global_id(0);
  totals[k] = bs_scan_level(k, chunks, stride, table);
}

__kernel void level_sets_write(BS_QUERY_PARAMS, __global uint *table,
                               __global const uint *level_offsets,
                               __global bs_segment *out) {
  BS_MAKE_QUERY(q);
  const uint c = (uint)get_global_id(0);
  bs_write_chunk(&q, c, table + (size_t)c * q.stride, level_offsets, out);
}
