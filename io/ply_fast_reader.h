// PLY reader (ASCII, binary little and big endian): the fast path for load_mesh.
// OpenMesh's PLY reader stays the reference (io/openmesh_io.h, compared in tests/io).
//
// Why a second PLY reader: on a 1M-triangle binary PLY OpenMesh took ~130 ms where
// reading the bytes takes ~10 ms (bench/bench_io.cpp), and it misreads faces whose
// element lists a property before vertex_indices (e.g. "property uchar flags"). This one
// decodes fixed-layout vertex records in parallel (TBB) and walks faces with bounds
// checks on every record, so a truncated body is reported, never read past.
//
// Reads x, y, z of the "vertex" element (any scalar type, read in double: see
// io/local_origin.h) and the "face" element's vertex_indices (or vertex_index) list of
// any integer type; polygons are fan-triangulated; every other element and property is
// skipped.
#pragma once

#include "core/mesh.h"

#include <string>
#include <string_view>

namespace bodyskel {

// Parses a whole PLY file held in `bytes`. Positions (relative to meta.origin) and
// triangles are as in the file (not welded, degenerate faces kept); meta.format = "ply", input counts set.
// Throws InputError naming `path`: bad header, truncated body, non-number in an ASCII
// body, a face with fewer than three corners or an index out of range.
Mesh parse_ply(std::string_view bytes, const std::string& path);

// Reads the file at `path` and parses it.
Mesh read_ply_fast(const std::string& path);

}  // namespace bodyskel
