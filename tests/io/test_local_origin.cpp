// Files far from their own origin (io/local_origin.h): every reader that reads in double
// keeps a body at UTM coordinates to its float precision, and save_mesh writes it back in
// the file's coordinates or refuses.
#include "core/error.h"
#include "io/local_origin.h"
#include "io/mesh_io.h"
#include "io/mesh_stats.h"

#include "io_test_util.h"

#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <charconv>
#include <cstring>
#include <limits>

namespace bodyskel {
namespace {

using test::ScratchDir;

// A UTM easting / northing / height: float spacing there is 0.03 / 0.5 / 0 m.
const Vec3d kFar(512345.678, 5123456.789, 234.5);

// A 1.8 m tall ellipsoid around (0, 0, 0): the local positions.
Mesh body() {
  Mesh m = test::uv_sphere(16, 24);
  for (Vec3& p : m.positions) p = p.cwiseProduct(Vec3(0.3f, 0.2f, 0.9f));
  return m;
}

std::string text(double x) {
  char buf[32];
  return {buf, std::to_chars(buf, buf + sizeof buf, x).ptr};
}

std::string far_point_text(const Vec3& p, const char* sep) {
  const Vec3d q = kFar + p.cast<double>();
  return text(q.x()) + sep + text(q.y()) + sep + text(q.z());
}

// Largest distance between each loaded vertex, in the file's coordinates, and its point.
double worst_error(const Mesh& loaded, const Mesh& local) {
  EXPECT_EQ(loaded.vertex_count(), local.vertex_count());
  double worst = 0.0;
  for (uint32_t v = 0; v < std::min(loaded.vertex_count(), local.vertex_count()); ++v)
    worst = std::max(worst, (loaded.meta.file_point(loaded.positions[v]) - (kFar + local.positions[v].cast<double>())).norm());
  return worst;
}

// Float keeps 1e-7 of the body's size relative to its box centre; at the far point
// itself it would keep 0.25 m.
constexpr double kTolerance = 1e-6;

LoadOptions raw() {
  LoadOptions o;
  o.weld = false;  // vertex i stays vertex i
  return o;
}

TEST(LocalOrigin, ZeroNearTheOriginTheBoxCentreFarFromIt) {
  const Eigen::AlignedBox3d unit(Vec3d(-0.5, -0.5, -0.5), Vec3d(0.5, 0.5, 0.5));  // diagonal sqrt(3)
  const double d = std::sqrt(3.0);
  EXPECT_EQ(local_origin(unit), Vec3d::Zero());
  const Vec3d near(0.0, (kFarOriginDiagonals - 1) * d, 0.0), far(0.0, (kFarOriginDiagonals + 1) * d, 0.0);
  EXPECT_EQ(local_origin(unit.translated(near)), Vec3d::Zero());
  EXPECT_EQ(local_origin(unit.translated(far)), far);
  EXPECT_EQ(local_origin(unit.translated(-far)), -far);  // either sign, any axis
  EXPECT_EQ(local_origin(unit.translated(Vec3d(0, 0, -far.y()))), Vec3d(0, 0, -far.y()));
}

TEST(LocalOrigin, EmptyOrNonFiniteBoxesKeepZero) {
  EXPECT_EQ(local_origin(Eigen::AlignedBox3d()), Vec3d::Zero());
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(local_origin(Eigen::AlignedBox3d(kFar, Vec3d(kFar.x(), inf, kFar.z()))), Vec3d::Zero());
  // A NaN coordinate is the cleanup's to report, with its vertex: the origin stays out of it.
  ScratchDir dir;
  const std::string obj = "v " + far_point_text(Vec3::Zero(), " ") + "\nv 1 nan 2\nv " +
                          far_point_text(Vec3(0, 0, 1), " ") + "\nf 1 2 3\n";
  try {
    load_mesh(dir.write("nan.obj", obj));
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("vertex 1"), std::string::npos) << e.what();
  }
}

TEST(FarFromOrigin, ObjIsKeptToFloatPrecision) {
  const Mesh local = body();
  std::string obj;
  for (const Vec3& p : local.positions) obj += "v " + far_point_text(p, " ") + "\n";
  for (const Tri& t : local.triangles)
    obj += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  ScratchDir dir;
  const Mesh m = load_mesh(dir.write("utm.obj", obj), raw());
  EXPECT_LT((m.meta.origin - kFar).norm(), 1e-6);  // the box's centre
  EXPECT_LT(worst_error(m, local), kTolerance);
  EXPECT_EQ(m.triangles, local.triangles);

  // `bodyskel info --json`: the box in the file's coordinates, and the origin.
  const nlohmann::json j = to_json(mesh_stats(m), m.meta);
  EXPECT_NEAR(j["bounding_box"]["min"][1].get<double>(), kFar.y() - 0.2, kTolerance);
  EXPECT_NEAR(j["bounding_box"]["max"][2].get<double>(), kFar.z() + 0.9, kTolerance);
  EXPECT_NEAR(j["origin"][1].get<double>(), kFar.y(), kTolerance);
  EXPECT_TRUE(to_json(mesh_stats(local), local.meta)["origin"].is_null());
}

TEST(FarFromOrigin, PlyDoublePropertiesAreKeptInAsciiAndBinary) {
  const Mesh local = body();
  const std::string header = "element vertex " + std::to_string(local.vertex_count()) +
                             "\nproperty double x\nproperty double y\nproperty double z\nelement face " +
                             std::to_string(local.triangle_count()) + "\nproperty list uchar int vertex_indices\nend_header\n";
  std::string ascii = "ply\nformat ascii 1.0\n" + header, binary = "ply\nformat binary_little_endian 1.0\n" + header;
  for (const Vec3& p : local.positions) {
    ascii += far_point_text(p, " ") + "\n";
    const Vec3d q = kFar + p.cast<double>();
    for (int k = 0; k < 3; ++k) test::put(binary, q[k]);
  }
  for (const Tri& t : local.triangles) {
    ascii += "3 " + std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + "\n";
    test::put(binary, uint8_t(3));
    for (uint32_t v : t) test::put(binary, int32_t(v));
  }
  ScratchDir dir;
  for (const auto& [name, bytes] : {std::pair{"ascii.ply", ascii}, std::pair{"binary.ply", binary}}) {
    const Mesh m = load_mesh(dir.write(name, bytes), raw());
    EXPECT_NE(m.meta.origin, Vec3d::Zero()) << name;
    EXPECT_LT(worst_error(m, local), kTolerance) << name;
  }
}

TEST(FarFromOrigin, ColladaCoordinatesAndTransformsAreComposedInDouble) {
  const Mesh local = body();
  // Half the offset in the array, half in the node's <translate>.
  std::string array;
  for (const Vec3& p : local.positions) {
    const Vec3d q = 0.5 * kFar + p.cast<double>();
    array += text(q.x()) + " " + text(q.y()) + " " + text(q.z()) + " ";
  }
  std::string tris;
  for (const Tri& t : local.triangles) tris += std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " ";
  const Vec3d half = 0.5 * kFar;
  const std::string n = std::to_string(local.vertex_count());
  const std::string doc =
      "<?xml version=\"1.0\"?><COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">"
      "<library_geometries><geometry id=\"g\"><mesh><source id=\"p\"><float_array id=\"a\" count=\"" +
      std::to_string(3 * local.vertex_count()) + "\">" + array +
      "</float_array><technique_common><accessor source=\"#a\" count=\"" + n +
      "\" stride=\"3\"/></technique_common></source><vertices id=\"v\"><input semantic=\"POSITION\" source=\"#p\"/>"
      "</vertices><triangles count=\"" + std::to_string(local.triangle_count()) +
      "\"><input semantic=\"VERTEX\" source=\"#v\" offset=\"0\"/><p>" + tris +
      "</p></triangles></mesh></geometry></library_geometries><library_visual_scenes><visual_scene id=\"s\">"
      "<node id=\"n\"><translate>" + text(half.x()) + " " + text(half.y()) + " " + text(half.z()) +
      "</translate><instance_geometry url=\"#g\"/></node></visual_scene></library_visual_scenes>"
      "<scene><instance_visual_scene url=\"#s\"/></scene></COLLADA>";
  ScratchDir dir;
  const Mesh m = load_mesh(dir.write("utm.dae", doc), raw());
  EXPECT_NE(m.meta.origin, Vec3d::Zero());
  EXPECT_LT(worst_error(m, local), kTolerance);
}

TEST(FarFromOrigin, GltfNodeTranslationIsComposedInDouble) {
  // glTF positions are float32: far bodies are placed by their node's (double) translation.
  const Mesh local = body();
  tinygltf::Model g;
  tinygltf::Buffer buf;
  buf.data.resize(local.vertex_count() * sizeof(Vec3) + local.triangle_count() * sizeof(Tri));
  std::memcpy(buf.data.data(), local.position_data(), local.vertex_count() * sizeof(Vec3));
  std::memcpy(buf.data.data() + local.vertex_count() * sizeof(Vec3), local.index_data(), local.triangle_count() * sizeof(Tri));
  g.buffers.push_back(buf);
  for (const auto& [offset, length] : {std::pair{size_t(0), local.vertex_count() * sizeof(Vec3)},
                                       std::pair{local.vertex_count() * sizeof(Vec3), local.triangle_count() * sizeof(Tri)}}) {
    tinygltf::BufferView view;
    view.buffer = 0;
    view.byteOffset = offset;
    view.byteLength = length;
    g.bufferViews.push_back(view);
  }
  tinygltf::Accessor pos, idx;
  pos.bufferView = 0;
  pos.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  pos.type = TINYGLTF_TYPE_VEC3;
  pos.count = local.vertex_count();
  pos.minValues = {-0.3, -0.2, -0.9};
  pos.maxValues = {0.3, 0.2, 0.9};
  idx.bufferView = 1;
  idx.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT;
  idx.type = TINYGLTF_TYPE_SCALAR;
  idx.count = 3 * local.triangle_count();
  g.accessors = {pos, idx};
  tinygltf::Primitive prim;
  prim.attributes["POSITION"] = 0;
  prim.indices = 1;
  prim.mode = TINYGLTF_MODE_TRIANGLES;
  g.meshes.emplace_back().primitives.push_back(prim);
  tinygltf::Node node;
  node.mesh = 0;
  node.translation = {kFar.x(), kFar.y(), kFar.z()};
  g.nodes.push_back(node);
  g.scenes.emplace_back().nodes = {0};
  g.defaultScene = 0;
  g.asset.version = "2.0";
  ScratchDir dir;
  const std::string path = dir.path("utm.glb");
  ASSERT_TRUE(tinygltf::TinyGLTF().WriteGltfSceneToFile(&g, path, true, true, false, true));
  const Mesh m = load_mesh(path, raw());
  EXPECT_NE(m.meta.origin, Vec3d::Zero());
  EXPECT_LT(worst_error(m, local), kTolerance);
}

// save_mesh adds the origin back in Collada; the other formats go through OpenMesh's
// float points, so they refuse such a mesh rather than write it 0.25 m off.
TEST(FarFromOrigin, SaveMeshWritesColladaInTheFileCoordinatesAndRefusesFloatFormats) {
  Mesh m = body();
  const Mesh local = m;
  m.meta.origin = kFar;
  ScratchDir dir;
  save_mesh(dir.path("far.dae"), m);
  EXPECT_LT(worst_error(load_mesh(dir.path("far.dae"), raw()), local), kTolerance);
  for (const char* ext : {".ply", ".obj", ".stl", ".off"}) {
    const std::string path = dir.path(std::string("far") + ext);
    try {
      save_mesh(path, m);
      ADD_FAILURE() << ext << ": written";
    } catch (const OutputError& e) {
      EXPECT_NE(std::string(e.what()).find(".dae"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(std::filesystem::exists(path)) << ext;
  }
}

}  // namespace
}  // namespace bodyskel
