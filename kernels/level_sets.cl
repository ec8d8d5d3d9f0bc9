// Entry points of the level-set passes; the logic is in level_set_triangle.h, which the
// embedding puts ahead of this file. One work-item per vertex (bins: global size =
// vertices rounded up to the work-group size), per chunk (count, write: global size =
// chunks) or per level (scan: levels rounded up). field, subset and bins may be null
// buffers.

#define BS_QUERY_PARAMS                                                            \
  __global const float *positions, __global const uint *indices,                   \
      __global const float *field, __global const uint *subset,                    \
      __global const uint *bins, uint items, uint chunk, uint levels, float dx,    \
      float dy, float dz, float first, float step

#define BS_MAKE_QUERY(q)                                  \
  bs_query q;                                             \
  q.positions = positions;                                \
  q.indices = indices;                                    \
  q.field = field;                                        \
  q.subset = subset;                                      \
  q.bins = bins;                                          \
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

// Vertex bins; one kernel for slicing (field constant null, so the branch in
// bs_scalar folds away and PoCL vectorises the body) and one for fields.
#define BS_BINS_KERNEL(name, field_ptr)                                          \
  __kernel void name(BS_QUERY_PARAMS, uint vertices, __global uint *bins_out) {  \
    BS_MAKE_QUERY(q);                                                            \
    q.field = field_ptr;                                                         \
    const uint v = (uint)get_global_id(0);                                       \
    if (v < vertices) bins_out[v] = bs_vertex_bin_quick(&q, v);                  \
  }
BS_BINS_KERNEL(level_sets_bins_slices, 0)
BS_BINS_KERNEL(level_sets_bins_field, field)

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
