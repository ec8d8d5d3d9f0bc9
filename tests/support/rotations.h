// Turns in degrees and the angle between two directions, for the tests that tilt, roll
// and yaw their inputs. A header only, like mesh_pieces.h.
#pragma once

#include "core/mesh.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace bodyskel::test {

// The rotation by `degrees` about `axis` (any length).
inline Eigen::Matrix3f rotation_deg(float degrees, const Vec3& axis) {
  return Eigen::AngleAxisf(degrees * static_cast<float>(M_PI) / 180, axis.normalized()).toRotationMatrix();
}

inline float degrees_between(const Vec3& a, const Vec3& b) {
  return static_cast<float>(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0f, 1.0f)) * 180 / M_PI);
}

}  // namespace bodyskel::test
