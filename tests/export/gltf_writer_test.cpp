#include "export/gltf_writer.h"

#include "capsule_body.h"
#include "core/error.h"
#include "external_tools.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

namespace bodyskel {
namespace {

using testing::CapsuleBody;
using Mat4 = Eigen::Matrix4d;

const CapsuleBody& body_y_up() {
  static const CapsuleBody b = testing::make_capsule_body({.cell = 0.02f});
  return b;
}
const CapsuleBody& body_z_up() {
  static const CapsuleBody b = testing::z_up_decimetres(body_y_up());
  return b;
}
const SkinWeights& weights_of(const CapsuleBody& body) {
  static std::map<const CapsuleBody*, SkinWeights> cache;
  auto it = cache.find(&body);
  if (it == cache.end()) it = cache.emplace(&body, compute_skin_weights(testing::rig_input(body))).first;
  return it->second;
}

// A glb read back with tinygltf, as a consumer sees it.
struct ReadBack {
  tinygltf::Model model;
  template <typename T>
  std::vector<T> accessor(int index) const {
    const tinygltf::Accessor& a = model.accessors.at(index);
    const tinygltf::BufferView& view = model.bufferViews.at(a.bufferView);
    const size_t elem = sizeof(T);
    const size_t stride = view.byteStride ? view.byteStride : elem;
    std::vector<T> out(a.count);
    const unsigned char* base = model.buffers.at(view.buffer).data.data() + view.byteOffset + a.byteOffset;
    for (size_t i = 0; i < a.count; ++i) std::memcpy(&out[i], base + i * stride, elem);
    return out;
  }
  int node(const std::string& name) const {
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (model.nodes[i].name == name) return static_cast<int>(i);
    return -1;
  }
  // Local transform of node i; `pose` overrides rotations (node -> quaternion).
  Mat4 local(int i, const std::map<int, Eigen::Quaterniond>& pose = {}) const {
    const tinygltf::Node& n = model.nodes[i];
    Mat4 m = Mat4::Identity();
    if (n.matrix.size() == 16) return Eigen::Map<const Mat4>(n.matrix.data());
    if (n.translation.size() == 3) m.block<3, 1>(0, 3) = Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]);
    Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
    if (n.rotation.size() == 4) q = Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]);
    if (auto it = pose.find(i); it != pose.end()) q = it->second;
    Eigen::Vector3d s(1, 1, 1);
    if (n.scale.size() == 3) s = Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]);
    m.block<3, 3>(0, 0) = q.toRotationMatrix() * s.asDiagonal();
    return m;
  }
  // Global transforms of all nodes of the default scene.
  std::vector<Mat4> globals(const std::map<int, Eigen::Quaterniond>& pose = {}) const {
    std::vector<Mat4> g(model.nodes.size(), Mat4::Identity());
    std::function<void(int, const Mat4&)> walk = [&](int i, const Mat4& parent) {
      g[i] = parent * local(i, pose);
      for (int c : model.nodes[i].children) walk(c, g[i]);
    };
    for (int root : model.scenes.at(model.defaultScene).nodes) walk(root, Mat4::Identity());
    return g;
  }
  // Linear blend skinning of the one skinned primitive, as a glTF viewer does it.
  std::vector<Eigen::Vector3d> skinned(const std::map<int, Eigen::Quaterniond>& pose = {}) const {
    const tinygltf::Primitive& prim = model.meshes.at(0).primitives.at(0);
    const auto pos = accessor<std::array<float, 3>>(prim.attributes.at("POSITION"));
    const auto joints = accessor<std::array<uint8_t, 4>>(prim.attributes.at("JOINTS_0"));
    const auto weights = accessor<std::array<float, 4>>(prim.attributes.at("WEIGHTS_0"));
    const tinygltf::Skin& skin = model.skins.at(0);
    const auto ibm = accessor<std::array<float, 16>>(skin.inverseBindMatrices);
    const std::vector<Mat4> g = globals(pose);
    std::vector<Mat4> joint_matrix(skin.joints.size());
    for (size_t j = 0; j < skin.joints.size(); ++j)
      joint_matrix[j] = g[skin.joints[j]] * Eigen::Map<const Eigen::Matrix4f>(ibm[j].data()).cast<double>();
    std::vector<Eigen::Vector3d> out(pos.size());
    for (size_t v = 0; v < pos.size(); ++v) {
      Mat4 m = Mat4::Zero();
      for (int k = 0; k < 4; ++k) m += weights[v][k] * joint_matrix[joints[v][k]];
      out[v] = (m * Eigen::Vector4d(pos[v][0], pos[v][1], pos[v][2], 1)).head<3>();
    }
    return out;
  }
};

ReadBack read_glb(const std::string& path) {
  ReadBack r;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  EXPECT_TRUE(loader.LoadBinaryFromFile(&r.model, &err, &warn, path)) << err;
  return r;
}

std::string write(const CapsuleBody& body, const std::string& name, JointNaming naming = JointNaming::Bodyskel) {
  const std::string path = testing::scratch_dir("gltf") + "/" + name + ".glb";
  write_glb(path, testing::rig_input(body), weights_of(body), naming);
  return path;
}

TEST(GltfWriter, PassesTheKhronosValidatorWithoutErrors) {
  const std::string problem = testing::gltf_validator_problem();
  ASSERT_TRUE(problem.empty()) << problem;
  for (const CapsuleBody* body : {&body_y_up(), &body_z_up()})
    for (JointNaming naming : {JointNaming::Bodyskel, JointNaming::Mixamo}) {
      const std::string path = write(*body, "validate", naming);
      const testing::CommandResult r = testing::validate_gltf(path);
      ASSERT_NE(r.exit_code, 2) << r.output;
      const nlohmann::json report = nlohmann::json::parse(r.output);
      EXPECT_EQ(report["issues"]["numErrors"], 0) << report["issues"].dump(1);
      EXPECT_EQ(report["issues"]["numWarnings"], 0) << report["issues"].dump(1);
      EXPECT_EQ(report["info"]["hasSkins"], true);
      EXPECT_EQ(report["info"]["maxInfluences"], 4);
      EXPECT_EQ(report["info"]["totalVertexCount"], body->mesh.vertex_count());
    }
}

TEST(GltfWriter, ValidatorCatchesABrokenFile) {
  // The check itself can fail: a glb whose weights do not sum to 1 is rejected.
  const std::string problem = testing::gltf_validator_problem();
  ASSERT_TRUE(problem.empty()) << problem;
  SkinWeights bad = weights_of(body_y_up());
  bad.weight[0] = {0.5f, 0.1f, 0, 0};
  bad.joint[0] = {1, 2, 0, 0};
  const std::string path = testing::scratch_dir("gltf_bad") + "/bad.glb";
  write_glb(path, testing::rig_input(body_y_up()), bad);
  const testing::CommandResult r = testing::validate_gltf(path);
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("ACCESSOR_WEIGHTS_NON_NORMALIZED"), std::string::npos);
}

TEST(GltfWriter, ReadsBackTheJointsAndNames) {
  for (const CapsuleBody* body : {&body_y_up(), &body_z_up()})
    for (JointNaming naming : {JointNaming::Bodyskel, JointNaming::Mixamo, JointNaming::Smpl}) {
      const ReadBack r = read_glb(write(*body, "names", naming));
      ASSERT_EQ(r.model.skins.size(), 1u);
      const tinygltf::Skin& skin = r.model.skins[0];
      ASSERT_EQ(skin.joints.size(), static_cast<size_t>(kJointCount));
      const int rig = r.node("rig");
      ASSERT_GE(rig, 0);
      // Joint positions relative to "rig" are joints.json, in the input's coordinates.
      const std::vector<Mat4> g = r.globals();
      const Mat4 to_rig = g[rig].inverse();
      for (int j = 0; j < kJointCount; ++j) {
        const Joint joint = static_cast<Joint>(j);
        const int n = skin.joints[j];
        EXPECT_EQ(r.model.nodes[n].name, exported_joint_name(joint, naming));
        const Eigen::Vector3d p = (to_rig * g[n]).block<3, 1>(0, 3);
        EXPECT_LT((p - body->joints[joint].cast<double>()).norm(), 1e-5 * body->unit_meters * 10)
            << joint_name(joint);
      }
      EXPECT_EQ(skin.skeleton, skin.joints[static_cast<int>(Joint::Pelvis)]);
      EXPECT_EQ(r.model.nodes[rig].children, std::vector<int>{skin.skeleton});
    }
  EXPECT_EQ(exported_joint_name(Joint::Pelvis, JointNaming::Mixamo), "mixamorig:Hips");
  EXPECT_EQ(exported_joint_name(Joint::LeftShoulder, JointNaming::Mixamo), "mixamorig:LeftArm");
  EXPECT_EQ(exported_joint_name(Joint::LeftShoulder, JointNaming::Smpl), "left_shoulder");
}

TEST(GltfWriter, BindPoseStandsUprightInMetresWhateverTheInputFrame) {
  // The z-up decimetre body, skinned in its bind pose, lands on the y-up metre original.
  const ReadBack r = read_glb(write(body_z_up(), "frame"));
  const std::vector<Eigen::Vector3d> skinned = r.skinned();
  const CapsuleBody& original = body_y_up();
  ASSERT_EQ(skinned.size(), original.mesh.vertex_count());
  double worst = 0;
  for (size_t v = 0; v < skinned.size(); ++v)
    worst = std::max(worst, (skinned[v] - original.mesh.positions[v].cast<double>()).norm());
  EXPECT_LT(worst, 1e-5);
}

TEST(GltfWriter, MeshFarFromItsOriginIsRiggedRelativeToItAndRecordsIt) {
  // The z-up decimetre body at UTM-like coordinates (io/local_origin.h): skinned, it lands
  // where the body near the origin does (export/rig.h says why), and "rig" records the
  // origin; the file still validates.
  CapsuleBody far = body_z_up();
  const Vec3d origin(5123456.7, -512345.6, 234.5);
  far.mesh.meta.origin = origin;
  const std::string path = testing::scratch_dir("gltf") + "/far.glb";
  write_glb(path, testing::rig_input(far), weights_of(body_z_up()), JointNaming::Bodyskel);
  const ReadBack r = read_glb(path);
  const std::vector<Eigen::Vector3d> skinned = r.skinned();
  const CapsuleBody& original = body_y_up();
  double worst = 0;
  for (size_t v = 0; v < skinned.size(); ++v)
    worst = std::max(worst, (skinned[v] - original.mesh.positions[v].cast<double>()).norm());
  EXPECT_LT(worst, 1e-5);
  const tinygltf::Value& recorded = r.model.nodes.at(r.node("rig")).extras.Get("file_origin");
  ASSERT_TRUE(recorded.IsArray());
  ASSERT_EQ(recorded.ArrayLen(), 3u);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(recorded.Get(k).GetNumberAsDouble(), origin[k]);
  const testing::CommandResult check = testing::validate_gltf(path);
  ASSERT_NE(check.exit_code, 2) << check.output;
  EXPECT_EQ(nlohmann::json::parse(check.output)["issues"]["numErrors"], 0) << check.output;
  EXPECT_FALSE(read_glb(write(body_z_up(), "near")).model.nodes.at(1).extras.Has("file_origin"));  // clears the folder
}

TEST(GltfWriter, PosingTheElbowMovesTheForearmOnly) {
  const CapsuleBody& body = body_z_up();
  const ReadBack r = read_glb(write(body, "pose", JointNaming::Mixamo));
  const int elbow = r.node("mixamorig:LeftForeArm");
  ASSERT_GE(elbow, 0);
  const std::vector<Eigen::Vector3d> rest = r.skinned();
  // 90 degrees about the elbow's left-right axis (input +x): a real elbow bend.
  const std::vector<Eigen::Vector3d> posed =
      r.skinned({{elbow, Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()))}});
  const Vec3 e = body.joints[Joint::LeftElbow], w = body.joints[Joint::LeftWrist];
  const float forearm = (w - e).norm();
  int forearm_count = 0, torso_count = 0;
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    const double moved = (posed[v] - rest[v]).norm() / 0.1;  // glTF metres -> input decimetres
    const Part part = static_cast<Part>(body.part[v]);
    const Vec3& p = body.mesh.positions[v];
    const float along = (p - e).dot(w - e) / (forearm * forearm);
    if (part == Part::LeftArm && along > 0.4f && along < 1.0f) {
      // Rigidly carried, a point at distance d from the axis moves by d * sqrt(2).
      const float d = (p - e).cross(Vec3::UnitX()).norm();
      EXPECT_GT(moved, 0.8 * d * std::sqrt(2.0)) << "forearm vertex " << v;
      ++forearm_count;
    } else if (part == Part::Torso || part == Part::RightArm || part == Part::LeftLeg || part == Part::RightLeg) {
      EXPECT_LT(moved, 1e-6) << part_name(part) << " vertex " << v;
      ++torso_count;
    }
  }
  EXPECT_GT(forearm_count, 50);
  EXPECT_GT(torso_count, 1000);
}

TEST(GltfWriter, FailsCleanlyAndAtomically) {
  const std::string dir = testing::scratch_dir("gltf_fail");
  const RigInput rig = testing::rig_input(body_y_up());
  EXPECT_THROW(write_glb(dir + "/no/such/dir/x.glb", rig, weights_of(body_y_up())), OutputError);
  // A bad skin is refused before anything is written; an existing file stays as it was.
  const std::string path = dir + "/keep.glb";
  { std::ofstream(path) << "old"; }
  SkinWeights short_skin = weights_of(body_y_up());
  short_skin.joint.pop_back();
  EXPECT_THROW(write_glb(path, rig, short_skin), OutputError);
  std::ifstream in(path);
  std::string content((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(content, "old");
  EXPECT_FALSE(std::filesystem::exists(path + ".tmp"));
  RigInput no_mesh;
  EXPECT_THROW(write_glb(path, no_mesh, short_skin), OutputError);
}

}  // namespace
}  // namespace bodyskel
