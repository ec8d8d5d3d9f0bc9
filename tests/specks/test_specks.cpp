// drop_specks on pieces made of boxes and grids: what is kept, what is dropped, and the
// vertex map.
#include <gtest/gtest.h>

#include "algo/specks.h"
#include "support/mesh_pieces.h"

#include <cmath>

namespace bodyskel {
namespace {

using test::add_box;
using test::add_grid;

// A mesh holding the body the tests stand beside things: a box 0.4 x 0.3 x 1.8 m (its
// diagonal ~1.87) from the origin.
Mesh body_box() {
  Mesh m;
  add_box(m, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));
  return m;
}

TEST(Specks, CrumbsGoAndTheVertexMapLeadsBack) {
  Mesh m = body_box();
  add_box(m, Vec3(1, 1, 1), Vec3(1.02f, 1.02f, 1.02f));     // crumb far away
  add_box(m, Vec3(0.4f, 0, 1), Vec3(0.5f, 0.1f, 1.1f));     // hand-sized (diag 0.17): kept
  const BodyPieces p = drop_specks(m);
  EXPECT_EQ(p.dropped_pieces, 1u);
  EXPECT_EQ(p.dropped_vertices, 8u);
  ASSERT_EQ(p.mesh.vertex_count(), 16u);
  EXPECT_EQ(p.mesh.triangle_count(), 24u);
  ASSERT_EQ(p.input_vertex.size(), 16u);
  for (uint32_t v = 0; v < 16; ++v) EXPECT_EQ(p.mesh.positions[v], m.positions[p.input_vertex[v]]);
  EXPECT_EQ(p.input_vertex[8], 16u);  // the hand's first vertex, after the dropped crumb
}

TEST(Specks, JudgedAgainstTheWholeBodyNotTheLargestShell) {
  // Clothes as shells: the largest piece (trousers, diag ~1.0) is half the body (~1.9).
  // A piece of diag 0.07 is over 5 % of the trousers but under 5 % of the body: a crumb.
  Mesh m;
  add_box(m, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 0.9f));       // trousers
  add_box(m, Vec3(0, 0, 0.85f), Vec3(0.4f, 0.3f, 1.6f));    // shirt, overlapping them
  add_box(m, Vec3(0.1f, 0.1f, 1.55f), Vec3(0.3f, 0.3f, 1.8f));  // head, overlapping the shirt
  add_box(m, Vec3(0.6f, 0, 0.5f), Vec3(0.64f, 0.04f, 0.54f));   // crumb beside the body
  const BodyPieces p = drop_specks(m);
  EXPECT_EQ(p.dropped_pieces, 1u);
  EXPECT_EQ(p.mesh.vertex_count(), 24u);
}

TEST(Specks, NothingToDropLeavesTheMeshUncopied) {
  Mesh m;
  add_box(m, Vec3(0, 0, 0), Vec3(1, 1, 1));
  add_box(m, Vec3(2, 0, 0), Vec3(2.5f, 0.5f, 0.5f));
  const BodyPieces p = drop_specks(m);
  EXPECT_EQ(p.dropped_pieces, 0u);
  EXPECT_TRUE(p.mesh.positions.empty());
  EXPECT_TRUE(p.input_vertex.empty());
  EXPECT_EQ(drop_specks(Mesh{}).dropped_pieces, 0u);  // empty input: nothing, no crash
}

TEST(Specks, FlatSheetsAreNeverTheBodyWhateverTheirSize) {
  // A floor 4 m across under a 1.8 m body (larger than it: by size alone it would be the
  // body) and a thin slab (a platform 2 cm thick) are sheets; a curved sheet (a cape's
  // shell, half a cylinder) is not. The ground plane is off here (it would take the floor
  // and the slab beneath it first: PlatformBeneathTheGroundGoesWithIt).
  SpeckOptions sheets;
  sheets.ground.min_share = 2;
  Mesh m;
  add_box(m, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));
  add_grid(m, 8, [](float u, float v) { return Vec3(4 * u - 2, 4 * v - 2, -0.01f); });
  add_box(m, Vec3(-1.5f, -1.5f, -0.05f), Vec3(1.5f, 1.5f, -0.03f));
  add_grid(m, 8, [](float u, float v) {
    const float a = static_cast<float>(M_PI) * u;
    return Vec3(0.2f + 0.3f * std::cos(a), 0.15f - 0.3f * std::sin(a), 0.6f + v);
  });
  const BodyPieces p = drop_specks(m, sheets);
  EXPECT_EQ(p.dropped_pieces, 2u);
  EXPECT_EQ(p.dropped_sheets, 2u);
  EXPECT_EQ(p.dropped_sheet_vertices, 81u + 8u);
  EXPECT_EQ(p.dropped_vertices, p.dropped_sheet_vertices);
  ASSERT_EQ(p.mesh.vertex_count(), 8u + 81u);  // the body and the cape
  EXPECT_EQ(p.input_vertex[8], 8u + 81u + 8u);  // the cape's first vertex, after both sheets
  SpeckOptions lax = sheets;
  lax.flat_ratio = 0;  // no sheets: the floor, now the largest piece, keeps everything
  EXPECT_EQ(drop_specks(m, lax).dropped_pieces, 0u);
}

TEST(Specks, ASecondBodyApartIsCountedTouchingShellsAreNot) {
  // A body (a box 1.8 m tall) and a half cylinder round it as tall, 0.35 m out at the
  // nearest: their boxes overlap, their surfaces do not come within separate_gap (5.6 cm
  // here) of each other: a second body. The same sheet 2 cm off the box's edges (a shell,
  // a cape) touches it; so does a box set on top of it; a second box 0.2 m beside the
  // first is a second body, a smaller one (a prop under separate_body_size) is not.
  const auto body_and_sheet = [](float radius) {
    Mesh m;
    add_box(m, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));  // edges 0.25 from the axis
    add_grid(m, 16, [&](float u, float v) {
      const float a = static_cast<float>(M_PI) * u;
      return Vec3(0.2f + radius * std::cos(a), 0.15f - radius * std::sin(a), 1.8f * v);
    });
    return m;
  };
  EXPECT_EQ(drop_specks(body_and_sheet(0.6f)).separate_bodies, 1u);
  EXPECT_EQ(drop_specks(body_and_sheet(0.27f)).separate_bodies, 0u);
  Mesh two;
  add_box(two, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));
  add_box(two, Vec3(0.6f, 0, 0), Vec3(1.0f, 0.3f, 1.7f));
  EXPECT_EQ(drop_specks(two).separate_bodies, 1u);
  Mesh stacked;
  add_box(stacked, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.0f));
  add_box(stacked, Vec3(0, 0, 1.0f), Vec3(0.4f, 0.3f, 1.8f));
  EXPECT_EQ(drop_specks(stacked).separate_bodies, 0u);
  Mesh prop;
  add_box(prop, Vec3(0, 0, 0), Vec3(0.4f, 0.3f, 1.8f));
  add_box(prop, Vec3(0.6f, 0, 0), Vec3(0.9f, 0.3f, 0.9f));  // diagonal 1.0 of 1.87
  EXPECT_EQ(drop_specks(prop).separate_bodies, 0u);
  EXPECT_EQ(drop_specks(prop).dropped_pieces, 0u);
}

TEST(Specks, PlatformBeneathTheGroundGoesWithIt) {
  // A body standing on a box 1.2 m across and 0.15 m deep: the box's top is the ground
  // plane (with the body's bottom face on it), the rest of the box lies wholly beneath.
  Mesh m = body_box();
  add_box(m, Vec3(-0.4f, -0.45f, -0.15f), Vec3(0.8f, 0.75f, 0));
  const BodyPieces p = drop_specks(m);
  EXPECT_EQ(p.ground_triangles, 4u);  // the platform's top and the body's bottom face
  EXPECT_EQ(p.ground_vertices, 0u);   // each corner of theirs is a side's too
  EXPECT_EQ(p.dropped_beneath, 1u);
  EXPECT_EQ(p.dropped_beneath_vertices, 8u);
  EXPECT_EQ(p.dropped_sheets, 0u);
  ASSERT_EQ(p.mesh.vertex_count(), 8u);  // the body's corners, its bottom ones on its sides
  for (uint32_t v = 0; v < 8; ++v) {
    EXPECT_LT(p.input_vertex[v], 8u) << v;
    EXPECT_EQ(p.mesh.positions[v], m.positions[p.input_vertex[v]]) << v;
  }
  EXPECT_EQ(p.mesh.triangle_count(), 10u);
}

TEST(Specks, ThinOrSmallPlatformsGoToo) {
  // A round body 1.8 m tall (a tube 0.3 m across) on a platform. A turntable 1.2 m across
  // and 1.5 cm thick: its top and bottom lay within two offset bins of four tolerances of
  // each other, and the bottom, tried first and refused (the box's sides rise from it all
  // round), kept the top from being tried. A pedestal 0.56 m across and 10 cm deep, whose
  // top holds 12 % of the area: under the old least share of 15 %.
  struct Platform {
    float half, thick;
  };
  for (const Platform& platform : {Platform{0.6f, 0.015f}, Platform{0.28f, 0.1f}}) {
    SCOPED_TRACE(platform.thick);
    Mesh m;
    add_grid(m, 16, [](float u, float v) {
      const float a = 2 * static_cast<float>(M_PI) * u;
      return Vec3(0.15f * std::cos(a), 0.15f * std::sin(a), 1.8f * v);
    });
    const uint32_t body = m.vertex_count();
    add_box(m, Vec3(-platform.half, -platform.half, -platform.thick), Vec3(platform.half, platform.half, 0));
    const BodyPieces p = drop_specks(m);
    EXPECT_EQ(p.ground_triangles, 2u);  // the platform's top
    EXPECT_EQ(p.dropped_beneath, 1u);
    EXPECT_EQ(p.mesh.vertex_count(), body);
  }
}

TEST(Specks, RodsAreNeverTheBody) {
  // A pole 3 cm thick and 2.2 m tall 0.3 m beside a 1.8 m body: the largest piece by its
  // box, so the body would be a second body beside it; it is a rod and goes. A rod that
  // is the only piece stays (that is for the later stages to refuse).
  Mesh m = body_box();
  add_box(m, Vec3(0.7f, 0, 0), Vec3(0.73f, 0.03f, 2.2f));
  const BodyPieces p = drop_specks(m);
  EXPECT_EQ(p.separate_bodies, 0u);
  EXPECT_EQ(p.dropped_rods, 1u);
  // The pole is all that went: one piece, its 8 corners.
  EXPECT_TRUE(p.dropped_pieces == p.dropped_rods && p.dropped_vertices == p.dropped_rod_vertices);
  EXPECT_EQ(p.dropped_rod_vertices, 8u);
  ASSERT_EQ(p.mesh.vertex_count(), 8u);
  for (uint32_t v = 0; v < 8; ++v) EXPECT_EQ(p.input_vertex[v], v);
  SpeckOptions no_rods;
  no_rods.rod_ratio = 0;
  no_rods.flat_ratio = 0;  // a box's 8 corners spread too little across to stay solid
  EXPECT_EQ(drop_specks(m, no_rods).separate_bodies, 1u);
  Mesh pole;
  add_box(pole, Vec3(0.7f, 0, 0), Vec3(0.73f, 0.03f, 2.2f));
  EXPECT_EQ(drop_specks(pole).dropped_pieces, 0u);
}

TEST(Specks, OnlySheetsMeansNoneIsDropped) {
  // A flat input is not a body, but that is for the later stages to say.
  Mesh m;
  add_grid(m, 4, [](float u, float v) { return Vec3(u, v, 0); });
  add_grid(m, 4, [](float u, float v) { return Vec3(u, 0.5f, v); });
  EXPECT_EQ(drop_specks(m).dropped_pieces, 0u);
}

}  // namespace
}  // namespace bodyskel
