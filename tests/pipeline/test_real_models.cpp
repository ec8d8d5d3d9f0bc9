// The acceptance figures of the joints issue on the seven shared real models, scored by
// ../shared/tools/score.py, plus the segmentation checks that need no ground truth labels.
#include "fixtures.h"

#include "algo/inside_test.h"
#include "algo/mesh_bvh.h"
#include "pipeline/extract.h"
#include "pipeline/outputs.h"
#include "support/cut_soles.h"
#include "support/mesh_pieces.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>

namespace bodyskel {
namespace {

namespace fs = std::filesystem;

// This process uses the TBB engine only: it runs the scorer through popen, and a process
// that forks after touching OpenCL hangs in the child under PoCL.
nlohmann::json score_set(const std::string& pred_root) {
  const std::string cmd = "python3 " + std::string(BODYSKEL_SHARED_DIR) + "/tools/score.py --set " + test::real_dir() +
                          " " + pred_root + " --json";
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr) << cmd;
  std::string text;
  char buf[4096];
  while (pipe && fgets(buf, sizeof buf, pipe)) text += buf;
  const int status = pipe ? pclose(pipe) : -1;
  EXPECT_EQ(status, 0) << cmd << "\n" << text;
  return nlohmann::json::parse(text);
}

class RealModels : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = new fs::path(fs::temp_directory_path() / ("bodyskel_real_" + std::to_string(::getpid())));
    fs::create_directories(*root_);
    for (const std::string& name : test::real_models()) {
      Mesh mesh = test::load_real(name);
      ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
      OutputOptions out;
      out.glb = out.dae = out.bvh = out.svg = false;  // the export tests cover those
      write_outputs((*root_ / name).string(), mesh, r, out);
      results_->emplace(name, std::move(r));
      meshes_->emplace(name, std::move(mesh));
    }
  }
  static void TearDownTestSuite() {
    fs::remove_all(*root_);
    delete root_;
  }
  static fs::path* root_;
  static std::map<std::string, ExtractResult>* results_;
  static std::map<std::string, Mesh>* meshes_;
};
fs::path* RealModels::root_ = nullptr;
std::map<std::string, ExtractResult>* RealModels::results_ = new std::map<std::string, ExtractResult>();
std::map<std::string, Mesh>* RealModels::meshes_ = new std::map<std::string, Mesh>();

TEST_F(RealModels, AccuracyMeetsTheTargets) {
  const nlohmann::json scored = score_set(root_->string());
  const auto& summary = scored["summary"];
  EXPECT_EQ(summary["models"], 7);
  EXPECT_EQ(summary["scored"], 7) << summary.dump();
  EXPECT_TRUE(summary["failed"].empty()) << summary.dump();
  EXPECT_TRUE(summary["incomplete"].empty()) << summary.dump();
  EXPECT_LE(summary["mean_core"].get<double>(), 2.5) << summary.dump();
  for (const auto& row : scored["rows"]) {
    EXPECT_LE(row["mean_core"].get<double>(), 4.5) << row["model"];
    // No left/right swaps: the swap-free figure equals the strict one.
    EXPECT_NEAR(row["mean_core_swapfree"].get<double>(), row["mean_core"].get<double>(), 1e-9) << row["model"];
    EXPECT_TRUE(row["core_missing"].empty()) << row["model"];
  }
}

TEST_F(RealModels, DressToTheFloorWithoutSolesStandsUpright) {
  // mh_female_skirt with every triangle below 5 % of its height gone: no feet or legs show
  // at either end, the OBJ declares no up, and the dress puts more of the surface below
  // mid-height than above, so the surface's balance read it upside down (39.7 % mean core
  // error). The slices read its legs (inside the dress) only the right way up, and that
  // reading is kept: measured 2026-12-24, 1.50 %.
  const ExtractResult& intact = results_->at("mh_female_skirt");
  const Mesh mesh = test::cut_soles(meshes_->at("mh_female_skirt"), intact.frame.up.vector(), 0.05f);
  const ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
  EXPECT_EQ(r.frame.up, intact.frame.up);
  EXPECT_EQ(r.frame.up_source, "legs");
  EXPECT_EQ(r.segmentation.crotch_source, "inner shell");
  // Every joint where it was intact but the feet, which lost their toes.
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    if (joint == Joint::LeftFoot || joint == Joint::RightFoot) continue;
    EXPECT_LT((r.joints.position[j] - intact.joints.position[j]).norm(), 0.05f * intact.frame.stature)
        << joint_name(joint);
  }
}

TEST_F(RealModels, DressToTheFloorWithoutSolesOnAFloorStandsOnIt) {
  // The same on a floor 1 % of its height below the cut (a separate sheet three statures
  // across): the up sign, a guess from the surface's balance, is the floor's side the body
  // stands on.
  const ExtractResult& intact = results_->at("mh_female_skirt");
  const Vec3 up = intact.frame.up.vector();
  Mesh mesh = test::cut_soles(meshes_->at("mh_female_skirt"), up, 0.05f);
  float lowest = std::numeric_limits<float>::infinity();
  for (const Vec3& p : mesh.positions) lowest = std::min(lowest, p.dot(up));
  const float H = intact.frame.stature;
  const Vec3 a = intact.frame.forward, b = up.cross(a);
  const Vec3 corner = (lowest - 0.01f * H) * up - 1.5f * H * (a + b);
  test::add_grid(mesh, 60, [&](float u, float v) { return Vec3(corner + 3 * H * (u * a + v * b)); });
  const ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
  EXPECT_EQ(r.frame.up, intact.frame.up);
  EXPECT_EQ(r.frame.up_source, "floor");
  EXPECT_EQ(r.segmentation.crotch_source, "inner shell");
}

// A box added to `mesh` as a piece of its own, spanning [lo, hi] in the frame of the
// intact result (x forward, y the body's left, z up) about `origin`.
void add_frame_box(Mesh& mesh, const ExtractResult& intact, const Vec3& origin, const Vec3& lo, const Vec3& hi) {
  const Vec3 up = intact.frame.up.vector(), forward = intact.frame.forward, left = up.cross(forward);
  const uint32_t first = mesh.vertex_count();
  test::add_box(mesh, lo, hi);
  for (uint32_t v = first; v < mesh.vertex_count(); ++v) {
    const Vec3 q = mesh.positions[v];
    mesh.positions[v] = origin + q.x() * forward + q.y() * left + q.z() * up;
  }
}

// The mean distance of the joints of `r` from those of `intact`, over the stature.
float mean_joint_move(const ExtractResult& r, const ExtractResult& intact) {
  float sum = 0;
  for (int j = 0; j < kJointCount; ++j) sum += (r.joints.position[j] - intact.joints.position[j]).norm();
  return sum / kJointCount / intact.frame.stature;
}

using test::warned;

// Where the model's soles are, below its vertices' mean, and how far its surface reaches
// to its left.
struct Footing {
  Vec3 base;
  float left_reach;
};
Footing footing(const Mesh& mesh, const ExtractResult& intact) {
  const Vec3 up = intact.frame.up.vector(), left = up.cross(intact.frame.forward);
  float lowest = std::numeric_limits<float>::infinity(), reach = -lowest;
  Vec3 centre = Vec3::Zero();
  for (const Vec3& p : mesh.positions) lowest = std::min(lowest, p.dot(up)), centre += p;
  centre /= static_cast<float>(mesh.vertex_count());
  const Vec3 base = centre + (lowest - centre.dot(up)) * up;
  for (const Vec3& p : mesh.positions) reach = std::max(reach, (p - base).dot(left));
  return {base, reach};
}

TEST_F(RealModels, OnAPedestalOrATurntableTheJointsStay) {
  // The models standing on a box, a piece of its own whose top touches the soles: a
  // pedestal 0.4 of the stature across and 0.06 deep, a turntable 0.6 across and 0.02
  // thick. Before 2026-12-25 the pedestal's top held under the least share of the area
  // for a ground plane (15 %) on mh_female_skirt and q_adventurer, and the turntable's
  // top was never tried on CesiumMan and q_adventurer: the box stayed as part of the
  // body, and they stood upside down or faced backwards, or had their hips from
  // proportions (3-42 % mean core error). Now the box goes (the ground plane and the piece
  // beneath it) and every joint stays where it was without it (0.04-0.14 % of the stature
  // on average).
  struct Box {
    float across, deep;
  };
  for (const std::string name : {"mh_female_skirt", "q_adventurer", "cesiumman"})
    for (const Box box : {Box{0.4f, 0.06f}, Box{0.6f, 0.02f}}) {
      SCOPED_TRACE(name + " on a box " + std::to_string(box.across) + " across");
      const ExtractResult& intact = results_->at(name);
      Mesh mesh = meshes_->at(name);
      const float H = intact.frame.stature, half = 0.5f * box.across * H;
      add_frame_box(mesh, intact, footing(mesh, intact).base, Vec3(-half, -half, -box.deep * H), Vec3(half, half, 0));
      const ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
      EXPECT_EQ(r.frame.up, intact.frame.up);
      EXPECT_TRUE(warned(r, "platform under the feet"));
      EXPECT_LT(mean_joint_move(r, intact), 0.01f);
    }
}

TEST_F(RealModels, AStaffBesideTheBodyIsNoSecondBody) {
  // A pole 0.02 of the stature thick and 0.9 tall standing 0.08 to the left of each
  // model, a piece of its own: longer than a second body's least size (0.6 of the body's
  // box diagonal), so every file was refused as two bodies (2026-12-25). It is a rod now
  // (SpeckOptions::rod_ratio), dropped, and the joints stay.
  for (const std::string& name : test::real_models()) {
    SCOPED_TRACE(name);
    const ExtractResult& intact = results_->at(name);
    Mesh mesh = meshes_->at(name);
    const float H = intact.frame.stature;
    const Footing at = footing(mesh, intact);
    const float y = at.left_reach + 0.08f * H;
    add_frame_box(mesh, intact, at.base, Vec3(-0.01f * H, y, 0), Vec3(0.01f * H, y + 0.02f * H, 0.9f * H));
    const ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
    EXPECT_TRUE(warned(r, "slender piece"));
    EXPECT_LT(mean_joint_move(r, intact), 0.005f);
  }
}

TEST_F(RealModels, AHoleAtTheCrotchKeepsTheHips) {
  // A hole cut round the lowest surface point under the pelvis (faces with a corner within
  // 2.5 or 4 % of the stature of it), as a scanner leaves between the thighs. Measured
  // 2026-12-25 on these five (the models of 27k-28k faces and q_adventurer's 6.8k): the
  // hips and the pelvis moved 2.1 % of the stature from where they were without the hole
  // on average, the most 4.6 %, with the crotch at the middle of the torn planes; 1.2 %,
  // the most 3.6 %, now. (With the join where the planes are torn from the join up only,
  // q_adventurer's hips went 6 % of the diagonal low.) On the coarser two, ninja's 904
  // faces and CesiumMan's 4.7k, the faces such a hole takes span most of the crotch, and
  // either rule puts their hips 10-12 % of the stature off: not solved.
  double sum = 0;
  int count = 0;
  for (const std::string name : {"mh_child", "mh_female", "mh_female_skirt", "mh_male", "q_adventurer"})
    for (const float radius : {0.025f, 0.04f}) {
      SCOPED_TRACE(name + " hole " + std::to_string(radius));
      const ExtractResult& intact = results_->at(name);
      const Mesh& whole = meshes_->at(name);
      const Vec3 up = intact.frame.up.vector(), pelvis = intact.joints[Joint::Pelvis];
      const float H = intact.frame.stature, hip = intact.joints[Joint::LeftHip].dot(up);
      std::optional<Vec3> crotch;
      for (const Vec3& p : whole.positions) {
        const Vec3 d = p - pelvis;
        const float height = p.dot(up);
        if ((d - d.dot(up) * up).norm() < 0.03f * H && height > hip - 0.1f * H && height < pelvis.dot(up) &&
            (!crotch || height < crotch->dot(up)))
          crotch = p;
      }
      ASSERT_TRUE(crotch.has_value());
      Mesh mesh = whole;
      std::erase_if(mesh.triangles, [&](const Tri& t) {
        return std::any_of(t.begin(), t.end(),
                           [&](uint32_t v) { return (whole.positions[v] - *crotch).norm() < radius * H; });
      });
      const ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
      for (Joint j : {Joint::LeftHip, Joint::RightHip, Joint::Pelvis}) {
        const float moved = (r.joints[j] - intact.joints[j]).norm() / H;
        EXPECT_LT(moved, 0.05f) << joint_name(j);
        sum += moved, ++count;
      }
    }
  RecordProperty("mean_move", std::to_string(sum / count));
  EXPECT_LT(sum / count, 0.015);
}

TEST_F(RealModels, WristsAtTheNeckPastThePalm) {
  // The wrist is the narrowest isoline relative to the widest between it and the finger
  // tips. The plain narrowest put CesiumMan's at its palm, where the isolines still grow
  // from the finger tips (6.0 / 6.4 % of stature off, its elbows 5.0 / 4.6 % with them).
  // Measured 2026-12-13: every wrist of the seven within 2.5 %.
  const nlohmann::json scored = score_set(root_->string());
  for (const auto& row : scored["rows"])
    for (const char* wrist : {"left_wrist", "right_wrist"})
      EXPECT_LE(row["per_joint"][wrist].get<double>(), 3.0) << row["model"] << " " << wrist;
}

TEST_F(RealModels, EveryPartHoldsItsEndPointAndLeftIsAnatomicalLeft) {
  for (const auto& [name, r] : *results_) {
    const Segmentation& s = r.segmentation;
    const Mesh& mesh = meshes_->at(name);
    auto part_of = [&](uint32_t v) { return static_cast<Part>(s.vertex_part[v]); };
    EXPECT_EQ(part_of(s.head_top), Part::Torso) << name;
    EXPECT_EQ(part_of(s.hand_tip[0]), Part::LeftArm) << name;
    EXPECT_EQ(part_of(s.hand_tip[1]), Part::RightArm) << name;
    EXPECT_EQ(part_of(s.foot_tip[0]), Part::LeftLeg) << name;
    EXPECT_EQ(part_of(s.foot_tip[1]), Part::RightLeg) << name;
    // The ground truth's frame says where the anatomical left is.
    const nlohmann::json gt = nlohmann::json::parse(std::ifstream(test::real_dir() + "/" + name + "/joints_gt.json"));
    const Vec3 left_axis = SignedAxis::parse(gt["frame"]["anatomical_left"].get<std::string>())->vector();
    EXPECT_GT(left_axis.dot(mesh.positions[s.hand_tip[0]] - mesh.positions[s.hand_tip[1]]), 0) << name;
    EXPECT_GT(left_axis.dot(mesh.positions[s.foot_tip[0]] - mesh.positions[s.foot_tip[1]]), 0) << name;
    EXPECT_GT(r.frame.left.dot(left_axis), 0.99f) << name;
  }
}

TEST_F(RealModels, ArmsHoldNoLegVertices) {
  for (const auto& [name, r] : *results_) {
    const Segmentation& s = r.segmentation;
    const Mesh& mesh = meshes_->at(name);
    // On these models the hands hang no lower than 40 % of stature, so an arm vertex
    // below 30 % would be a leg vertex taken by an arm.
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      const Part p = static_cast<Part>(s.vertex_part[v]);
      if (p != Part::LeftArm && p != Part::RightArm) continue;
      const float h = r.frame.to_canonical(mesh.positions[v]).z() / r.frame.stature;
      ASSERT_GT(h, 0.3f) << name << " vertex " << v;
    }
  }
}

TEST_F(RealModels, BonesStayInsideTheBody) {
  // Every bone inside on all seven, the open multi-shell q_adventurer included since a
  // line leaving through two different pieces counts as leaving the body (it kept one
  // outside with the TBB engine before, 2026-12-12). A bone left outside must be reported.
  for (const auto& [name, r] : *results_) {
    // In the canonical frame, like the pipeline: on open meshes the ray votes depend on
    // the frame.
    const Mesh mesh = canonical_copy(meshes_->at(name), r.frame);
    const TriangleBvh bvh(mesh);
    const InsideTest inside(mesh, bvh);
    int outside = 0;
    for (int j = 0; j < kJointCount; ++j)
      if (auto p = joint_parent(static_cast<Joint>(j))) {
        const Vec3 a = r.canonical_joints[*p], b = r.canonical_joints[static_cast<Joint>(j)], d = b - a;
        outside += inside.outside_fraction(a + 0.03f * d, b - 0.03f * d, 12) > 0;
      }
    EXPECT_EQ(outside, r.bones_outside) << name;
    EXPECT_EQ(outside, 0) << name;
    if (outside > 0) {
      EXPECT_TRUE(warned(r, "leave the body")) << name;
    }
  }
}

TEST_F(RealModels, SkirtIsReported) {
  const ExtractResult& r = results_->at("mh_female_skirt");
  EXPECT_EQ(r.segmentation.crotch_source, "inner shell");
  EXPECT_FALSE(r.warnings.empty());
  EXPECT_EQ(results_->at("mh_female").segmentation.crotch_source, "slices");
}

TEST_F(RealModels, JointsJsonHasTheContractKeys) {
  const nlohmann::json j = nlohmann::json::parse(std::ifstream(*root_ / "mh_male" / "joints.json"));
  for (const char* key : {"joints", "parents", "units", "up_axis", "frame", "warnings", "timings"})
    EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["joints"].size(), 21u);
  EXPECT_EQ(j["parents"].size(), 20u);
  EXPECT_EQ(j["parents"]["left_elbow"], "left_shoulder");
  EXPECT_EQ(j["up_axis"], "+y");
  EXPECT_TRUE(fs::exists(*root_ / "mh_male" / "curve_skeleton.obj"));
}

}  // namespace
}  // namespace bodyskel
