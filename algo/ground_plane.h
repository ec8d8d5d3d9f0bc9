// Ground plane: the floor (or a wall, or a platform's top) a scan kept, apart from the
// body or fused to it.
//
// A booth or photogrammetry scan often keeps a patch of the floor welded to the soles: one
// connected piece, so drop_specks cannot take it away, and the largest flat area of the
// mesh, which turns the up axis (measured: a 60k body on a 3 m floor plate joined at the
// soles came out upside down, joints 45 % of the diagonal off). This finds the plane that
// holds a large share of the surface with the rest of the mesh reaching far off it on one
// side only, rising from it in a small region or nowhere; its triangles are not the body,
// nor are pieces wholly beneath it (the box of a platform whose top it is). Soles that lie
// on the floor go with it. A floor that is a piece of its own is found too (drop_specks
// would take it as a flat sheet).
#pragma once

#include "core/mesh.h"

#include <cstdint>
#include <optional>
#include <vector>

namespace bodyskel {

struct GroundPlaneOptions {
  // The plane's triangles hold at least this share of the mesh's area. Default 0.1: a
  // floor patch 1 m across under a standing body holds ~30 % of the area, a pedestal box
  // 0.4 of the stature across 12-16 % (the seven real models on one, measured
  // 2026-12-25; 0.15 missed the skirted and the layered one, which stood upside down or
  // faced backwards); the flat soles of a body alone hold 2-4 % (60 generated bodies),
  // CesiumMan's 5.7 %, and the rest rises all round them (min_overhang). Above 1: never a
  // ground plane.
  float min_share = 0.1f;
  // ... and the rest reaching at least this many times farther off it on one side (the
  // body's) than on the other: a floor or a wall, or a platform's top with its box a
  // little way beneath, not a flat face through the body's middle. Default 3: a body
  // 1.8 m tall on a box 0.15 m deep passes.
  float min_height_ratio = 3.0f;
  // A triangle is on the plane when its corners lie within this fraction of the mesh's
  // box diagonal of it (~5 mm for a 2.5 m box: a scanner's noise on a floor) and its
  // normal within max_angle_deg of the plane's (a noisy floor meshed at 2 cm with 3 mm of
  // noise tilts its triangles by ~12 degrees; a foot's side near the sole is steeper).
  float tolerance = 0.002f;
  float max_angle_deg = 30.0f;
  // ... and the rest rises from it in a region (the box of the corners they share, in the
  // plane) under 1 / min_overhang of the plane's area, or nowhere (a floor of its own):
  // the soles on a floor, not the face of a box-like body, which the rest meets all round
  // its rim. Default 3: soles boxed in ~0.1 m^2 on a floor 1 m across (0.8 m^2) pass.
  float min_overhang = 3.0f;
  // Candidates are found on about this many triangles (an even stride through them) and
  // on every triangle larger than a stride's worth of area (a coarse platform's top under
  // a fine body); the plane's triangles are then collected from all of them. Measured
  // 2026-12-13 with the default, when there is no plane: 10-16 ms at 1M triangles, 40-45 ms
  // at 5M (most of it the pass that finds the large triangles).
  uint32_t sample = 65536;
};

struct GroundPlane {
  Vec3 normal = Vec3::UnitY();   // unit, pointing to the side the body is on
  float offset = 0;              // the plane: dot(normal, p) = offset
  float tolerance = 0;           // GroundPlaneOptions::tolerance, in the mesh's units
  float beneath = 0;             // how far the rest reaches on the other side (a platform's box)
  std::vector<uint8_t> on_plane;  // per triangle: 1 when it lies on the plane
  uint32_t triangles = 0;         // count of on_plane
  double share = 0;               // of the mesh's area
  // Whether p is on the plane or beyond it, away from the body.
  bool beneath_or_on(const Vec3& p) const { return normal.dot(p) - offset <= tolerance; }
};

// The ground plane, if the mesh has one. TBB-parallel over the triangles.
std::optional<GroundPlane> find_ground_plane(const Mesh& mesh, const GroundPlaneOptions& options = {});

}  // namespace bodyskel
