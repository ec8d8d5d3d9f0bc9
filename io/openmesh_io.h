// OBJ, PLY (ASCII, binary little/big endian), STL (ASCII, binary) and OFF through
// OpenMesh's IO layer — the library reference path for these formats.
//
// OpenMesh's readers feed a custom importer (no half-edge mesh is built), so faces that
// a half-edge structure would reject as "complex edges" are all kept, polygons are
// fan-triangulated, and vertices keep the file's order. OpenMesh only returns false and
// writes to its log on failure, so the file is checked first (existence, size against
// the PLY/OFF header, binary STL size) and OpenMesh's log is captured into the error.
#pragma once

#include "core/mesh.h"

#include <iosfwd>
#include <string>

namespace bodyskel {

// Reads `path` as the format of `ext` (".obj", ".ply", ".stl", ".off", lower case).
// Returns positions and fan-triangulated faces exactly as read (not welded, degenerate
// faces kept), with meta.format, meta.input_vertices and meta.input_triangles set.
// Throws InputError: missing/empty file, truncated binary body, header counts not met,
// face indices out of range, OpenMesh failure (with its log message).
Mesh read_with_openmesh(const std::string& path, const std::string& ext);

// Writes `mesh` to `out` in the format of `ext`: ".ply" binary little endian, ".obj"
// (9 significant digits, enough to round-trip a float), ".stl" binary, ".off" ASCII.
// `path` only names the destination in errors. Throws OutputError.
void write_with_openmesh(std::ostream& out, const Mesh& mesh, const std::string& ext,
                         const std::string& path);

}  // namespace bodyskel
