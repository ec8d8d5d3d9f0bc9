#include "io/local_origin.h"

namespace bodyskel {

Vec3d local_origin(const Eigen::AlignedBox3d& box) {
  if (box.isEmpty() || !box.min().allFinite() || !box.max().allFinite()) return Vec3d::Zero();
  const Vec3d centre = box.center();
  return centre.cwiseAbs().maxCoeff() > kFarOriginDiagonals * box.diagonal().norm() ? centre : Vec3d::Zero();
}

}  // namespace bodyskel
