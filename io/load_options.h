// How load_mesh (io/mesh_io.h) cleans up what a reader returns. Its own header so that
// io/mesh_cleanup.h can take it without the whole I/O interface.
#pragma once

namespace bodyskel {

struct LoadOptions {
  // Merge vertices closer than weld_tolerance * (bounding-box diagonal). Files often
  // split vertices along UV seams or per face (STL); the skeleton stages need one
  // vertex per surface point to see the surface as connected. Default on.
  bool weld = true;
  // Weld distance relative to the bounding-box diagonal. 1e-7 is about float precision
  // at the box's scale: it merges exact and rounding-level duplicates, never distinct
  // vertices of a real model. It also sets what "zero area" means (see below).
  double weld_tolerance = 1e-7;
  // Drop triangles with a repeated vertex or zero area (twice the area at most
  // (weld_tolerance * diagonal)^2, i.e. below what the weld tolerance resolves). They
  // carry no surface and break normals and cotangent weights. Default on.
  bool drop_degenerate = true;
  // Remove vertices no kept triangle uses (keeping the order of the rest), so every
  // vertex belongs to the surface. Default on.
  bool drop_unreferenced = true;
  // Read OBJ, PLY and binary STL with bodyskel's own parsers (io/obj_fast_reader.h,
  // io/ply_fast_reader.h, io/stl_fast_reader.h: 10-50x faster than OpenMesh's, see
  // bench/bench_io.cpp). false reads them through OpenMesh, the reference path.
  bool use_fast_readers = true;
};

}  // namespace bodyskel
