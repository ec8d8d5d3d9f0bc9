// A real model moved to UTM coordinates (io/local_origin.h): the same joints, moved, and
// every output in the file's coordinates (the skinned rigs relative to a recorded origin).
#include "fixtures.h"

#include "pipeline/extract.h"
#include "pipeline/outputs.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace bodyskel {
namespace {

namespace fs = std::filesystem;

// A UTM easting / northing / height: float spacing there is 0.03 / 0.5 / 0 of a unit,
// a quarter of a 1.8 m body's height at the northing.
const Vec3d kFar(512345.678, 5123456.789, 234.5);

std::string text(double x) {
  char buf[32];
  return {buf, std::to_chars(buf, buf + sizeof buf, x).ptr};
}

// `mesh` (origin zero) written as an OBJ at kFar + its positions, with every digit.
void write_far_obj(const std::string& path, const Mesh& mesh) {
  std::ofstream out(path);
  for (const Vec3& p : mesh.positions) {
    const Vec3d q = kFar + p.cast<double>();
    out << "v " << text(q.x()) << ' ' << text(q.y()) << ' ' << text(q.z()) << '\n';
  }
  for (const Tri& t : mesh.triangles) out << "f " << t[0] + 1 << ' ' << t[1] + 1 << ' ' << t[2] + 1 << '\n';
}

Vec3d json_point(const nlohmann::json& a) { return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()}; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

class FarOrigin : public testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new fs::path(fs::temp_directory_path() / ("bodyskel_far_" + std::to_string(::getpid())));
    fs::create_directories(*dir_);
    near_mesh_ = new Mesh(test::load_real("mh_female"));
    near_ = new ExtractResult(extract_skeleton(*near_mesh_, test::tbb_engine()));
    write_far_obj((*dir_ / "far.obj").string(), *near_mesh_);
    far_mesh_ = new Mesh(load_mesh((*dir_ / "far.obj").string()));
    far_ = new ExtractResult(extract_skeleton(*far_mesh_, test::tbb_engine()));
    OutputOptions out;
    out.debug = true;
    write_outputs((*dir_ / "out").string(), *far_mesh_, *far_, out);
  }
  static void TearDownTestSuite() {
    fs::remove_all(*dir_);
    delete dir_;
    delete near_mesh_;
    delete far_mesh_;
    delete near_;
    delete far_;
  }
  // The far pelvis in the file's coordinates, and a tolerance of 1e-5 of the stature
  // (the far run works in other float coordinates, relative to the box's centre).
  static Vec3d pelvis() { return far_mesh_->meta.file_point(far_->joints[Joint::Pelvis]); }
  static double tolerance() { return 1e-5 * near_->frame.stature; }

  static fs::path* dir_;
  static Mesh* near_mesh_;
  static Mesh* far_mesh_;
  static ExtractResult* near_;
  static ExtractResult* far_;
};
fs::path* FarOrigin::dir_ = nullptr;
Mesh* FarOrigin::near_mesh_ = nullptr;
Mesh* FarOrigin::far_mesh_ = nullptr;
ExtractResult* FarOrigin::near_ = nullptr;
ExtractResult* FarOrigin::far_ = nullptr;

TEST_F(FarOrigin, JointsAreTheNearModelsMoved) {
  ASSERT_NE(far_mesh_->meta.origin, Vec3d::Zero());
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(*dir_ / "out" / "joints.json"));
  for (int k = 0; k < kJointCount; ++k) {
    const Joint joint = static_cast<Joint>(k);
    const Vec3d want = kFar + near_->joints[joint].cast<double>();
    EXPECT_LT((far_mesh_->meta.file_point(far_->joints[joint]) - want).norm(), tolerance()) << joint_name(joint);
    EXPECT_LT((json_point(j["joints"][std::string(joint_name(joint))]) - want).norm(), tolerance()) << joint_name(joint);
  }
  EXPECT_EQ(far_->segmentation.vertex_part, near_->segmentation.vertex_part);
}

TEST_F(FarOrigin, RigsRecordTheOriginTheyAreRelativeTo) {
  // glTF and Collada: the pelvis relative to the origin, which they record (export/rig.h).
  const Vec3d origin = far_mesh_->meta.origin;
  const std::string glb = read_text(*dir_ / "out" / "rig.glb");
  ASSERT_GT(glb.size(), 20u);
  uint32_t json_length = 0;
  std::memcpy(&json_length, glb.data() + 12, 4);
  const nlohmann::json gltf = nlohmann::json::parse(glb.substr(20, json_length));
  int checked = 0;
  for (const nlohmann::json& node : gltf["nodes"]) {
    if (node.value("name", "") == "rig") checked += json_point(node["extras"]["file_origin"]) == origin;
    if (node.value("name", "") == "pelvis")
      checked += (json_point(node["translation"]) + origin - pelvis()).norm() < tolerance();
  }
  EXPECT_EQ(checked, 2);

  // Collada: the pelvis joint's matrix, row-major, translation in the fourth column.
  const std::string dae = read_text(*dir_ / "out" / "rig.dae");
  const size_t node = dae.find("id=\"pelvis\"");
  ASSERT_NE(node, std::string::npos);
  const size_t open = dae.find('>', dae.find("<matrix", node)) + 1;
  std::istringstream matrix(dae.substr(open, dae.find("</matrix>", open) - open));
  double m[16];
  for (double& v : m) matrix >> v;
  const size_t at = dae.find("<file_origin>");
  ASSERT_NE(at, std::string::npos);
  std::istringstream recorded(dae.substr(at + std::strlen("<file_origin>")));
  Vec3d o;
  recorded >> o.x() >> o.y() >> o.z();
  EXPECT_EQ(o, origin);
  EXPECT_LT((Vec3d(m[3], m[7], m[11]) + o - pelvis()).norm(), tolerance());

  // BVH, with no skin: the root's position channels in the file's coordinates.
  std::istringstream bvh(read_text(*dir_ / "out" / "rig.bvh"));
  std::string line;
  while (std::getline(bvh, line) && line.rfind("Frame Time:", 0) != 0) {
  }
  Vec3d root;
  bvh >> root.x() >> root.y() >> root.z();
  EXPECT_LT((root - pelvis()).norm(), tolerance());
}

TEST_F(FarOrigin, SkeletonAndLabelsAreInTheFileCoordinates) {
  Eigen::AlignedBox3d body;
  for (const Vec3& p : near_mesh_->positions) body.extend(kFar + p.cast<double>());

  // The curve skeleton's points lie inside the far body's box.
  std::istringstream obj(read_text(*dir_ / "out" / "curve_skeleton.obj"));
  std::string tag;
  size_t points = 0;
  for (std::string line; std::getline(obj, line);) {
    std::istringstream l(line);
    Vec3d p;
    if (!(l >> tag) || tag != "v" || !(l >> p.x() >> p.y() >> p.z())) continue;
    ++points;
    EXPECT_TRUE(body.contains(p)) << line;
  }
  EXPECT_GT(points, 20u);

  // labels.ply holds doubles: its first vertex is the file's first vertex.
  const std::string ply = read_text(*dir_ / "out" / "labels.ply");
  EXPECT_NE(ply.find("property double x"), std::string::npos);
  const size_t body_start = ply.find("end_header\n") + std::strlen("end_header\n");
  ASSERT_GE(ply.size(), body_start + 24);
  Vec3d first;
  std::memcpy(first.data(), ply.data() + body_start, 24);
  EXPECT_LT((first - (kFar + near_mesh_->positions[0].cast<double>())).norm(), tolerance());
}

}  // namespace
}  // namespace bodyskel
