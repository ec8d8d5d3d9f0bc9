#include "core/line_fit.h"

#include <Eigen/Eigenvalues>

namespace bodyskel {

std::optional<Line> fit_line(std::span<const Vec3> points) {
  if (points.size() < 2) return std::nullopt;
  Vec3 mean = Vec3::Zero();
  for (const Vec3& p : points) mean += p;
  mean /= static_cast<float>(points.size());
  Eigen::Matrix3f cov = Eigen::Matrix3f::Zero();
  for (const Vec3& p : points) cov += (p - mean) * (p - mean).transpose();
  if (cov.trace() <= 0.0f) return std::nullopt;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3f> eig(cov);
  return Line{mean, eig.eigenvectors().col(2)};
}

}  // namespace bodyskel
