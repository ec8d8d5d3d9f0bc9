// A small SVG preview of the result: front and side views of the body with its five parts
// coloured, the curve skeleton, the bones and the joints (names on hover).
//
// Front view: looking at the character's face (along -forward), so its left is on the
// right of the picture. Side view: looking along the anatomical left axis (from the
// character's right side), so it faces right. Both use one scale and stand on one floor
// line. The silhouette is rasterised with a depth buffer (the nearest triangle's part wins
// a pixel), and every part's region is traced into outline loops and simplified, so the
// file stays a few tens of kilobytes however dense the mesh is: one <path> per part and
// view, bones as <line>s, the curve skeleton as thin <polyline>s, joints as <circle>s with
// a <title> (bodyskel joint names).
#pragma once

#include "export/rig.h"

#include <string>

namespace bodyskel {

struct PreviewSvgOptions {
  // Raster height of each view, pixels (= SVG user units): sets the outline detail.
  // 320 px resolve a 1.8 m body at 6 mm, finer than a finger. Default 320.
  int raster_height = 320;
  // Outlines and curve-skeleton polylines are simplified (Douglas-Peucker) to this
  // tolerance, pixels. Below a pixel the staircase of the raster is all that is removed.
  // Default 0.75.
  float tolerance = 0.75f;
};

// Writes `path` atomically (path + ".tmp", then rename). Throws OutputError.
void write_preview_svg(const std::string& path, const RigInput& rig, const PreviewSvgOptions& options = {});

}  // namespace bodyskel
