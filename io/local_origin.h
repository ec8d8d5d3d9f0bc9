// Where the readers put position (0, 0, 0): files whose coordinates lie far from their
// own origin keep full precision.
//
// Georeferenced scans (UTM: northings of millions of metres) and scanner-frame files
// place a 1.8 m body far from (0, 0, 0). Float, which the mesh stores, resolves about
// 1/16.7M of a coordinate's size: 0.06 m at 1e6 m, where the body's joints and slices
// need a thousandth of its stature. So the readers parse coordinates in double and,
// when the body lies far from the origin, store them relative to the centre of their
// bounding box, recorded in MeshMetadata::origin; the writers add it back.
//
// Near the origin (every model placed in a scene, every file in the project's sets)
// the origin stays zero and positions are exactly the file's, as floats.
#pragma once

#include "core/mesh.h"

#include <Eigen/Geometry>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/parallel_reduce.h>

#include <span>

namespace bodyskel {

// How far, in bounding-box diagonals, the box's centre must lie from (0, 0, 0) (in its
// largest coordinate) before positions are stored relative to it. At 64 diagonals float
// still resolves 8e-6 of the body's size (0.01 mm on a body), so files nearer than that
// keep their exact float coordinates; a body at UTM coordinates is 1e6 diagonals out.
inline constexpr double kFarOriginDiagonals = 64.0;

// The origin for positions whose bounding box (in the file's coordinates) is `box`:
// zero, or the box's centre when it lies farther than kFarOriginDiagonals diagonals
// from (0, 0, 0). Zero for an empty box or one with a non-finite corner (the cleanup
// step reports those coordinates).
Vec3d local_origin(const Eigen::AlignedBox3d& box);

// Sets mesh.meta.origin = local_origin(box of the n points point(i)) and mesh.positions
// to them relative to it, as floats. `point(i)` (a Vec3d) is called twice per point, for
// the box and for the conversion, in parallel (TBB): a reader can decode its bytes twice
// instead of keeping a double copy of every point.
template <typename PointAt>
void set_positions(Mesh& mesh, size_t n, const PointAt& point) {
  using Range = tbb::blocked_range<size_t>;
  const Eigen::AlignedBox3d box = tbb::parallel_reduce(
      Range(0, n, 1 << 14), Eigen::AlignedBox3d(),
      [&](const Range& r, Eigen::AlignedBox3d b) {
        for (size_t i = r.begin(); i < r.end(); ++i) b.extend(point(i));
        return b;
      },
      [](Eigen::AlignedBox3d a, const Eigen::AlignedBox3d& b) { return a.extend(b); });
  mesh.meta.origin = local_origin(box);
  mesh.positions.resize(n);
  tbb::parallel_for(Range(0, n, 1 << 14), [&](const Range& r) {
    for (size_t i = r.begin(); i < r.end(); ++i) mesh.positions[i] = mesh.meta.local_point(point(i));
  });
}

// The same for points held in double.
inline void set_positions(Mesh& mesh, std::span<const Vec3d> points) {
  set_positions(mesh, points.size(), [&](size_t i) { return points[i]; });
}

}  // namespace bodyskel
