#include "datasets_gen/frame.h"

#include "core/error.h"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>

namespace bodyskel {

std::string_view units_symbol(Units u) {
  switch (u) {
    case Units::M: return "m";
    case Units::Cm: return "cm";
    case Units::Mm: return "mm";
  }
  return "?";
}

std::string_view units_name(Units u) {
  switch (u) {
    case Units::M: return "metre";
    case Units::Cm: return "centimetre";
    case Units::Mm: return "millimetre";
  }
  return "?";
}

std::optional<Units> parse_units(std::string_view text) {
  if (text == "m") return Units::M;
  if (text == "cm") return Units::Cm;
  if (text == "mm") return Units::Mm;
  return std::nullopt;
}

float units_per_metre(Units u) { return u == Units::M ? 1.0f : u == Units::Cm ? 100.0f : 1000.0f; }

FrameTransform frame_transform(const OutputFrame& frame) {
  const bool y_up = frame.up == SignedAxis{Axis::Y, 1};
  if (!y_up && !(frame.up == SignedAxis{Axis::Z, 1}))
    throw InputError("output frame", "up axis " + frame.up.name() + " is not supported", "use +y or +z");
  if (!std::isfinite(frame.yaw) || !frame.offset.allFinite())
    throw InputError("output frame", "yaw and offset must be finite");
  FrameTransform t;
  Eigen::Matrix3f base = Eigen::Matrix3f::Identity();
  if (!y_up) base << 1, 0, 0, 0, 0, -1, 0, 1, 0;  // model (x, y, z) -> (x, -z, y): y up becomes z up
  const float yaw = frame.yaw * std::numbers::pi_v<float> / 180.0f;
  t.rotation = Eigen::AngleAxisf(yaw, frame.up.vector()).toRotationMatrix() * base;
  t.scale = units_per_metre(frame.units);
  t.offset = frame.offset;
  return t;
}

}  // namespace bodyskel
