// Collada 1.4.1 writer: geometry only (one <geometry> with one <triangles>, one node
// instancing it), so any Collada tool can open bodyskel's meshes.
//
// <asset> carries <up_axis> and <unit> from Mesh::meta when the input declared them
// (a negative up axis has no Collada spelling and is left out). The <created> and
// <modified> dates the schema requires are fixed at the epoch so that the same mesh
// always gives the same bytes. Coordinates are the file's (Mesh::meta.origin added),
// written with the shortest text that reads back as the same float, or as the same double
// where there is an origin (io/number_text.h).
#pragma once

#include "core/mesh.h"

#include <iosfwd>

namespace bodyskel {

// Writes `mesh` as a Collada document to `out`. The caller checks the stream.
void write_collada(std::ostream& out, const Mesh& mesh);

}  // namespace bodyskel
