#include "datasets_gen/marching_cubes.h"

#include "core/error.h"
#include "mesh_checks.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace bodyskel {
namespace {

struct Sphere : ScalarField {
  Vec3 c{0.1f, -0.2f, 0.3f};
  float r = 1.0f;
  Aabb bounds() const override { Aabb b; b.extend(c - Vec3::Constant(r)); b.extend(c + Vec3::Constant(r)); return b; }
  float value(const Vec3& p) const override { return (p - c).norm() - r; }
};

struct Torus : ScalarField {
  float R = 1.0f, r = 0.35f;
  Aabb bounds() const override { Aabb b; b.extend(Vec3(-R - r, -R - r, -r)); b.extend(Vec3(R + r, R + r, r)); return b; }
  float value(const Vec3& p) const override {
    float q = std::hypot(p.x(), p.y()) - R;
    return std::hypot(q, p.z()) - r;
  }
};

// A gyroid sheet clipped to a ball: thin walls and saddles, so many ambiguous faces.
struct ClippedGyroid : ScalarField {
  float R = 1.0f, freq = 6.0f;
  Aabb bounds() const override { Aabb b; b.extend(Vec3::Constant(-R)); b.extend(Vec3::Constant(R)); return b; }
  float value(const Vec3& p) const override {
    Vec3 q = freq * p;
    float g = std::sin(q.x()) * std::cos(q.y()) + std::sin(q.y()) * std::cos(q.z()) + std::sin(q.z()) * std::cos(q.x());
    return std::max(g / freq * 0.5f, p.norm() - R);
  }
  float lipschitz() const override { return 1.5f; }
};

// Independent random values at the lattice points of a known grid: every corner sign
// pattern and face decision occurs. Positive outside a ball so the result is closed.
struct RandomLattice : ScalarField {
  float cell = 0.1f, R = 0.8f;
  Aabb bounds() const override { Aabb b; b.extend(Vec3::Constant(-R)); b.extend(Vec3::Constant(R)); return b; }
  float value(const Vec3& p) const override {
    if (p.norm() > R) return 1.0f;
    Eigen::Vector3i q = (p / cell).array().round().cast<int>();
    uint64_t h = uint64_t(q.x() + 1000) * 73856093ull ^ uint64_t(q.y() + 1000) * 19349663ull ^ uint64_t(q.z() + 1000) * 83492791ull;
    h ^= h >> 33; h *= 0xff51afd7ed558ccdull; h ^= h >> 33;
    return float(h % 2001) / 1000.0f - 1.0f + 0.001f;  // never exactly 0
  }
  float lipschitz() const override { return 1e9f; }  // no block may be skipped
};

// Triangles as position triples, rotated to start at the smallest and sorted, so two
// meshes that differ only in vertex and triangle order compare equal.
std::vector<std::array<float, 9>> canonical(const Mesh& m) {
  std::vector<std::array<float, 9>> out;
  for (const Tri& t : m.triangles) {
    std::array<std::array<float, 3>, 3> p;
    for (int c = 0; c < 3; ++c) p[c] = {m.positions[t[c]].x(), m.positions[t[c]].y(), m.positions[t[c]].z()};
    int s = int(std::min_element(p.begin(), p.end()) - p.begin());
    std::array<float, 9> row;
    for (int c = 0; c < 3; ++c)
      for (int a = 0; a < 3; ++a) row[3 * c + a] = p[(s + c) % 3][a];
    out.push_back(row);
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(MarchingCubes, SphereIsClosedGenusZeroAndOutward) {
  Sphere s;
  MarchingCubesStats st;
  Mesh m = marching_cubes(s, {.cell = 0.05f}, &st);
  auto r = test::topology(m);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.euler, 2);
  double exact = 4.0 / 3.0 * std::numbers::pi;
  EXPECT_NEAR(r.signed_volume, exact, 0.01 * exact);
  for (const Vec3& p : m.positions) EXPECT_NEAR((p - s.c).norm(), 1.0f, 0.01f);
}

TEST(MarchingCubes, MeshesOnlyANarrowBand) {
  Sphere s;
  MarchingCubesStats st;
  Mesh m = marching_cubes(s, {.cell = 0.01f}, &st);
  EXPECT_TRUE(test::topology(m).closed_manifold());
  EXPECT_LT(st.active_blocks * 4, st.blocks);
  const uint64_t lattice = uint64_t(st.grid.cells[0] + 1) * (st.grid.cells[1] + 1) * (st.grid.cells[2] + 1);
  EXPECT_LT(st.field_samples * 3, lattice);
}

TEST(MarchingCubes, TorusHasGenusOne) {
  Torus t;
  Mesh m = marching_cubes(t, {.cell = 0.04f});
  auto r = test::topology(m);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.euler, 0);
  EXPECT_GT(r.signed_volume, 0.0);
}

TEST(MarchingCubes, FastEqualsReferenceOnSaddleRichField) {
  ClippedGyroid g;
  const MarchingCubesOptions o{.cell = 0.021f};
  Mesh fast = marching_cubes(g, o);
  Mesh ref = marching_cubes_reference(g, o);
  EXPECT_EQ(fast.vertex_count(), ref.vertex_count());
  EXPECT_EQ(canonical(fast), canonical(ref));
  auto r = test::topology(fast);
  EXPECT_TRUE(r.closed_manifold()) << r.boundary_edges << " " << r.nonmanifold_edges << " "
                                   << r.misoriented_edges << " " << r.nonmanifold_vertices;
  EXPECT_GT(r.signed_volume, 0.0);
}

TEST(MarchingCubes, EveryCellConfigurationStitchesIntoAManifold) {
  RandomLattice f;
  const MarchingCubesOptions o{.cell = f.cell};
  Mesh fast = marching_cubes(f, o);
  Mesh ref = marching_cubes_reference(f, o);
  EXPECT_EQ(canonical(fast), canonical(ref));
  auto r = test::topology(fast);
  EXPECT_GT(fast.triangle_count(), 5000u);
  EXPECT_TRUE(r.closed_manifold()) << r.boundary_edges << " " << r.nonmanifold_edges << " "
                                   << r.misoriented_edges << " " << r.nonmanifold_vertices;
  EXPECT_EQ(r.degenerate_triangles, 0u);
}

TEST(MarchingCubes, NoTwoVerticesCoincide) {
  ClippedGyroid g;
  Mesh m = marching_cubes(g, {.cell = 0.03f});
  std::vector<std::array<float, 3>> p;
  for (const Vec3& v : m.positions) p.push_back({v.x(), v.y(), v.z()});
  std::sort(p.begin(), p.end());
  EXPECT_EQ(std::adjacent_find(p.begin(), p.end()), p.end());
}

TEST(MarchingCubes, SameOutputWhateverTheThreadCount) {
  Sphere s;
  Mesh a, b;
  {
    tbb::global_control one(tbb::global_control::max_allowed_parallelism, 1);
    a = marching_cubes(s, {.cell = 0.03f});
  }
  b = marching_cubes(s, {.cell = 0.03f});
  ASSERT_EQ(a.vertex_count(), b.vertex_count());
  ASSERT_EQ(a.triangle_count(), b.triangle_count());
  EXPECT_TRUE(std::equal(a.positions.begin(), a.positions.end(), b.positions.begin()));
  EXPECT_TRUE(std::equal(a.triangles.begin(), a.triangles.end(), b.triangles.begin()));
}

TEST(MarchingCubes, RejectsBadCellSizes) {
  Sphere s;
  EXPECT_THROW(marching_cubes(s, {.cell = 0.0f}), InputError);
  EXPECT_THROW(marching_cubes(s, {.cell = std::nanf("")}), InputError);
  EXPECT_THROW(marching_cubes(s, {.cell = 1e-7f}), InputError);
}

}  // namespace
}  // namespace bodyskel
