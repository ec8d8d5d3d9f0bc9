// Synthetic bodies with exact ground truth: generation, writing, whole archives.
//
// generate_body: parameters -> body model (datasets_gen/body_model.h) -> implicit surface
// (datasets_gen/body_field.h) -> marching cubes (datasets_gen/marching_cubes.h) at the cell
// that gives the requested triangle count -> vertex labels -> artefacts
// (datasets_gen/artefacts.h) -> output frame (datasets_gen/frame.h).
//
// Triangle count: a cell is estimated from the stature (surface ~ 0.6 * girth * H^2,
// ~2.7 triangles per cell^2 of surface), then corrected from measured counts (triangles
// scale as 1/cell^2): a pilot at up to 200k triangles, then up to three meshings at full
// size until the count is within 4 % of the target; the closest is kept. Without
// artefacts the result is a closed, consistently outward-oriented 2-manifold (the largest
// connected component of the marching-cubes output: pieces below grid resolution are
// dropped; in practice there are none). Artefacts change the count (refinement, specks,
// skirt and shells add triangles, holes remove some).
//
// Layout written (write_body), the one of ../shared/datasets/real/:
//   <dir>/mesh.<ext>        ext = ply (binary), obj, stl (binary) or dae
//   <dir>/joints_gt.json    {"up_axis": "y"|"z", "units": "metre"|..., "joints": {name:
//                           [x, y, z]} (the 21 project names, mesh frame and units),
//                           "parents": {name: parent}, "semantic": {role: name} (the
//                           identity map score.py expects: hip -> pelvis, l_upper_leg ->
//                           left_hip, l_X -> left_X, ...), "frame": {"forward",
//                           "anatomical_left" (axis names like "+z" when axis-aligned,
//                           else [x, y, z]), "forward_vector", "anatomical_left_vector",
//                           "source_l_is_anatomical_left": true}, "source", "notes",
//                           "generator": SyntheticBody::params}
// score.py reads <name>/mesh.obj for the bounding-box diagonal: a set meant for it must be
// written as OBJ.
#pragma once

#include "core/mesh.h"
#include "core/skeleton_types.h"
#include "datasets_gen/artefacts.h"
#include "datasets_gen/body_params.h"
#include "datasets_gen/frame.h"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

namespace bodyskel {

struct GenOptions {
  // Triangles of the clean body, 1,000 .. 100,000,000: aimed at within 4 % (the closest of
  // the meshings is kept; the tests hold it to 10 %).
  uint32_t target_triangles = 100000;
  Artefacts artefacts;
  OutputFrame frame;
  // Seed of the artefacts' random choices (the body itself is fixed by BodyParams).
  uint64_t seed = 1;
};

struct SyntheticBody {
  Mesh mesh;                    // output frame and units; meta.declared_up / unit set
  JointPositions joints;        // ground truth, same frame and units as the mesh
  // Part of each vertex: the body part whose flesh the vertex lies on, i.e. the part of
  // the primitive (capsule, ellipsoid, box of body_model.h) with the smallest signed
  // distance there: "nearest bone" measured from the bone's own flesh surface, not from
  // its axis (an axis-distance rule would hand the sides of the chest to the arms hanging
  // next to it). Torso = pelvis, chest, waist, shoulders, neck, head, belly, breasts;
  // arm = upper arm, forearm, hand, fingers; leg = thigh, shin, calf, foot. So the arm /
  // torso boundary is where the upper-arm capsule leaves the chest and shoulder: around the
  // armpit crease below, over the shoulder cap (the deltoid belongs to the arm) above; the
  // leg / torso boundary is where the thigh leaves the pelvis slab: at the crotch on the
  // inside, along the hip crease, and over the buttocks behind. kNoPart for specks and the
  // skirt; clothing shells and duplicated vertices keep their source vertex's part.
  std::vector<uint8_t> vertex_part;
  SignedAxis up;
  Vec3 forward = Vec3::UnitZ();          // facing direction, unit, in the output frame
  Vec3 anatomical_left = Vec3::UnitX();  // the character's left, unit
  std::string units;                     // "metre", "centimetre", "millimetre"
  nlohmann::json params;                 // body parameters, values used, options, counts
};

// Throws InputError for parameters or options out of range.
SyntheticBody generate_body(const BodyParams& body, const GenOptions& options);

// Writes <dir>/mesh.<format> and <dir>/joints_gt.json (creating dir). format: "ply",
// "obj", "stl" or "dae". Throws OutputError for another format or when writing fails.
void write_body(const SyntheticBody& body, const std::string& dir, const std::string& format);

// The joints_gt.json document write_body writes.
nlohmann::json ground_truth_json(const SyntheticBody& body);

struct ArchiveOptions {
  std::string out_dir;            // created if missing
  uint32_t count = 1;             // bodies
  uint64_t seed = 1;              // body i uses sub_seed(seed, i): the same seed gives the same bytes
  RandomBodyOptions body;         // pose distribution, cartoons, traits
  GenOptions gen;                 // triangles, artefacts, frame (gen.seed is replaced per body)
  // Each of gen.artefacts is applied to a body with this probability (1: to all).
  float artefact_probability = 1.0f;
  // Per body, a random frame: up +y or +z, any yaw, units m / cm / mm, an offset of up to
  // 2 m on each axis; replaces gen.frame.
  bool random_frame = false;
  std::string format = "obj";     // ply, obj, stl, dae
  std::string prefix = "body_";   // body folders: prefix + zero-padded index
};

struct ArchiveResult {
  std::vector<std::string> names;  // body folder names, in index order
  std::string manifest;            // <out_dir>/manifest.txt: one "<name>/mesh.<ext>" per line
};

// Generates and writes `count` bodies in parallel (TBB), each bit-identical for the seed
// whatever the thread count, then the manifest. Throws InputError / OutputError.
ArchiveResult write_archive(const ArchiveOptions& options);

// Body `index` of the archive `options` describes, as write_archive generates it (before
// writing: the mesh file's rounding of coordinates aside), without the others: to look
// again at one body of a large archive. Throws InputError for bad options.
SyntheticBody generate_archive_body(const ArchiveOptions& options, uint32_t index);

}  // namespace bodyskel
