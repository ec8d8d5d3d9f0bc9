// Skin weights and the glTF/Collada outputs on datasets_gen's synthetic bodies: arms
// lowered towards the thighs, dense enough for the clustered solve, random
// proportions and poses, scan artefacts (specks without a part, holes, a skirt), other
// frames and units.
#include "datasets_gen/synthetic_body.h"
#include "export/collada_rig_writer.h"
#include "export/gltf_writer.h"
#include "export/skin_weights.h"

#include "external_tools.h"
#include "synthetic_rig.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <algorithm>
#include <regex>

namespace bodyskel {
namespace {

using testing::rig_of;

const SyntheticBody& arms_down() {
  static const SyntheticBody b = [] {
    BodyParams params;
    params.pose = Pose::Down;
    params.arm_angle = 0.0f;  // as close to the body as the generator allows
    GenOptions gen;
    gen.target_triangles = 200000;  // ~100k vertices: the clustered solve
    return generate_body(params, gen);
  }();
  return b;
}

float weight_of(const SkinWeights& w, uint32_t v, Joint j) {
  float sum = 0;
  for (int k = 0; k < 4; ++k)
    if (w.joint[v][k] == static_cast<uint8_t>(j)) sum += w.weight[v][k];
  return sum;
}

TEST(SyntheticBodies, ClusteredSolveKeepsHandAndThighApart) {
  const SyntheticBody& b = arms_down();
  ASSERT_GT(b.mesh.vertex_count(), SkinWeightOptions{}.max_solve_vertices);
  const SkinWeights w = compute_skin_weights(rig_of(b));
  for (uint32_t v = 0; v < b.mesh.vertex_count(); ++v) {
    float sum = 0;
    for (int k = 0; k < 4; ++k) {
      sum += w.weight[v][k];
      if (w.weight[v][k] > 0) {
        ASSERT_TRUE(part_allows_joint(b.vertex_part[v], static_cast<Joint>(w.joint[v][k]))) << v;
      }
    }
    ASSERT_NEAR(sum, 1.0f, 1e-6f);
  }
  // The thigh skin closest to the left hand follows the leg, the hand skin closest to the
  // left thigh follows the forearm and wrist, however close the two come.
  const Vec3 hand = 0.5f * (b.joints[Joint::LeftWrist] + b.joints[Joint::LeftHand]);
  const Vec3 thigh = 0.5f * (b.joints[Joint::LeftHip] + b.joints[Joint::LeftKnee]);
  const auto nearest = [&](Part part, const Vec3& to) {
    std::vector<std::pair<float, uint32_t>> d;
    for (uint32_t v = 0; v < b.mesh.vertex_count(); ++v)
      if (b.vertex_part[v] == static_cast<uint8_t>(part)) d.push_back({(b.mesh.positions[v] - to).norm(), v});
    std::partial_sort(d.begin(), d.begin() + 200, d.end());
    d.resize(200);
    return d;
  };
  for (const auto& [dist, v] : nearest(Part::LeftLeg, hand))
    EXPECT_GT(weight_of(w, v, Joint::LeftHip) + weight_of(w, v, Joint::LeftKnee) + weight_of(w, v, Joint::Pelvis), 0.99f) << v;
  for (const auto& [dist, v] : nearest(Part::LeftArm, thigh))
    EXPECT_GT(weight_of(w, v, Joint::LeftWrist) + weight_of(w, v, Joint::LeftElbow), 0.99f) << v;
}

TEST(SyntheticBodies, PosedThroughTheGlbSkin) {
  const SyntheticBody& b = arms_down();
  const RigInput rig = rig_of(b);
  const SkinWeights w = compute_skin_weights(rig);
  const std::string path = testing::scratch_dir("synthetic_pose") + "/body.glb";
  write_glb(path, rig, w);
  tinygltf::Model model;
  tinygltf::TinyGLTF loader;
  std::string err, warn;
  ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, path)) << err;
  // Joint matrices relative to "rig" (the mesh's own frame): all identity at rest; bending
  // the left elbow by 90 degrees about the body's left axis rotates the elbow's subtree.
  const tinygltf::Skin& skin = model.skins.at(0);
  const Vec3 left = b.up.vector().cross(b.forward).normalized();
  const Eigen::Matrix3f bend = Eigen::AngleAxisf(static_cast<float>(M_PI / 2), left).toRotationMatrix();
  const Vec3 elbow = b.joints[Joint::LeftElbow];
  std::array<Eigen::Affine3f, kJointCount> joint_matrix;
  for (int j = 0; j < kJointCount; ++j) {
    joint_matrix[j] = Eigen::Affine3f::Identity();
    for (std::optional<Joint> a = static_cast<Joint>(j); a; a = joint_parent(*a))
      if (*a == Joint::LeftElbow)
        joint_matrix[j] = Eigen::Translation3f(elbow) * bend * Eigen::Translation3f(-elbow);
  }
  // The file's skin, as stored: JOINTS_0 indexes skin.joints, in Joint order.
  ASSERT_EQ(model.nodes[skin.joints[static_cast<int>(Joint::LeftElbow)]].name, "left_elbow");
  const auto& prim = model.meshes[0].primitives[0];
  const auto raw = [&](const char* attr) {
    const tinygltf::Accessor& a = model.accessors[prim.attributes.at(attr)];
    const tinygltf::BufferView& view = model.bufferViews[a.bufferView];
    return model.buffers[view.buffer].data.data() + view.byteOffset + a.byteOffset;
  };
  const auto* joints = reinterpret_cast<const std::array<uint8_t, 4>*>(raw("JOINTS_0"));
  const auto* weights = reinterpret_cast<const std::array<float, 4>*>(raw("WEIGHTS_0"));
  const float forearm = (b.joints[Joint::LeftWrist] - elbow).norm();
  int moved = 0, still = 0;
  for (uint32_t v = 0; v < b.mesh.vertex_count(); ++v) {
    const Vec3& p = b.mesh.positions[v];
    Vec3 q = Vec3::Zero();
    for (int k = 0; k < 4; ++k) q += weights[v][k] * (joint_matrix[joints[v][k]] * p);
    const float shift = (q - p).norm();
    const uint8_t part = b.vertex_part[v];
    const float along = (p - elbow).dot(b.joints[Joint::LeftWrist] - elbow) / (forearm * forearm);
    if (part == static_cast<uint8_t>(Part::LeftArm) && along > 0.5f && along < 1.0f) {
      EXPECT_GT(shift, 0.5f * forearm * along) << v;
      ++moved;
    } else if (part != static_cast<uint8_t>(Part::LeftArm)) {
      EXPECT_LT(shift, 1e-6f * forearm) << part_name(static_cast<Part>(part)) << " vertex " << v;
      ++still;
    }
  }
  EXPECT_GT(moved, 100);
  EXPECT_GT(still, 10000);
}

TEST(SyntheticBodies, RandomBodiesWithArtefactsPassTheConsumers) {
  const std::string gltf_problem = testing::gltf_validator_problem(), assimp_problem = testing::assimp_problem();
  ASSERT_TRUE(gltf_problem.empty()) << gltf_problem;
  ASSERT_TRUE(assimp_problem.empty()) << assimp_problem;
  for (uint64_t seed : {3u, 11u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    GenOptions gen;
    gen.target_triangles = 30000;
    gen.seed = seed;
    gen.artefacts.specks = gen.artefacts.holes = gen.artefacts.skirt = true;
    gen.frame.up = SignedAxis{Axis::Z, 1};
    gen.frame.yaw = 90.0f * static_cast<float>(seed);
    gen.frame.units = Units::Cm;
    const SyntheticBody b = generate_body(random_body_params(seed), gen);
    const RigInput rig = rig_of(b);
    const SkinWeights w = compute_skin_weights(rig);
    const std::string dir = testing::scratch_dir("synthetic_" + std::to_string(seed));
    write_glb(dir + "/body.glb", rig, w, JointNaming::Smpl);
    const testing::CommandResult r = testing::validate_gltf(dir + "/body.glb");
    ASSERT_NE(r.exit_code, 2) << r.output;
    const nlohmann::json report = nlohmann::json::parse(r.output);
    EXPECT_EQ(report["issues"]["numErrors"], 0) << report["issues"].dump(1);
    write_collada_rig(dir + "/body.dae", rig, w, JointNaming::Smpl);
    const testing::CommandResult info = testing::run_command("assimp info " + testing::quoted(dir + "/body.dae"));
    ASSERT_EQ(info.exit_code, 0) << info.output;
    EXPECT_TRUE(std::regex_search(info.output, std::regex(R"(\[\d+ / 1[0-6] / \d+ \| triangle\])"))) << info.output;
  }
}

}  // namespace
}  // namespace bodyskel
