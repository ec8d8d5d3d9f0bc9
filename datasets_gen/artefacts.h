// Scan artefacts added to a clean synthetic body, each optional and seeded.
//
// What each one does (model frame, H = stature; every random choice from the seed):
//  uneven_density  red-green refinement inside two random balls (radius 4-10 % of H, then a
//                  second level in the inner half): triangles there are split 1:4, their
//                  neighbours 1:2 or 1:3 (no T-junctions); the surface stays closed.
//                  Adds triangles (tens of percent).
//  noise           every vertex moved along its normal by a normal deviate, sigma 0.04 % -
//                  0.12 % of H (0.7-2 mm at 1.75 m).
//  holes           some of: top of the head, each sole, each armpit, the crotch (at least
//                  one): the triangles within 1.5-3.5 % of H (head 2-5 %) of the mesh
//                  vertex nearest the spot are removed.
//  shells          the body cut into overlapping garment pieces (head, shirt, two sleeves,
//                  two hands, trousers, two shoes), each piece with its own vertices and an
//                  overlap of 1-3 % of H with its neighbours, clothes pushed out 0.2-0.4 %
//                  of H along the normals: open boundaries, overlapping components.
//  duplicate_vertices  3-8 random patches (radius 5-15 % of H) turned into triangle soup:
//                  each triangle there gets its own copies of its vertices.
//  skirt           an open conical sheet from the waist to above the knee (flare 5-20
//                  degrees), around torso and legs (arms not considered: hanging hands may
//                  touch it), at about the body's edge length. Its vertices have kNoPart.
//  specks          5-40 small closed blobs (radius 0.2-1 % of H) floating outside the body
//                  within its bounding box grown by 10 %. kNoPart.
// Applied in the order above, so holes and shells cut the refined, noisy surface and
// duplicates, skirt and specks come last.
#pragma once

#include "core/mesh.h"
#include "datasets_gen/body_field.h"
#include "datasets_gen/body_model.h"

#include <nlohmann/json_fwd.hpp>

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace bodyskel {

struct Artefacts {
  bool noise = false;
  bool holes = false;
  bool specks = false;
  bool duplicate_vertices = false;
  bool uneven_density = false;
  bool shells = false;
  bool skirt = false;

  bool any() const { return noise || holes || specks || duplicate_vertices || uneven_density || shells || skirt; }
  static Artefacts all();
};

// "noise,holes" (any order, commas, spaces ignored), "all", "none" or "". Names: noise holes
// specks duplicate_vertices uneven_density shells skirt. Throws InputError naming an unknown
// item and listing the valid ones.
Artefacts parse_artefacts(std::string_view list);
// The inverse: "noise,holes", or "none".
std::string to_string(const Artefacts& a);

// Adds the chosen artefacts to `mesh` (the clean body in the model frame, as marching
// cubes made it) and keeps `parts` (one label per vertex) in step. Returns a record of what
// was done (counts, which holes, sizes as fractions of the stature) for the ground truth.
nlohmann::json apply_artefacts(const Artefacts& which, uint64_t seed, const BodyModel& model, const BodyField& field,
                               Mesh& mesh, std::vector<uint8_t>& parts);

}  // namespace bodyskel
