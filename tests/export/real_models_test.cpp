// The rigged outputs of the real models of shared/datasets/real, rigged with their
// ground-truth joints (bodyskel names via the semantic map, as score.py reads them) and
// parts from the nearest ground-truth bone: open boundaries, overlapping clothes, z-up
// Collada sources, low-poly meshes, decimetre units. Checked by the same consumers.
#include "export/collada_rig_writer.h"
#include "export/gltf_writer.h"
#include "export/preview_svg.h"
#include "export/skin_weights.h"

#include "external_tools.h"
#include "io/mesh_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <tiny_gltf.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>

namespace bodyskel {
namespace {

namespace fs = std::filesystem;

const fs::path kReal = fs::path(BODYSKEL_SHARED_DIR) / "datasets" / "real";

struct RealModel {
  std::string name;
  Mesh mesh;
  std::vector<uint8_t> part;
  RigInput rig;
};

// score.py's GT_KEY: hip -> pelvis, l_upper_leg -> left_hip, l_X -> left_X, r_X -> right_X.
std::optional<Joint> joint_of_role(const std::string& role) {
  if (role == "hip") return Joint::Pelvis;
  std::string name = role;
  if (name.starts_with("l_")) name = "left_" + name.substr(2);
  if (name.starts_with("r_")) name = "right_" + name.substr(2);
  if (name.ends_with("upper_leg")) name = name.substr(0, name.size() - 9) + "hip";
  return joint_from_name(name);
}

// Part of a vertex: the part owning its nearest bone (bones two parts share go to the torso).
uint8_t nearest_bone_part(const Vec3& p, const JointPositions& joints) {
  float best = std::numeric_limits<float>::infinity();
  uint8_t part = static_cast<uint8_t>(Part::Torso);
  for (int q = 0; q < kPartCount; ++q)
    for (const Bone& b : part_bones(static_cast<uint8_t>(q))) {
      const Vec3 a = joints[b.head], ab = joints[b.tail] - a;
      const float t = std::clamp((p - a).dot(ab) / std::max(ab.squaredNorm(), 1e-30f), 0.0f, 1.0f);
      const float d = (p - a - t * ab).norm();
      if (d < best - 1e-9f) {
        best = d;
        part = static_cast<uint8_t>(q);
      }
    }
  return part;
}

std::unique_ptr<RealModel> load(const fs::path& dir) {
  auto m = std::make_unique<RealModel>();
  m->name = dir.filename().string();
  m->mesh = load_mesh((dir / "mesh.obj").string());
  std::ifstream in(dir / "joints_gt.json");
  const nlohmann::json gt = nlohmann::json::parse(in);
  std::array<bool, kJointCount> have{};
  for (const auto& [role, source] : gt.at("semantic").items()) {
    const auto j = joint_of_role(role);
    if (!j) continue;
    const auto& p = gt.at("joints").at(source.get<std::string>());
    m->rig.joints[*j] = Vec3(p[0], p[1], p[2]);
    have[static_cast<int>(*j)] = true;
  }
  const SignedAxis up = *SignedAxis::parse(gt.at("up_axis").get<std::string>());
  const SignedAxis forward = *SignedAxis::parse(gt.at("frame").at("forward").get<std::string>());
  // Leaves some rigs lack: continue the parent bone by half its length (feet: forward).
  const float stature = bounds(m->mesh).extent().dot(up.vector().cwiseAbs());
  for (int j = 0; j < kJointCount; ++j) {
    if (have[j]) continue;
    const Joint joint = static_cast<Joint>(j);
    const Joint parent = *joint_parent(joint);
    const Vec3 base = m->rig.joints[parent];
    m->rig.joints[joint] = joint == Joint::LeftFoot || joint == Joint::RightFoot
                               ? Vec3(base + 0.06f * stature * forward.vector())
                               : Vec3(base + 0.5f * (base - m->rig.joints[*joint_parent(parent)]));
  }
  m->part.resize(m->mesh.vertex_count());
  for (uint32_t v = 0; v < m->mesh.vertex_count(); ++v) m->part[v] = nearest_bone_part(m->mesh.positions[v], m->rig.joints);
  m->rig.mesh = &m->mesh;
  m->rig.vertex_part = m->part;
  m->rig.up = up;
  m->rig.forward = forward.vector();
  const std::string units = gt.at("units");
  if (units == "metre") m->rig.unit_meters = 1.0, m->rig.unit_name = "meter";
  if (units == "decimetre") m->rig.unit_meters = 0.1, m->rig.unit_name = "decimeter";
  return m;
}

std::vector<fs::path> model_dirs() {
  std::vector<fs::path> dirs;
  if (fs::is_directory(kReal))
    for (const auto& e : fs::directory_iterator(kReal))
      if (fs::exists(e.path() / "mesh.obj")) dirs.push_back(e.path());
  std::sort(dirs.begin(), dirs.end());
  return dirs;
}

TEST(RealModels, RiggedOutputsPassTheConsumers) {
  const std::vector<fs::path> dirs = model_dirs();
  if (dirs.empty()) GTEST_SKIP() << "no real models under " << kReal;
  const std::string gltf_problem = testing::gltf_validator_problem(), assimp_problem = testing::assimp_problem();
  ASSERT_TRUE(gltf_problem.empty()) << gltf_problem;
  ASSERT_TRUE(assimp_problem.empty()) << assimp_problem;
  for (const fs::path& dir : dirs) {
    SCOPED_TRACE(dir.filename().string());
    const std::unique_ptr<RealModel> m = load(dir);
    const SkinWeights skin = compute_skin_weights(m->rig);
    const std::string out = testing::scratch_dir("real_" + m->name);
    std::set<int> weighted;
    for (uint32_t v = 0; v < m->mesh.vertex_count(); ++v) {
      float sum = 0;
      for (int k = 0; k < 4; ++k) {
        sum += skin.weight[v][k];
        if (skin.weight[v][k] > 0) {
          weighted.insert(skin.joint[v][k]);
          ASSERT_TRUE(part_allows_joint(m->part[v], static_cast<Joint>(skin.joint[v][k])));
        }
      }
      ASSERT_NEAR(sum, 1.0f, 1e-6f);
    }

    // glTF: the validator finds no errors; tinygltf reads back the joints.
    const std::string glb = out + "/model.glb";
    write_glb(glb, m->rig, skin, JointNaming::Mixamo);
    const testing::CommandResult v = testing::validate_gltf(glb);
    ASSERT_NE(v.exit_code, 2) << v.output;
    const nlohmann::json report = nlohmann::json::parse(v.output);
    EXPECT_EQ(report["issues"]["numErrors"], 0) << report["issues"].dump(1);
    tinygltf::Model model;
    tinygltf::TinyGLTF loader;
    std::string err, warn;
    ASSERT_TRUE(loader.LoadBinaryFromFile(&model, &err, &warn, glb)) << err;
    ASSERT_EQ(model.skins.size(), 1u);
    const float diag = bounds(m->mesh).diagonal();
    for (int j = 0; j < kJointCount; ++j) {
      // Walk up from the joint to "rig", summing translations (joints have no rotations).
      const tinygltf::Node& node = model.nodes[model.skins[0].joints[j]];
      EXPECT_EQ(node.name, exported_joint_name(static_cast<Joint>(j), JointNaming::Mixamo));
      Eigen::Vector3d p = Eigen::Vector3d::Zero();
      for (int n = model.skins[0].joints[j]; model.nodes[n].name != "rig";) {
        const auto& t = model.nodes[n].translation;
        p += Eigen::Vector3d(t[0], t[1], t[2]);
        int parent = -1;
        for (size_t k = 0; k < model.nodes.size(); ++k)
          for (int c : model.nodes[k].children)
            if (c == n) parent = static_cast<int>(k);
        ASSERT_GE(parent, 0);
        n = parent;
      }
      EXPECT_LT((p - m->rig.joints.position[j].cast<double>()).norm(), 1e-6 * diag);
    }

    // Collada: assimp imports it with a bone for every weighted joint.
    const std::string dae = out + "/model.dae";
    write_collada_rig(dae, m->rig, skin, JointNaming::Bodyskel);
    const testing::CommandResult info = testing::run_command("assimp info " + testing::quoted(dae));
    ASSERT_EQ(info.exit_code, 0) << info.output;
    for (int j = 0; j < kJointCount; ++j)
      EXPECT_NE(info.output.find("╴" + collada_joint_sid(static_cast<Joint>(j), JointNaming::Bodyskel)), std::string::npos);
    std::smatch match;
    ASSERT_TRUE(std::regex_search(info.output, match, std::regex(R"(\[\d+ / (\d+) / \d+ \| triangle\])")));
    EXPECT_EQ(std::stoul(match[1]), weighted.size());

    const std::string svg = out + "/preview.svg";
    write_preview_svg(svg, m->rig);
    EXPECT_LT(fs::file_size(svg), 60000u);
  }
}

}  // namespace
}  // namespace bodyskel
