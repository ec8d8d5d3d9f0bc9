// A straight line fitted to points: their mean and principal axis (least squares of the
// perpendicular distances). Used where a limb's axis is read from its curve-skeleton nodes.
#pragma once

#include "core/mesh.h"

#include <optional>
#include <span>

namespace bodyskel {

struct Line {
  Vec3 point = Vec3::Zero();
  Vec3 dir = Vec3::UnitZ();  // unit length

  // The point of the line where coordinate `axis` equals `value` (the line's own point
  // when the line runs across that axis, |dir[axis]| < 1e-3).
  Vec3 at(int axis, float value) const {
    if (std::abs(dir[axis]) < 1e-3f) return point;
    return point + (value - point[axis]) / dir[axis] * dir;
  }
  Vec3 at_height(float z) const { return at(2, z); }
  // Orthogonal projection of p onto the line.
  Vec3 project(const Vec3& p) const { return point + (p - point).dot(dir) * dir; }
};

// The principal-axis line of `points`; nullopt for fewer than two points or when they all
// coincide (no direction).
std::optional<Line> fit_line(std::span<const Vec3> points);

}  // namespace bodyskel
