// Fits to points: the weighted mean and scatter of a point set with its eigen-
// decomposition (what a body's principal axes, a plane of best fit and a line of best
// fit are read from), and the straight line through points (least squares of the
// perpendicular distances; a limb's axis read from its curve-skeleton nodes).
#pragma once

#include "core/mesh.h"

#include <Eigen/Core>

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

// The weighted mean of points and their scatter, sum of w (p - mean)(p - mean)^T, with its
// eigen-decomposition, in Scalar (float or double) arithmetic. Two passes over the points
// (mean, then scatter about it), not one of sums of p p^T, which loses the spread of
// points far from the origin to rounding.
template <typename Scalar>
struct PointSpread {
  using Vector = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix = Eigen::Matrix<Scalar, 3, 3>;
  Vector mean = Vector::Zero();
  Scalar weight = 0;                   // sum of the weights (the count when unweighted)
  Matrix scatter = Matrix::Zero();
  Vector eigenvalues = Vector::Zero();  // of the scatter, ascending
  Matrix axes = Matrix::Identity();     // columns: the matching unit eigenvectors
};

// `weights`: one per point, or empty for 1 each. No points (or weights summing to 0 or
// less): weight 0 and a zero mean and scatter.
template <typename Scalar>
PointSpread<Scalar> point_spread(std::span<const Vec3> points, std::span<const Scalar> weights = {});

// The principal-axis line of `points`; nullopt for fewer than two points or when they all
// coincide (no direction).
std::optional<Line> fit_line(std::span<const Vec3> points);

}  // namespace bodyskel
