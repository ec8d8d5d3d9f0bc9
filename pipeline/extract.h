// The whole method on one mesh: orientation, segmentation, curve skeleton, joints.
// Front ends (the CLI, batch mode, bindings) call this; it does no file I/O.
#pragma once

#include "algo/curve_skeleton.h"
#include "algo/joints.h"
#include "algo/level_sets.h"
#include "algo/orientation.h"
#include "algo/scan_noise.h"
#include "algo/segmentation.h"
#include "core/mesh.h"
#include "core/skeleton_types.h"

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace bodyskel {

// A height above the body's lowest point given by the user: in the input's units, or as a
// fraction of the stature.
struct HeightAssist {
  float value = 0;
  bool fraction = false;  // value is a fraction of stature above the floor
};

struct ExtractOptions {
  OrientationOptions orientation;
  ScanNoiseOptions scan_noise;  // dense scans only; radius 0 turns it off
  SegmentationOptions segmentation;
  CurveSkeletonOptions skeleton;
  JointOptions joints;
  // --hip-height: the paper's manual assist for skirts and coats.
  std::optional<HeightAssist> hip_height;
  // Run the embedding refinement (bones kept inside the body). Default on.
  bool refine = true;
};

struct StageTiming {
  std::string stage;
  double seconds = 0;
};

struct ExtractResult {
  BodyFrame frame;
  Segmentation segmentation;     // vertex order of the input mesh
  CurveSkeleton skeleton;        // canonical frame
  JointPositions joints;         // input coordinates and units
  JointPositions canonical_joints;
  std::vector<std::string> warnings;
  std::vector<StageTiming> timings;
  int bones_outside = 0;
  bool scan_smoothed = false;    // a dense scan, its noise smoothed (algo/scan_noise)
  std::vector<std::vector<Vec3>> skeleton_polylines() const;  // input coordinates
};

// `mesh` must be welded (coincident vertices merged), as load_mesh returns it: the method
// reads the body's topology from shared vertices, and triangle soup has none.
// Where the up sign was only guessed (BodyFrame::up_sign_guessed) and the segmentation
// reads no legs that way up, the body is segmented the other way up too, and that reading
// kept if it reads them (up_source "legs").
// Throws NotHumanoidError when a stage finds the mesh is no standing humanoid (either
// way up, where both were tried: the first way's error).
ExtractResult extract_skeleton(const Mesh& mesh, const LevelSetEngine& engine, const ExtractOptions& options = {});

}  // namespace bodyskel
