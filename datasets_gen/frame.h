// The output frame of a synthetic body: up axis, facing direction, units, origin.
//
// Bodies are built in the model frame (datasets_gen/body_model.h: metres, +y up, +z facing,
// +x anatomical left) and moved to the output frame by a rotation (no mirror: left stays
// the character's left), a scale and an offset, applied alike to the mesh and to the
// ground-truth joints.
#pragma once

#include "core/mesh.h"

#include <Eigen/Core>

#include <optional>
#include <string_view>

namespace bodyskel {

enum class Units : uint8_t { M, Cm, Mm };
std::string_view units_symbol(Units u);                  // "m", "cm", "mm"
std::string_view units_name(Units u);                    // "metre", "centimetre", "millimetre"
std::optional<Units> parse_units(std::string_view text); // "m" / "cm" / "mm"
float units_per_metre(Units u);                          // 1, 100, 1000

struct OutputFrame {
  // +y or +z (the two conventions of real files; others are rejected).
  SignedAxis up{Axis::Y, 1};
  // Degrees, the facing direction's turn about `up` (right-hand rule, counter-clockwise
  // seen from above). 0 faces +z when y is up (the MakeHuman convention) and -y when z is
  // up (Blender's); 90 then faces +x (y up) or +x (z up, like CesiumMan). Any value.
  float yaw = 0.0f;
  Units units = Units::M;
  // Added last, in output units: where the model origin (the floor under the pelvis) lands.
  Vec3 offset = Vec3::Zero();
};

// p_out = scale * rotation * p_model + offset.
struct FrameTransform {
  Eigen::Matrix3f rotation = Eigen::Matrix3f::Identity();
  float scale = 1.0f;
  Vec3 offset = Vec3::Zero();
  Vec3 point(const Vec3& p) const { return scale * (rotation * p) + offset; }
  Vec3 direction(const Vec3& d) const { return rotation * d; }
};

// Throws InputError for an up axis other than +y/+z, a non-finite yaw or offset.
FrameTransform frame_transform(const OutputFrame& frame);

}  // namespace bodyskel
