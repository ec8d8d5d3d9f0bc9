// vertex_areas: a third of each incident triangle's area per vertex.
#include <gtest/gtest.h>

#include "core/mesh.h"

namespace bodyskel {
namespace {

TEST(VertexAreas, ThirdOfEachIncidentTriangle) {
  // A 2 x 1 rectangle split into two triangles along its diagonal 0-2, plus an unused vertex.
  Mesh mesh;
  mesh.positions = {Vec3(0, 0, 0), Vec3(2, 0, 0), Vec3(2, 1, 0), Vec3(0, 1, 0), Vec3(5, 5, 5)};
  mesh.triangles = {{0, 1, 2}, {0, 2, 3}};
  const std::vector<float> area = vertex_areas(mesh);
  ASSERT_EQ(area.size(), 5u);
  EXPECT_FLOAT_EQ(area[0], 2.0f / 3.0f);  // both triangles, 1 each
  EXPECT_FLOAT_EQ(area[1], 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(area[2], 2.0f / 3.0f);
  EXPECT_FLOAT_EQ(area[3], 1.0f / 3.0f);
  EXPECT_FLOAT_EQ(area[4], 0.0f);
}

}  // namespace
}  // namespace bodyskel
