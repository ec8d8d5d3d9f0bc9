// Reading and writing triangle meshes: the one entry point the other modules use.
//
// load_mesh dispatches on the file extension (case-insensitive), reads with the
// format's reader, then welds and cleans (io/mesh_cleanup.h). Coordinates and units stay
// the file's own; Mesh::meta records what the file declares and what cleanup did. Files
// far from their origin are kept relative to Mesh::meta.origin by the readers here that
// read in double (all but OpenMesh's and STL's float32: io/local_origin.h).
//
//   .obj  io/obj_fast_reader.h   (reference: OpenMesh, io/openmesh_io.h)
//   .ply  io/ply_fast_reader.h   (reference: OpenMesh) ASCII, binary little/big endian
//   .stl  io/stl_fast_reader.h   binary (reference: OpenMesh); ASCII through OpenMesh
//   .off  OpenMesh
//   .dae  io/collada_reader.h    (pugixml)
//   .gltf .glb io/gltf_reader.h  (tinygltf)
#pragma once

#include "core/mesh.h"
#include "io/load_options.h"

#include <string>
#include <vector>

namespace bodyskel {

// Reads, welds and cleans the mesh at `path`; fills Mesh::meta (format, declared up
// axis and units, input counts, welded/dropped counts, load_seconds). Throws InputError
// with a one-line message naming the file and the problem: missing or empty file,
// unknown extension, truncated or malformed content, indices out of range, NaN/Inf
// coordinates, no triangles, or only zero-area triangles.
Mesh load_mesh(const std::string& path, const LoadOptions& opt = {});

// Writes `mesh` by extension: .ply (binary little endian), .obj, .stl (binary), .off
// (ASCII), .dae (Collada 1.4.1, geometry only, <asset> up axis/unit from mesh.meta), in
// the file's coordinates. A mesh with an origin (io/local_origin.h) is written only as
// .dae, which adds it back: the other writers are OpenMesh's, in float.
// Writes `path + ".tmp"` and renames it onto `path`, so no partial file is ever left;
// the same mesh always gives the same bytes. Throws OutputError (unknown extension, a
// triangle index out of range, an origin for a format other than .dae, the file system
// refusing).
void save_mesh(const std::string& path, const Mesh& mesh);

// True when load_mesh reads files with this name's extension.
bool is_supported_mesh_path(const std::string& path);

// Extensions load_mesh reads, lower case with the dot: ".obj", ".ply", ...
std::vector<std::string> supported_extensions();

// Extensions save_mesh writes.
std::vector<std::string> writable_extensions();

}  // namespace bodyskel
