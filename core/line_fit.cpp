#include "core/line_fit.h"

#include <Eigen/Eigenvalues>

namespace bodyskel {

template <typename Scalar>
PointSpread<Scalar> point_spread(std::span<const Vec3> points, std::span<const Scalar> weights) {
  using Vector = typename PointSpread<Scalar>::Vector;
  auto weight = [&](size_t i) { return weights.empty() ? Scalar(1) : weights[i]; };
  PointSpread<Scalar> s;
  for (size_t i = 0; i < points.size(); ++i) s.mean += weight(i) * points[i].cast<Scalar>(), s.weight += weight(i);
  if (!(s.weight > 0)) return PointSpread<Scalar>{};
  s.mean /= s.weight;
  for (size_t i = 0; i < points.size(); ++i) {
    const Vector d = points[i].cast<Scalar>() - s.mean;
    s.scatter += (weight(i) * d) * d.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<typename PointSpread<Scalar>::Matrix> eig(s.scatter);
  s.eigenvalues = eig.eigenvalues();
  s.axes = eig.eigenvectors();
  return s;
}

template PointSpread<float> point_spread(std::span<const Vec3>, std::span<const float>);
template PointSpread<double> point_spread(std::span<const Vec3>, std::span<const double>);

std::optional<Line> fit_line(std::span<const Vec3> points) {
  if (points.size() < 2) return std::nullopt;
  const PointSpread<float> s = point_spread<float>(points);
  if (s.scatter.trace() <= 0.0f) return std::nullopt;
  return Line{s.mean, s.axes.col(2)};
}

}  // namespace bodyskel
