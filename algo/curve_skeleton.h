// Curve skeleton per body part from geodesic isolines (paper 3.2), joined into one tree.
//
// For each part: geodesic distance from its end point (hand tip, foot tip, head top)
// over the part's edge graph (delta-stepping, algo/sssp.h); m isolines at
// G_i = G_max * i / m (algo/level_sets.h, eq. 4); each isoline's connected pieces
// (chained through the faces their crossings share); the node of an isoline is the mean
// of the points of its main piece (eq. 5). The main piece is the longest one, so a
// thumb or a skirt fold beside the limb does not bend the chain; when that one is open,
// the open arcs of a ring the part boundary cut (each at least a quarter of it) together.
//
// Parts made of several shells (clothes over skin, a shoe apart from the leg) are
// bridged: a shell the distance wave cannot reach over mesh edges is entered at sampled
// points, each starting at its nearest reached point's distance plus the straight gap, so
// its isolines continue the reached ones' rings (entered at one point, a sleeve's
// isolines were circles around that point).
#pragma once

#include "algo/level_sets.h"
#include "algo/segmentation.h"
#include "core/mesh.h"
#include "core/skeleton_types.h"

#include <array>
#include <vector>

namespace bodyskel {

struct CurveSkeletonOptions {
  // Isolines per part (m). Default 60: nodes every ~1 % of stature along a leg, finer
  // than any joint's uncertainty; more costs isoline time linearly.
  uint32_t isolines = 60;
  // delta of delta-stepping; 0 = automatic (see DeltaSteppingOptions).
  float delta = 0.0f;
};

struct SkeletonNode {
  Vec3 position = Vec3::Zero();  // centroid of the main isoline piece(s) (canonical frame)
  float distance = 0;            // geodesic distance of the isoline from the end point
  float perimeter = 0;           // length of the main piece(s) (closed or not)
  float total_length = 0;        // length of all pieces (crumbs left out): the isoline's
                                 // whole size, so five finger rings do not read as one
                                 // thin wrist
  bool closed = false;           // the main piece is one closed loop
  uint32_t pieces = 0;           // pieces of the isoline (crumbs left out, see the .cpp)
  // Centrality: mean and standard deviation of |point - centroid| over the main piece(s).
  float radius_mean = 0, radius_spread = 0;
  // Round: the points' distances from the centre vary by less than `fraction` of their mean.
  bool round(float fraction) const { return radius_spread < fraction * radius_mean; }
};

struct PartSkeleton {
  Part part = Part::Torso;
  uint32_t source = 0;              // end point vertex
  float max_distance = 0;           // G_max
  std::vector<SkeletonNode> nodes;  // ordered from the end point inward
  // nodes[0, axis_count()) are the part's axis: up to the last isoline that closes into a
  // ring. The nodes after it are the root cap, isolines the part boundary cuts open where
  // the limb meets the torso (or the torso meets the legs): they tell the joints where the
  // root is, but their centroids lie off the axis, some outside the surface. All nodes
  // when no isoline closes.
  size_t axis_count() const;
};

struct CurveSkeleton {
  std::array<PartSkeleton, kPartCount> parts;
  // For each limb, the torso axis node it hangs from (arms: the chest region; legs: the
  // bottom of the torso axis). Unused for the torso.
  std::array<uint32_t, kPartCount> attach{};
  const PartSkeleton& operator[](Part p) const { return parts[static_cast<int>(p)]; }
  // Every part's axis plus the joins, as polylines (for OBJ and previews).
  std::vector<std::vector<Vec3>> polylines() const;
};

// Parts run concurrently (TBB). Throws NotHumanoidError("curve skeleton", ...) when a
// part yields fewer than 3 nodes.
CurveSkeleton extract_curve_skeleton(const Mesh& canonical, const Segmentation& seg, const LevelSetEngine& engine,
                                     const CurveSkeletonOptions& options = {});
// The same with the mesh's vertex adjacency (core/mesh.h) given (see segment_body).
CurveSkeleton extract_curve_skeleton(const Mesh& canonical, const Csr& adjacency, const Segmentation& seg,
                                     const LevelSetEngine& engine, const CurveSkeletonOptions& options = {});

}  // namespace bodyskel
