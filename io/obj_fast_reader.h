// Wavefront OBJ reader: the fast path for load_mesh (OpenMesh's OBJ reader stays the
// reference, see io/openmesh_io.h and tests/io).
//
// Why a second OBJ reader: OpenMesh's reader took 1.2 s on a 1M-triangle OBJ whose bytes
// read in ~0.02 s (bench/bench_io.cpp), and it silently skips vertex lines it cannot
// parse ("v 0 nan 0"), which shifts every later index. This one parses the file in
// parallel chunks (TBB) with std::from_chars and reports such lines.
//
// Reads `v` (x y z; a w or colour after them is ignored) and `f` (corners "i", "i/t",
// "i//n", "i/t/n"; negative indices count back from the last vertex read; polygons are
// fan-triangulated). Everything else — comments, vt, vn, o, g, s, usemtl, mtllib, l, p —
// is skipped. No material or other file is opened.
#pragma once

#include "core/mesh.h"

#include <string>
#include <string_view>

namespace bodyskel {

// Parses OBJ text. Positions (parsed in double, stored relative to meta.origin:
// io/local_origin.h) and triangles are as in the file (not welded, degenerate faces
// kept); meta.format = "obj", meta.input_vertices / input_triangles set.
// Throws InputError naming `path` and the line: a `v` line without three numbers, a face
// with fewer than three corners or an index of 0, an index out of range.
Mesh parse_obj(std::string_view text, const std::string& path);

// Reads the file at `path` and parses it.
Mesh read_obj_fast(const std::string& path);

}  // namespace bodyskel
