#include "datasets_gen/artefacts.h"

#include "core/error.h"
#include "datasets_gen/synthetic_body.h"
#include "mesh_checks.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace bodyskel {
namespace {

TEST(Artefacts, ParsesListsAllAndNone) {
  Artefacts a = parse_artefacts("noise, holes");
  EXPECT_TRUE(a.noise && a.holes);
  EXPECT_FALSE(a.specks || a.skirt || a.shells || a.duplicate_vertices || a.uneven_density);
  EXPECT_EQ(to_string(a), "noise,holes");
  EXPECT_FALSE(parse_artefacts("none").any());
  EXPECT_FALSE(parse_artefacts("").any());
  Artefacts all = parse_artefacts("all");
  EXPECT_EQ(to_string(all), "noise,holes,specks,duplicate_vertices,uneven_density,shells,skirt");
  EXPECT_EQ(to_string(parse_artefacts(to_string(all))), to_string(all));
  try {
    parse_artefacts("noise,bogus");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("bogus"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("duplicate_vertices"), std::string::npos);
  }
}

class ArtefactEffect : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { clean_ = new SyntheticBody(with({})); }
  static void TearDownTestSuite() { delete clean_; }
  static SyntheticBody with(Artefacts a, uint64_t seed = 3) {
    GenOptions g;
    g.target_triangles = 30000;
    g.artefacts = a;
    g.seed = seed;
    BodyParams p;
    p.stature = 1.7f;
    return generate_body(p, g);
  }
  static const SyntheticBody& clean() { return *clean_; }
  static inline SyntheticBody* clean_ = nullptr;
};

TEST_F(ArtefactEffect, NoiseMovesVerticesAlongNormalsOnly) {
  Artefacts a;
  a.noise = true;
  SyntheticBody b = with(a);
  ASSERT_EQ(b.mesh.vertex_count(), clean().mesh.vertex_count());
  EXPECT_EQ(b.mesh.triangles, clean().mesh.triangles);
  float moved = 0.0f;
  for (uint32_t v = 0; v < b.mesh.vertex_count(); ++v) moved = std::max(moved, (b.mesh.positions[v] - clean().mesh.positions[v]).norm());
  EXPECT_GT(moved, 0.0005f);
  EXPECT_LT(moved, 0.0012f * 1.7f * 3.5f);  // sigma at most 0.12 % of H, deviates bounded by 3.46 sigma
  EXPECT_TRUE(test::topology(b.mesh).closed_manifold());
}

TEST_F(ArtefactEffect, HolesOpenTheSurfaceWithoutBreakingTheManifold) {
  Artefacts a;
  a.holes = true;
  SyntheticBody b = with(a);
  auto r = test::topology(b.mesh);
  EXPECT_GT(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_LT(b.mesh.triangle_count(), clean().mesh.triangle_count());
  EXPECT_FALSE(b.params["artefacts"]["applied"]["holes"].empty());
  EXPECT_EQ(b.vertex_part.size(), b.mesh.vertex_count());
}

TEST_F(ArtefactEffect, SpecksFloatApartUnlabelled) {
  Artefacts a;
  a.specks = true;
  SyntheticBody b = with(a);
  auto r = test::topology(b.mesh);
  const int specks = b.params["artefacts"]["applied"]["specks"]["count"].get<int>();
  EXPECT_GE(specks, 5);
  EXPECT_EQ(r.components, 1u + specks);
  EXPECT_TRUE(r.closed_manifold());
  const size_t unlabelled = std::count(b.vertex_part.begin(), b.vertex_part.end(), kNoPart);
  EXPECT_EQ(unlabelled, size_t(18 * specks));
  for (uint32_t v = clean().mesh.vertex_count(); v < b.mesh.vertex_count(); ++v) EXPECT_EQ(b.vertex_part[v], kNoPart);
}

TEST_F(ArtefactEffect, DuplicateVerticesSplitSharedCorners) {
  Artefacts a;
  a.duplicate_vertices = true;
  SyntheticBody b = with(a);
  EXPECT_EQ(b.mesh.triangle_count(), clean().mesh.triangle_count());
  EXPECT_GT(b.mesh.vertex_count(), clean().mesh.vertex_count());
  std::vector<std::array<float, 3>> p;
  for (const Vec3& v : b.mesh.positions) p.push_back({v.x(), v.y(), v.z()});
  std::sort(p.begin(), p.end());
  EXPECT_EQ(size_t(std::unique(p.begin(), p.end()) - p.begin()), size_t(clean().mesh.vertex_count()));
  EXPECT_GT(test::topology(b.mesh).boundary_edges, 0u);  // topologically torn along the patches
}

TEST_F(ArtefactEffect, UnevenDensityRefinesButStaysClosed) {
  Artefacts a;
  a.uneven_density = true;
  SyntheticBody b = with(a);
  EXPECT_GT(b.mesh.triangle_count(), clean().mesh.triangle_count() * 21 / 20);
  auto r = test::topology(b.mesh);
  EXPECT_TRUE(r.closed_manifold());
  EXPECT_EQ(r.euler, 2);
  EXPECT_TRUE(std::all_of(b.vertex_part.begin(), b.vertex_part.end(), [](uint8_t q) { return q < kPartCount; }));
}

TEST_F(ArtefactEffect, ShellsAreOverlappingOpenPieces) {
  Artefacts a;
  a.shells = true;
  SyntheticBody b = with(a);
  auto r = test::topology(b.mesh);
  EXPECT_GE(r.components, 6u);
  EXPECT_GT(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges, 0u);
  EXPECT_GT(b.mesh.triangle_count(), clean().mesh.triangle_count());  // overlaps duplicate bands
}

TEST_F(ArtefactEffect, SkirtIsAnOpenUnlabelledSheet) {
  Artefacts a;
  a.skirt = true;
  SyntheticBody b = with(a);
  auto r = test::topology(b.mesh);
  EXPECT_EQ(r.components, 2u);
  EXPECT_GT(r.boundary_edges, 0u);
  EXPECT_EQ(r.nonmanifold_edges + r.misoriented_edges, 0u);
  size_t sheet = std::count(b.vertex_part.begin(), b.vertex_part.end(), kNoPart);
  EXPECT_EQ(sheet, b.mesh.vertex_count() - clean().mesh.vertex_count());
  // Hangs around the legs: between the knees and the chest.
  float lo = 1e9f, hi = -1e9f;
  for (uint32_t v = clean().mesh.vertex_count(); v < b.mesh.vertex_count(); ++v) {
    lo = std::min(lo, b.mesh.positions[v].y());
    hi = std::max(hi, b.mesh.positions[v].y());
  }
  EXPECT_GT(lo, b.joints[Joint::LeftKnee].y());
  EXPECT_LT(hi, b.joints[Joint::Chest].y());
  EXPECT_GT(hi, b.joints[Joint::Pelvis].y());
}

TEST_F(ArtefactEffect, AllTogetherAreSeededAndKeepLabelsInStep) {
  SyntheticBody x = with(Artefacts::all(), 5), y = with(Artefacts::all(), 5), z = with(Artefacts::all(), 6);
  EXPECT_EQ(x.mesh.positions, y.mesh.positions);
  EXPECT_EQ(x.mesh.triangles, y.mesh.triangles);
  EXPECT_NE(x.mesh.positions, z.mesh.positions);
  EXPECT_EQ(x.vertex_part.size(), x.mesh.vertex_count());
  for (const Tri& t : x.mesh.triangles)
    for (uint32_t v : t) ASSERT_LT(v, x.mesh.vertex_count());
}

}  // namespace
}  // namespace bodyskel
