// Binary STL reader: the fast path for load_mesh. OpenMesh's STL reader stays the
// reference (and reads ASCII STL; io/openmesh_io.h).
//
// Why a second STL reader: OpenMesh's merges vertices through a std::map while reading
// and took ~0.8 s on a 1M-triangle binary STL that reads in ~0.04 s
// (bench/bench_io.cpp). Binary STL is a fixed 84-byte header plus 50 bytes a triangle,
// so this reader decodes triangles in parallel (TBB) and leaves merging the three
// corners per triangle to the weld step (io/mesh_cleanup.h).
#pragma once

#include "core/mesh.h"

#include <string>
#include <string_view>

namespace bodyskel {

// True when `bytes` has the exact size of a binary STL whose header declares its
// triangle count (84 + 50 n bytes). A file that starts with "solid" and has another size
// is ASCII.
bool is_binary_stl(std::string_view bytes);

// Decodes a binary STL: three new vertices per triangle, in file order (not welded);
// meta.format = "stl", input counts set. Throws InputError naming `path` when the size
// does not match the header's triangle count (truncated or not binary).
Mesh parse_binary_stl(std::string_view bytes, const std::string& path);

}  // namespace bodyskel
