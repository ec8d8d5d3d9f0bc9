#include "export/collada_rig_writer.h"

#include "capsule_body.h"
#include "core/error.h"
#include "external_tools.h"
#include "io/collada_reader.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <pugixml.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>

namespace bodyskel {
namespace {

using testing::CapsuleBody;

const CapsuleBody& small_body() {
  static const CapsuleBody b = testing::z_up_decimetres(testing::make_capsule_body({.cell = 0.025f}));
  return b;
}
const SkinWeights& small_weights() {
  static const SkinWeights w = compute_skin_weights(testing::rig_input(small_body()));
  return w;
}

std::string write(JointNaming naming, const std::string& name) {
  const std::string path = testing::scratch_dir("collada_" + name) + "/" + name + ".dae";
  write_collada_rig(path, testing::rig_input(small_body()), small_weights(), naming);
  return path;
}

TEST(ColladaRigWriter, AssimpListsEveryJointAndBone) {
  const std::string problem = testing::assimp_problem();
  ASSERT_TRUE(problem.empty()) << problem;
  for (JointNaming naming : {JointNaming::Bodyskel, JointNaming::Mixamo}) {
    const std::string path = write(naming, "info");
    const testing::CommandResult r = testing::run_command("assimp info " + testing::quoted(path));
    ASSERT_EQ(r.exit_code, 0) << r.output;
    // Every joint is a node of the hierarchy...
    const std::string tree = r.output.substr(r.output.find("Node hierarchy:"));
    for (int j = 0; j < kJointCount; ++j) {
      const std::string sid = collada_joint_sid(static_cast<Joint>(j), naming);
      EXPECT_TRUE(std::regex_search(tree, std::regex("[└├]╴" + sid + "\\b"))) << sid << "\n" << tree;
    }
    // ... and the triangle mesh has a bone for every joint that carries weight.
    std::smatch m;
    ASSERT_TRUE(std::regex_search(r.output, m, std::regex(R"(\[(\d+) / (\d+) / (\d+) \| triangle\])"))) << r.output;
    EXPECT_EQ(std::stoi(m[2]), 16);
  }
}

TEST(ColladaRigWriter, AssimpReadsBackTheJoints) {
  const std::string problem = testing::assimp_problem();
  ASSERT_TRUE(problem.empty()) << problem;
  const std::string path = write(JointNaming::Mixamo, "readback");
  const std::string json_path = path + ".assjson";
  const testing::CommandResult r =
      testing::run_command("assimp export " + testing::quoted(path) + " " + testing::quoted(json_path) + " -fassjson");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(json_path);
  const nlohmann::json scene = nlohmann::json::parse(in);
  const CapsuleBody& body = small_body();
  const auto row_major = [](const nlohmann::json& m) {
    Eigen::Matrix4d out;
    for (int i = 0; i < 16; ++i) out(i / 4, i % 4) = m.at(i).get<double>();
    return out;
  };
  // Node transforms composed from the pelvis down give the joints (assimp may rotate the
  // root for the up axis; that is above the pelvis).
  std::map<std::string, Eigen::Vector3d> found;
  std::function<void(const nlohmann::json&, const Eigen::Matrix4d&, bool)> walk =
      [&](const nlohmann::json& node, const Eigen::Matrix4d& parent, bool below_pelvis) {
        const std::string name = node.at("name");
        const bool is_pelvis = name == collada_joint_sid(Joint::Pelvis, JointNaming::Mixamo);
        const Eigen::Matrix4d g =
            (below_pelvis ? parent : Eigen::Matrix4d::Identity()) * row_major(node.at("transformation"));
        if (below_pelvis || is_pelvis) found[name] = g.block<3, 1>(0, 3);
        if (node.contains("children"))
          for (const auto& c : node["children"]) walk(c, g, below_pelvis || is_pelvis);
      };
  walk(scene.at("rootnode"), Eigen::Matrix4d::Identity(), false);
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    const std::string sid = collada_joint_sid(joint, JointNaming::Mixamo);
    ASSERT_TRUE(found.count(sid)) << sid;
    EXPECT_LT((found[sid] - body.joints[joint].cast<double>()).norm(), 1e-4) << sid;
  }
  // The bones' offset matrices (inverse bind matrices) put the same joints in mesh space.
  int bones = 0;
  for (const auto& mesh : scene.at("meshes")) {
    if (!mesh.contains("bones")) continue;
    for (const auto& bone : mesh["bones"]) {
      const std::string name = bone.at("name");
      const Eigen::Vector3d p = row_major(bone.at("offsetmatrix")).inverse().block<3, 1>(0, 3);
      ASSERT_TRUE(found.count(name)) << name;
      EXPECT_LT((p - found[name]).norm(), 1e-4) << name;
      ++bones;
    }
  }
  EXPECT_GE(bones, 16);
}

TEST(ColladaRigWriter, AssetCarriesTheInputFrameAndUnit) {
  const std::string path = write(JointNaming::Bodyskel, "asset");
  pugi::xml_document doc;
  ASSERT_TRUE(doc.load_file(path.c_str()));
  const pugi::xml_node asset = doc.child("COLLADA").child("asset");
  EXPECT_STREQ(doc.child("COLLADA").attribute("version").value(), "1.4.1");
  EXPECT_STREQ(asset.child_value("up_axis"), "Z_UP");
  EXPECT_STREQ(asset.child("unit").attribute("name").value(), "decimeter");
  EXPECT_DOUBLE_EQ(asset.child("unit").attribute("meter").as_double(), 0.1);
  // A declared up axis wins over the body's.
  RigInput rig = testing::rig_input(small_body());
  rig.declared_up = SignedAxis{Axis::Y, 1};
  rig.unit_meters.reset();
  write_collada_rig(path, rig, small_weights(), JointNaming::Bodyskel);
  ASSERT_TRUE(doc.load_file(path.c_str()));
  EXPECT_STREQ(doc.child("COLLADA").child("asset").child_value("up_axis"), "Y_UP");
  EXPECT_FALSE(doc.child("COLLADA").child("asset").child("unit"));
  // The skin: identity bind shape, one weight list per vertex, joints by sid.
  const pugi::xml_node skin = doc.select_node("//library_controllers/controller/skin").node();
  ASSERT_TRUE(skin);
  EXPECT_STREQ(skin.child_value("bind_shape_matrix"), "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1");
  EXPECT_EQ(skin.child("vertex_weights").attribute("count").as_uint(), small_body().mesh.vertex_count());
  EXPECT_EQ(doc.select_nodes("//node[@type='JOINT']").size(), static_cast<size_t>(kJointCount));
}

TEST(ColladaRigWriter, OurColladaReaderLoadsTheMeshBack) {
  const std::string path = write(JointNaming::Bodyskel, "reread");
  const Mesh m = read_collada(path);
  EXPECT_EQ(m.triangle_count(), small_body().mesh.triangle_count());
  ASSERT_TRUE(m.meta.declared_up.has_value());
  EXPECT_EQ(*m.meta.declared_up, (SignedAxis{Axis::Z, 1}));
  ASSERT_TRUE(m.meta.unit_meters.has_value());
  EXPECT_DOUBLE_EQ(*m.meta.unit_meters, 0.1);
  const Aabb a = bounds(m), b = bounds(small_body().mesh);
  EXPECT_LT((a.lo - b.lo).norm() + (a.hi - b.hi).norm(), 1e-4f);
}

TEST(ColladaRigWriter, FailsWithOutputError) {
  RigInput rig = testing::rig_input(small_body());
  EXPECT_THROW(write_collada_rig("/nonexistent-dir/x.dae", rig, small_weights(), JointNaming::Bodyskel), OutputError);
  SkinWeights bad = small_weights();
  bad.joint[3][0] = 40;
  const std::string path = testing::scratch_dir("collada_fail") + "/x.dae";
  EXPECT_THROW(write_collada_rig(path, rig, bad, JointNaming::Bodyskel), OutputError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace bodyskel
