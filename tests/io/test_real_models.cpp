// Every shared real model loads with the counts and topology its README.txt states, the
// fast and OpenMesh paths agree on it, and CesiumMan.dae matches its extracted mesh.obj.
#include "io/collada_reader.h"
#include "io/mesh_io.h"
#include "io/mesh_stats.h"

#include "io_test_util.h"

#include <gtest/gtest.h>

#include <fstream>
#include <regex>

namespace bodyskel {
namespace {

struct Stated {
  uint32_t vertices = 0, triangles = 0, components = 0, boundary = 0, non_manifold = 0;
};

// Parses "mesh.obj : N vertices, M triangles" and "topology : C connected components, B
// boundary edges, E non-manifold edges" from the model's README.txt.
Stated stated_counts(const std::string& model) {
  std::ifstream in(test::real_model(model) + "/README.txt");
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  Stated s;
  std::smatch m;
  const std::regex counts(R"(mesh\.obj\s*:\s*(\d+) vertices, (\d+) triangles)");
  const std::regex topo(R"(topology\s*:\s*(\d+) connected components, (\d+) boundary edges, (\d+) non-manifold edges)");
  EXPECT_TRUE(std::regex_search(text, m, counts)) << model;
  if (m.size() == 3) {
    s.vertices = std::stoul(m[1]);
    s.triangles = std::stoul(m[2]);
  }
  EXPECT_TRUE(std::regex_search(text, m, topo)) << model;
  if (m.size() == 4) {
    s.components = std::stoul(m[1]);
    s.boundary = std::stoul(m[2]);
    s.non_manifold = std::stoul(m[3]);
  }
  return s;
}

class RealModel : public testing::TestWithParam<std::string> {};

TEST_P(RealModel, LoadsWithStatedCountsAndTopology) {
  const Stated want = stated_counts(GetParam());
  const Mesh m = load_mesh(test::real_model(GetParam()) + "/mesh.obj");
  EXPECT_EQ(m.vertex_count(), want.vertices);
  EXPECT_EQ(m.triangle_count(), want.triangles);
  EXPECT_EQ(m.meta.format, "obj");
  EXPECT_EQ(m.meta.input_triangles, want.triangles);  // no face of the file lost
  const MeshStats s = mesh_stats(m);
  EXPECT_EQ(s.components, want.components);
  EXPECT_EQ(s.boundary_edges, want.boundary);
  EXPECT_EQ(s.non_manifold_edges, want.non_manifold);
}

TEST_P(RealModel, FastReaderMatchesOpenMesh) {
  const std::string path = test::real_model(GetParam()) + "/mesh.obj";
  LoadOptions reference;
  reference.use_fast_readers = false;
  const Mesh fast = load_mesh(path);
  const Mesh om = load_mesh(path, reference);
  ASSERT_EQ(fast.vertex_count(), om.vertex_count());
  ASSERT_EQ(fast.triangle_count(), om.triangle_count());
  for (uint32_t v = 0; v < fast.vertex_count(); ++v) ASSERT_EQ(fast.positions[v], om.positions[v]) << v;
  for (uint32_t t = 0; t < fast.triangle_count(); ++t) ASSERT_EQ(fast.triangles[t], om.triangles[t]) << t;
}

INSTANTIATE_TEST_SUITE_P(Shared, RealModel,
                         testing::Values("cesiumman", "mh_male", "mh_female", "mh_child", "mh_female_skirt", "ninja",
                                         "q_adventurer"));

TEST(RealCollada, CesiumManMatchesItsObj) {
  const Mesh dae = load_mesh(test::real_model("cesiumman") + "/CesiumMan.dae");
  const Mesh obj = load_mesh(test::real_model("cesiumman") + "/mesh.obj");
  EXPECT_EQ(dae.meta.format, "dae");
  ASSERT_TRUE(dae.meta.declared_up.has_value());
  EXPECT_EQ(*dae.meta.declared_up, (SignedAxis{Axis::Z, 1}));
  ASSERT_TRUE(dae.meta.unit_meters.has_value());
  EXPECT_DOUBLE_EQ(*dae.meta.unit_meters, 1.0);
  EXPECT_EQ(dae.meta.unit_name, "meter");
  ASSERT_EQ(dae.vertex_count(), obj.vertex_count());
  ASSERT_EQ(dae.triangle_count(), obj.triangle_count());
  const double tol = 1e-5 * bounds(obj).diagonal();
  double worst_same_order = 0.0;
  for (uint32_t v = 0; v < dae.vertex_count(); ++v)
    worst_same_order = std::max(worst_same_order, double((dae.positions[v] - obj.positions[v]).norm()));
  EXPECT_LE(worst_same_order, tol);
  for (uint32_t t = 0; t < dae.triangle_count(); ++t) EXPECT_EQ(dae.triangles[t], obj.triangles[t]) << t;

  // What `bodyskel info --json` reports for it.
  const nlohmann::json j = to_json(mesh_stats(dae), dae.meta);
  EXPECT_EQ(j["format"], "dae");
  EXPECT_EQ(j["vertices"], 2338);
  EXPECT_EQ(j["components"], 1);
  EXPECT_EQ(j["up_axis"], "+z");
  EXPECT_EQ(j["units"]["name"], "meter");
  EXPECT_EQ(j["units"]["meters"], 1.0);
  EXPECT_TRUE(to_json(mesh_stats(obj), obj.meta)["up_axis"].is_null());
}

}  // namespace
}  // namespace bodyskel
