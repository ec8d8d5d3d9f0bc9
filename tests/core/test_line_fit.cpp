// point_spread (weighted mean, scatter and its axes) and fit_line, on points whose answer
// is known exactly.
#include <gtest/gtest.h>

#include "core/line_fit.h"

#include <cmath>
#include <optional>
#include <vector>

namespace bodyskel {
namespace {

TEST(PointSpread, WeightedMeanAndThePlanesNormal) {
  // A 3 x 2 grid in the plane z = 5, the corner (0, 0) weighted 7.
  const std::vector<Vec3> points = {{0, 0, 5}, {1, 0, 5}, {2, 0, 5}, {0, 1, 5}, {1, 1, 5}, {2, 1, 5}};
  const std::vector<double> weights = {7, 1, 1, 1, 1, 1};
  const PointSpread<double> s = point_spread<double>(points, weights);
  EXPECT_DOUBLE_EQ(s.weight, 12.0);
  EXPECT_NEAR(s.mean.x(), (1 + 2 + 1 + 2) / 12.0, 1e-12);
  EXPECT_NEAR(s.mean.y(), 3 / 12.0, 1e-12);
  EXPECT_NEAR(s.mean.z(), 5.0, 1e-12);
  // The least spread lies across the plane, the most along x; ascending eigenvalues.
  EXPECT_NEAR(s.eigenvalues[0], 0.0, 1e-9);
  EXPECT_LE(s.eigenvalues[1], s.eigenvalues[2]);
  EXPECT_NEAR(std::abs(s.axes.col(0).z()), 1.0, 1e-9);
  EXPECT_GT(std::abs(s.axes.col(2).x()), 0.9);
  // Unweighted: the count, the plain mean.
  const PointSpread<double> plain = point_spread<double>(points);
  EXPECT_DOUBLE_EQ(plain.weight, 6.0);
  EXPECT_NEAR(plain.mean.x(), 1.0, 1e-12);
  EXPECT_NEAR(plain.mean.y(), 0.5, 1e-12);
}

TEST(PointSpread, NoWeightIsNoSpread) {
  const std::vector<Vec3> points = {{1, 2, 3}, {4, 5, 6}};
  const std::vector<double> zero = {0, 0};
  const PointSpread<double> s = point_spread<double>(points, zero);
  EXPECT_EQ(s.weight, 0.0);
  EXPECT_TRUE(s.mean.isZero());
  EXPECT_TRUE(s.scatter.isZero());
  EXPECT_EQ(point_spread<float>(std::vector<Vec3>{}).weight, 0.0f);
}

TEST(FitLine, ThroughPointsOnALineAndNoneForOnePoint) {
  const std::vector<Vec3> points = {{1, 1, 0}, {2, 2, 0}, {3, 3, 0}, {4, 4, 0}};
  const std::optional<Line> line = fit_line(points);
  ASSERT_TRUE(line);
  EXPECT_TRUE(line->point.isApprox(Vec3(2.5f, 2.5f, 0)));
  EXPECT_NEAR(std::abs(line->dir.dot(Vec3(1, 1, 0).normalized())), 1.0f, 1e-6f);
  EXPECT_FALSE(fit_line(std::vector<Vec3>{{1, 2, 3}}));
  EXPECT_FALSE(fit_line(std::vector<Vec3>{{1, 2, 3}, {1, 2, 3}}));  // no direction
}

}  // namespace
}  // namespace bodyskel
