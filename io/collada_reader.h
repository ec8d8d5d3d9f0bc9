// Collada (.dae) geometry reader, on pugixml.
//
// What is read: the visual scene named by <scene><instance_visual_scene> (else the
// first <visual_scene>), walked from its root nodes. Each node's transform is the
// product, in document order, of its <matrix>, <translate>, <rotate> and <scale>
// elements, composed with its parents'. Every <instance_geometry> adds its geometry's
// positions under that transform; every <instance_controller> follows the controller to
// its geometry (through <skin source> and <morph source>, in any chain) and applies the
// node transform times the skin's <bind_shape_matrix>, i.e. the bind pose. Nodes
// reached through <instance_node> are walked like children. A file with no visual scene
// contributes every geometry of <library_geometries> untransformed.
//
// Geometry: <mesh> with <triangles>, <polylist>, <polygons> (the outer <p> of a <ph>),
// <trifans> and <tristrips>, with any number of <input>s at any offsets (only VERTEX is
// used); polygons and fans are fan-triangulated. Positions come from the POSITION input
// of <vertices>, through its source's accessor (count, stride, offset). Each instance
// adds all positions of its geometry, in source order, then its triangles.
//
// Recorded in Mesh::meta: <asset><up_axis> as +x/+y/+z, <unit meter name>.
// Not supported (InputError when they would matter): <lookat> and <skew> transforms on
// a node above an instance, URLs into other files, and cycles of <instance_node>.
#pragma once

#include "core/mesh.h"

#include <string>
#include <string_view>

namespace bodyskel {

// Parses Collada XML text. Positions (transformed in double, stored relative to
// meta.origin: io/local_origin.h) and triangles as read (not welded); meta.format =
// "dae". Throws InputError naming `path`: malformed XML, not a <COLLADA> document, a
// broken reference, a non-number in an array, an array shorter than its accessor or
// <p> shorter than its count, an index out of range, an unsupported construct above.
Mesh parse_collada(std::string_view xml, const std::string& path);

// Reads the file at `path` and parses it.
Mesh read_collada(const std::string& path);

}  // namespace bodyskel
