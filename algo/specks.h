// Specks, sheets, rods and the ground: what is not the body. Taken out before orientation
// and segmentation, since a speck below the feet or above the head would change the
// stature, and one near the floor would pass for a foot; a flat sheet (the floor or a wall
// a scan kept, a backdrop, a card of hair) can be larger than the body and would be taken
// for it, or tilt the up axis; so can a floor fused to the soles or a platform under the
// feet (algo/ground_plane: the plane's triangles and the pieces wholly beneath it go
// first); a rod (a staff beside the body) can be longer than the body, or than a second
// body's least size.
#pragma once

#include "algo/ground_plane.h"
#include "core/mesh.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace bodyskel {

struct SpeckOptions {
  // Pieces whose bounding-box diagonal is under this fraction of the body's box are
  // specks. The body's box: the largest piece's, grown by every piece of at least that
  // size relative to the largest piece whose box overlaps it (clothes as separate shells,
  // where the largest piece may be only the trousers). Default 0.05: a hand-sized piece of
  // a 1.8 m body (9 cm) is kept (shoes, hair, a glove as separate shells); crumbs are not.
  float relative_size = 0.05f;
  // A piece whose vertices spread less than this fraction across their plane of best fit
  // as along it (the square roots of the smallest and the largest eigenvalue of their
  // covariance) is a flat sheet: never the body, whatever its size, unless every piece is
  // a sheet or a rod (below). Default 0.02: a floor of 3 m scanned with 1 cm of noise
  // spreads ~0.005; the flattest part of a body, a hand, ~0.15, a skirt's or a sleeve's
  // shell more.
  float flat_ratio = 0.02f;
  // A piece whose vertices spread less than this fraction across as along it (the square
  // roots of the middle and the largest eigenvalue) is a rod: a staff, a pole or a spear
  // modelled apart from the body, never the body nor a second body, unless every piece is
  // a sheet or a rod. Default 0.06: a staff 3 cm thick and 1.6 m long spreads ~0.03 (a
  // tube's 2.45 x its radius over its length); the most slender pieces a body is made of,
  // a braid, a sleeve or a finger's shell, are tubes of about 0.15 or more. Measured
  // 2026-12-25: a pole 2 % of the stature thick and 0.9 long beside each of the seven real
  // models was taken for a second body and the file refused; no piece of 170 generated
  // bodies (shells, hair, specks) is a rod.
  float rod_ratio = 0.06f;
  // A second body: two people scanned side by side, or the body beside an object nearly as
  // large (a chair, a mannequin). The kept pieces are grouped by touch (some vertex of one
  // within separate_gap times the largest piece's diagonal of the other's surface, either
  // way: clothing shells, a held prop); a group apart from the largest piece's that holds
  // a piece of at least separate_body_size times the largest's diagonal is a second body,
  // counted in BodyPieces::separate_bodies (extract_skeleton refuses such a mesh rather
  // than read the two as one; boxes of two bodies a step apart overlap, so the boxes'
  // test above cannot tell). Defaults 0.6 (a child beside an adult measures 0.6-0.7) and
  // 0.03 (5 cm at 1.8 m; clothing shells lie within 2 % of the stature of the skin).
  float separate_body_size = 0.6f;
  float separate_gap = 0.03f;
  // The ground plane's triangles go first (find_ground_plane), then the pieces are judged
  // on what is left.
  GroundPlaneOptions ground;
};

struct BodyPieces {
  // The pieces kept, vertices renumbered, and for each kept vertex its index in the input.
  // Both empty when nothing was dropped (then the input itself is the body, uncopied).
  Mesh mesh;
  std::vector<uint32_t> input_vertex;
  uint32_t ground_triangles = 0;  // on the ground plane, dropped
  uint32_t ground_vertices = 0;   // only on those triangles, dropped
  std::optional<Vec3> ground_normal;  // the ground plane's, towards the body, when there was one
  uint32_t dropped_pieces = 0;    // specks, sheets and pieces beneath, of what the ground left
  uint32_t dropped_vertices = 0;  // theirs
  uint32_t dropped_sheets = 0;    // of dropped_pieces, the flat sheets
  uint32_t dropped_sheet_vertices = 0;
  uint32_t dropped_rods = 0;      // of dropped_pieces, the rods (SpeckOptions::rod_ratio)
  uint32_t dropped_rod_vertices = 0;
  uint32_t dropped_beneath = 0;   // of dropped_pieces, those wholly beneath the ground plane
  uint32_t dropped_beneath_vertices = 0;
  uint32_t separate_bodies = 0;   // groups of kept pieces of a body's size apart from the
                                  // body (SpeckOptions::separate_body_size)
  bool dropped_any() const { return ground_triangles > 0 || dropped_pieces > 0; }
};

BodyPieces drop_specks(const Mesh& mesh, const SpeckOptions& options = {});

}  // namespace bodyskel
