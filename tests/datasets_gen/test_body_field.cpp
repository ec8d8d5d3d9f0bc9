#include "datasets_gen/body_field.h"

#include "core/error.h"
#include "datasets_gen/body_model.h"
#include "datasets_gen/marching_cubes.h"
#include "datasets_gen/rng.h"
#include "mesh_checks.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace bodyskel {
namespace {

BodyField fingered_body() {
  BodyParams p;
  p.fingers = true;
  p.belly = 0.5f;
  p.breasts = 0.5f;
  p.pose = Pose::Down;
  return BodyField(build_body_model(p).shape);
}

// sample() prunes per region; it must still return value()'s bits at every point, and its
// Lipschitz bound must hold between points of the region.
TEST(BodyField, PrunedSamplingEqualsFullEvaluationBitForBit) {
  const BodyField f = fingered_body();
  const Aabb b = f.bounds();
  Rng r(7);
  size_t pruned_regions = 0;
  for (int region = 0; region < 400; ++region) {
    const float size = std::pow(10.0f, r.uniform(-2.5f, -0.3f));
    const Vec3 lo(r.uniform(b.lo.x(), b.hi.x()), r.uniform(b.lo.y(), b.hi.y()), r.uniform(b.lo.z(), b.hi.z()));
    Aabb box;
    box.extend(lo);
    box.extend(lo + Vec3::Constant(size));
    std::vector<Vec3> pts(64);
    for (Vec3& p : pts) p = lo + size * Vec3(r.unit(), r.unit(), r.unit());
    std::vector<float> out(pts.size());
    const float lip = f.sample(box, 0.0f, pts, out);
    for (size_t i = 0; i < pts.size(); ++i) ASSERT_EQ(out[i], f.value(pts[i])) << "region " << region;
    for (size_t i = 0; i + 1 < pts.size(); i += 2)
      EXPECT_LE(std::abs(out[i] - out[i + 1]), lip * (pts[i] - pts[i + 1]).norm() * 1.001f + 1e-6f);
    pruned_regions += lip <= f.lipschitz();
  }
  EXPECT_GT(pruned_regions, 0u);
}

TEST(BodyField, FastMarchingCubesEqualsDenseReferenceOnABody) {
  const BodyField f = fingered_body();
  const MarchingCubesOptions o{.cell = 0.02f};
  Mesh fast = marching_cubes(f, o);
  Mesh ref = marching_cubes_reference(f, o);
  ASSERT_EQ(fast.triangle_count(), ref.triangle_count());
  ASSERT_EQ(fast.vertex_count(), ref.vertex_count());
  std::vector<std::array<float, 3>> a, c;
  for (const Vec3& p : fast.positions) a.push_back({p.x(), p.y(), p.z()});
  for (const Vec3& p : ref.positions) c.push_back({p.x(), p.y(), p.z()});
  std::sort(a.begin(), a.end());
  std::sort(c.begin(), c.end());
  EXPECT_EQ(a, c);
}

TEST(BodyField, SurfaceLiesInsideBounds) {
  const BodyField f = fingered_body();
  Mesh m = marching_cubes(f, {.cell = 0.01f});
  const Aabb b = f.bounds(), mb = bounds(m);
  EXPECT_TRUE((mb.lo.array() >= b.lo.array()).all() && (mb.hi.array() <= b.hi.array()).all());
}

TEST(BodyField, DominantPartsMatchTheReference) {
  const BodyField f = fingered_body();
  Mesh m = marching_cubes(f, {.cell = 0.01f});
  std::vector<uint8_t> parts = f.dominant_parts(m.positions);
  ASSERT_EQ(parts.size(), m.positions.size());
  std::array<size_t, kPartCount> count{};
  for (size_t i = 0; i < parts.size(); ++i) {
    ASSERT_EQ(parts[i], f.dominant_part_reference(m.positions[i]));
    ASSERT_LT(parts[i], kPartCount);
    ++count[parts[i]];
  }
  for (size_t c : count) EXPECT_GT(c, parts.size() / 20);  // every part is there
  // The model is mirror symmetric: left and right counts agree within a few percent.
  EXPECT_NEAR(double(count[1]) / count[2], 1.0, 0.05);
  EXPECT_NEAR(double(count[3]) / count[4], 1.0, 0.05);
}

TEST(BodyField, RejectsBrokenShapes) {
  BodyShape empty;
  EXPECT_THROW(BodyField{empty}, InputError);
  BodyShape s;
  s.primitives.push_back(Primitive::capsule(Part::Torso, 0, Vec3::Zero(), Vec3::UnitY(), 0.1f, 0.1f));
  s.group_k = {0.01f, 0.01f};
  s.nodes = {{0, 0, 0.0f}};  // an operand used twice
  EXPECT_THROW(BodyField{s}, InputError);
  s.nodes = {{0, 1, 0.0f}};
  s.group_k = {0.01f, 0.0f};  // a zero blend radius
  EXPECT_THROW(BodyField{s}, InputError);
  s.group_k = {0.01f, 0.01f};
  EXPECT_NO_THROW(BodyField{s});
}

}  // namespace
}  // namespace bodyskel
