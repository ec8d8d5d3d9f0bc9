// save_mesh: every writable format reads back to the same mesh, bytes are deterministic,
// writes are atomic, and failures are OutputErrors that leave nothing behind.
#include "core/error.h"
#include "io/mesh_io.h"

#include "io_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>

namespace bodyskel {
namespace {

using test::ScratchDir;

// Vertices renumbered in order of first use by the triangles (STL keeps no indices).
Mesh first_use(const Mesh& m) {
  Mesh out;
  std::vector<uint32_t> id(m.vertex_count(), UINT32_MAX);
  for (Tri t : m.triangles) {
    for (uint32_t& v : t) {
      if (id[v] == UINT32_MAX) {
        id[v] = out.vertex_count();
        out.positions.push_back(m.positions[v]);
      }
      v = id[v];
    }
    out.triangles.push_back(t);
  }
  return out;
}

Mesh sample_mesh() {
  Mesh m = test::uv_sphere(24, 32, 0.8f);
  for (Vec3& p : m.positions) p = p * 1.37f + Vec3(0.1f, -2.0f, 1e-3f);  // digits that need all 9 places
  m.meta.declared_up = SignedAxis{Axis::Z, 1};
  m.meta.unit_meters = 0.01;
  m.meta.unit_name = "centimeter";
  return m;
}

class RoundTrip : public testing::TestWithParam<std::string> {};

TEST_P(RoundTrip, ReadsBackTheSameMesh) {
  const std::string ext = GetParam();
  ScratchDir dir;
  const Mesh m = sample_mesh();
  const std::string path = dir.path("out" + ext);
  save_mesh(path, m);
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  const Mesh back = load_mesh(path);
  const Mesh want = ext == ".stl" ? first_use(m) : m;
  ASSERT_EQ(back.vertex_count(), want.vertex_count());
  ASSERT_EQ(back.triangle_count(), want.triangle_count());
  EXPECT_EQ(back.positions, want.positions);  // bit-exact: every format keeps full float precision
  EXPECT_EQ(back.triangles, want.triangles);
  LoadOptions reference;
  reference.use_fast_readers = false;
  if (ext != ".dae") {
    const Mesh om = load_mesh(path, reference);
    EXPECT_EQ(om.positions, want.positions);
    EXPECT_EQ(om.triangles, want.triangles);
  }
}

TEST_P(RoundTrip, SameMeshSameBytes) {
  ScratchDir dir;
  const Mesh m = sample_mesh();
  save_mesh(dir.path("a" + GetParam()), m);
  save_mesh(dir.path("b" + GetParam()), m);
  const std::string a = test::read_bytes(dir.path("a" + GetParam()));
  EXPECT_FALSE(a.empty());
  EXPECT_EQ(a, test::read_bytes(dir.path("b" + GetParam())));
}

INSTANTIATE_TEST_SUITE_P(Formats, RoundTrip, testing::Values(".ply", ".obj", ".stl", ".off", ".dae"),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param.substr(1); });

TEST(Writers, BinaryLayouts) {
  ScratchDir dir;
  const Mesh m = sample_mesh();
  save_mesh(dir.path("m.ply"), m);
  save_mesh(dir.path("m.stl"), m);
  EXPECT_THAT(test::read_bytes(dir.path("m.ply")), testing::StartsWith("ply\nformat binary_little_endian 1.0\n"));
  EXPECT_EQ(test::read_bytes(dir.path("m.stl")).size(), 84u + 50u * m.triangle_count());
}

TEST(Writers, ColladaCarriesUpAxisAndUnit) {
  ScratchDir dir;
  Mesh m = sample_mesh();
  save_mesh(dir.path("m.dae"), m);
  const Mesh back = load_mesh(dir.path("m.dae"));
  ASSERT_TRUE(back.meta.declared_up);
  EXPECT_EQ(*back.meta.declared_up, (SignedAxis{Axis::Z, 1}));
  EXPECT_DOUBLE_EQ(back.meta.unit_meters.value_or(0), 0.01);
  EXPECT_EQ(back.meta.unit_name, "centimeter");
  // Collada has no way to say "-y": the axis is left out rather than written wrong.
  m.meta.declared_up = SignedAxis{Axis::Y, -1};
  m.meta.unit_meters.reset();
  save_mesh(dir.path("n.dae"), m);
  const Mesh n = load_mesh(dir.path("n.dae"));
  EXPECT_FALSE(n.meta.declared_up);
  EXPECT_FALSE(n.meta.unit_meters);
}

TEST(Writers, ColladaOpensInAssimp) {
  if (!std::filesystem::exists("/usr/bin/assimp")) GTEST_SKIP() << "assimp-utils not installed";
  ScratchDir dir;
  const Mesh m = sample_mesh();
  save_mesh(dir.path("m.dae"), m);
  const std::string cmd = "/usr/bin/assimp info '" + dir.path("m.dae") + "' > '" + dir.path("info.txt") + "' 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << test::read_bytes(dir.path("info.txt"));
  const std::string info = test::read_bytes(dir.path("info.txt"));
  EXPECT_THAT(info, testing::ContainsRegex("Vertices: +" + std::to_string(m.vertex_count())));
  EXPECT_THAT(info, testing::ContainsRegex("Faces: +" + std::to_string(m.triangle_count())));
}

TEST(Writers, FailuresAreOutputErrorsAndLeaveNoFile) {
  ScratchDir dir;
  const Mesh m = sample_mesh();
  EXPECT_THAT([&] { save_mesh(dir.path("m.fbx"), m); },
              testing::ThrowsMessage<OutputError>(testing::HasSubstr("cannot write '.fbx'")));
  const std::string missing_dir = dir.path("no/such/folder/m.ply");
  EXPECT_THROW(save_mesh(missing_dir, m), OutputError);
  EXPECT_FALSE(std::filesystem::exists(missing_dir));
  Mesh broken = m;
  broken.triangles.push_back({0, 1, broken.vertex_count()});
  EXPECT_THROW(save_mesh(dir.path("broken.obj"), broken), OutputError);
  EXPECT_FALSE(std::filesystem::exists(dir.path("broken.obj")));
  EXPECT_FALSE(std::filesystem::exists(dir.path("broken.obj.tmp")));
  // An existing file is replaced whole.
  save_mesh(dir.path("m.off"), test::pyramid());
  save_mesh(dir.path("m.off"), m);
  EXPECT_EQ(load_mesh(dir.path("m.off")).vertex_count(), m.vertex_count());
}

}  // namespace
}  // namespace bodyskel
