// glTF 2.0 (.gltf with external or embedded buffers, .glb) geometry reader, on tinygltf.
//
// What is read: the default scene (`scene`, else the first, else every root node),
// walked from its root nodes; a node's transform is its `matrix` or T * R * S, composed
// with its parents'. Every primitive of mode TRIANGLES, TRIANGLE_STRIP or TRIANGLE_FAN of
// every mesh instance adds its POSITION accessor (float VEC3) transformed, then its
// triangles (from `indices`, or 0..count-1 when there are none). A node with a `skin` is
// placed by its joints, not by its own transform (glTF 2.0, 3.7.3.3), and its positions
// are stored in the bind pose, so they are taken as stored. Points and lines are skipped;
// images are never decoded.
//
// Recorded in Mesh::meta: up +y and units of 1 metre, as glTF 2.0 defines them.
// Not supported (InputError): sparse or quantized POSITION accessors, Draco-compressed
// primitives.
#pragma once

#include "core/mesh.h"

#include <string>
#include <string_view>

namespace bodyskel {

// Parses glTF JSON or GLB bytes (told apart by the "glTF" magic); external buffers are
// looked up relative to `base_dir` (empty: none are read). Positions (transformed in
// double, stored relative to meta.origin: io/local_origin.h) and triangles as read (not
// welded); meta.format = "gltf" or "glb". Throws InputError naming `path`:
// malformed JSON or GLB, a missing buffer, an accessor outside its buffer, an index out
// of range, a node cycle, an unsupported construct above.
Mesh parse_gltf(std::string_view bytes, const std::string& path, const std::string& base_dir);

// Reads the file at `path` (external buffers relative to its folder) and parses it.
Mesh read_gltf(const std::string& path);

}  // namespace bodyskel
