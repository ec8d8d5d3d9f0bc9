// Specks: small connected pieces floating around a body (scan debris). They are taken
// out before orientation and segmentation, since a speck below the feet or above the
// head would change the stature, and one near the floor would pass for a foot.
#pragma once

#include "core/mesh.h"

#include <cstdint>
#include <vector>

namespace bodyskel {

struct BodyPieces {
  // The pieces kept, vertices renumbered, and for each kept vertex its index in the input.
  // Both empty when nothing was dropped (then the input itself is the body, uncopied).
  Mesh mesh;
  std::vector<uint32_t> input_vertex;
  uint32_t dropped_pieces = 0;
  uint32_t dropped_vertices = 0;
};

// Keeps the connected pieces whose bounding-box diagonal is at least `relative_size` times
// that of the body's box: the largest piece's box grown by every piece of at least that
// size relative to the largest piece whose box overlaps it (clothes as separate shells,
// where the largest piece may be only the trousers). Default 0.05: a hand-sized piece of a
// 1.8 m body (9 cm) is kept (shoes, hair, a glove as separate shells); crumbs are not.
BodyPieces drop_specks(const Mesh& mesh, float relative_size = 0.05f);

}  // namespace bodyskel
