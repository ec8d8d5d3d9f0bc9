// smooth_scan_noise on spheres: noise averaged away, the shape kept, meshes that are no
// dense scan left exactly as they are, and the parallel pass equal to the reference.
#include <gtest/gtest.h>

#include "algo/scan_noise.h"
#include "bvh/shapes.h"

#include <cmath>
#include <random>

namespace bodyskel {
namespace {

constexpr float kStature = 1.0f;  // the sphere stands in for a 1 m body
constexpr float kRadius = 0.1f;

// A dense sphere (edges ~1.6 mm, under the 3 mm at which a mesh counts as a scan) with
// every vertex moved along its normal by a normal deviate of `noise`.
Mesh noisy_sphere(float noise, int stacks = 200, int slices = 400) {
  Mesh m = shapes::uv_sphere(Vec3::Zero(), kRadius, stacks, slices);
  std::mt19937 rng(7);
  std::normal_distribution<float> deviate(0.0f, noise);
  for (Vec3& p : m.positions) p += deviate(rng) * p.normalized();
  return m;
}

struct RadialError {
  double mean = 0, rms = 0;  // of |p| - kRadius
};

RadialError radial_error(const Mesh& m) {
  RadialError e;
  for (const Vec3& p : m.positions) {
    const double d = p.norm() - kRadius;
    e.mean += d, e.rms += d * d;
  }
  e.mean /= static_cast<double>(m.vertex_count());
  e.rms = std::sqrt(e.rms / static_cast<double>(m.vertex_count()));
  return e;
}

TEST(ScanNoise, NoiseIsAveragedAwayAndTheShapeKept) {
  Mesh m = noisy_sphere(0.0005f);
  const RadialError before = radial_error(m);
  ASSERT_TRUE(smooth_scan_noise(m, vertex_adjacency(m), kStature));
  const RadialError after = radial_error(m);
  EXPECT_LT(after.rms, 0.4 * before.rms) << before.rms;
  // Shrinking a sphere 50 edges across is ~h^2 / (2 R) a pass: a hundredth of the noise.
  EXPECT_LT(std::abs(after.mean), 0.00005) << after.mean;
}

TEST(ScanNoise, HeavyNoiseIsAveragedOverAWiderRadius) {
  // 3 mm of noise lengthens the 1.6 mm edges to ~4.5 mm: past the 3 mm gate, which the
  // triangle count still passes, and past the 4 mm radius, which then grows with it.
  const Mesh noisy = noisy_sphere(0.003f);
  const RadialError before = radial_error(noisy);
  Mesh m = noisy;
  ASSERT_TRUE(smooth_scan_noise(m, vertex_adjacency(m), kStature));
  const RadialError after = radial_error(m);
  EXPECT_LT(after.rms, 0.5 * before.rms) << before.rms;  // measured 0.40
  EXPECT_LT(std::abs(after.mean), 0.1 * before.rms) << after.mean;  // the sphere kept
  // At the fixed radius most neighbours lie outside it.
  ScanNoiseOptions fixed;
  fixed.noise_radius = 0;
  Mesh narrow = noisy;
  ASSERT_TRUE(smooth_scan_noise(narrow, vertex_adjacency(narrow), kStature, fixed));
  EXPECT_GT(radial_error(narrow).rms, 0.7 * before.rms);  // measured 0.89
}

TEST(ScanNoise, ParallelPassesEqualTheReference) {
  Mesh fast = noisy_sphere(0.0005f, 150, 300);
  Mesh reference = fast;
  ScanNoiseOptions three;
  three.passes = 3;
  ASSERT_TRUE(smooth_scan_noise(fast, vertex_adjacency(fast), kStature, three));
  ASSERT_TRUE(smooth_scan_noise_reference(reference, kStature, three));
  ASSERT_EQ(fast.vertex_count(), reference.vertex_count());
  float worst = 0;
  for (uint32_t v = 0; v < fast.vertex_count(); ++v)
    worst = std::max(worst, (fast.positions[v] - reference.positions[v]).norm());
  EXPECT_LE(worst, 1e-7f);  // same neighbours in the same order: equal up to rounding
}

TEST(ScanNoise, AModelledMeshIsLeftExactlyAsItIs) {
  // 12 x 24: edges of 0.7-2.6 % of the stature, a character model's, not a scan's.
  const Mesh coarse = noisy_sphere(0.0005f, 12, 24);
  Mesh m = coarse;
  EXPECT_FALSE(smooth_scan_noise(m, vertex_adjacency(m), kStature));
  EXPECT_EQ(m.positions, coarse.positions);
  EXPECT_FALSE(smooth_scan_noise_reference(m, kStature));
  EXPECT_EQ(m.positions, coarse.positions);
}

TEST(ScanNoise, EdgesLongerThanTheRadiusDoNotCount) {
  // Past the gate, the weights alone: every edge is longer than the 4 mm support.
  const Mesh coarse = noisy_sphere(0.0005f, 12, 24);
  Mesh m = coarse;
  ScanNoiseOptions any_mesh;
  any_mesh.max_median_edge = 1.0f;
  EXPECT_TRUE(smooth_scan_noise(m, vertex_adjacency(m), kStature, any_mesh));
  EXPECT_EQ(m.positions, coarse.positions);
}

TEST(ScanNoise, ZeroRadiusOrPassesTurnItOff) {
  const Mesh dense = noisy_sphere(0.0005f, 150, 300);
  Mesh on = dense;
  ASSERT_TRUE(smooth_scan_noise(on, vertex_adjacency(on), kStature));  // a scan, by default smoothed
  ScanNoiseOptions no_radius, no_passes;
  no_radius.radius = 0;
  no_passes.passes = 0;
  for (const ScanNoiseOptions& off : {no_radius, no_passes}) {
    Mesh m = dense;
    EXPECT_FALSE(smooth_scan_noise(m, vertex_adjacency(m), kStature, off));
    EXPECT_EQ(m.positions, dense.positions);
  }
  Mesh empty;
  EXPECT_FALSE(smooth_scan_noise(empty, vertex_adjacency(empty), kStature));
}

}  // namespace
}  // namespace bodyskel
