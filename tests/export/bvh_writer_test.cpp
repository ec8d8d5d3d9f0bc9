#include "export/bvh_writer.h"

#include "capsule_body.h"
#include "core/error.h"
#include "external_tools.h"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <vector>

namespace bodyskel {
namespace {

// A minimal BVH reader: joint names with their world rest positions (End Sites named
// "<parent>/end"), the channel count and the motion block.
struct Bvh {
  std::vector<std::pair<std::string, Vec3>> joints;
  int channels = 0;
  int frames = 0;
  std::vector<float> frame;
};

Bvh parse_bvh(const std::string& path) {
  std::ifstream in(path);
  Bvh bvh;
  std::vector<Vec3> stack;
  std::vector<std::string> names;
  std::string tok, pending;
  while (in >> tok) {
    if (tok == "ROOT" || tok == "JOINT") {
      in >> pending;
    } else if (tok == "End") {
      in >> tok;  // Site
      pending = names.back() + "/end";
    } else if (tok == "{") {
      names.push_back(pending);
    } else if (tok == "OFFSET") {
      Vec3 o;
      in >> o.x() >> o.y() >> o.z();
      const Vec3 world = (stack.empty() ? Vec3::Zero() : stack.back()) + o;
      stack.push_back(world);
      bvh.joints.push_back({names.back(), world});
    } else if (tok == "CHANNELS") {
      int n;
      in >> n;
      bvh.channels += n;
      for (int i = 0; i < n; ++i) in >> tok;
    } else if (tok == "}") {
      stack.pop_back();
      names.pop_back();
    } else if (tok == "Frames:") {
      in >> bvh.frames;
    } else if (tok == "Time:") {
      in >> tok;
      float v;
      while (in >> v) bvh.frame.push_back(v);
    }
  }
  return bvh;
}

TEST(BvhWriter, RestSkeletonReadsBack) {
  const testing::CapsuleBody body = testing::z_up_decimetres(testing::make_capsule_body({.cell = 0.04f}));
  const std::string path = testing::scratch_dir("bvh") + "/rest.bvh";
  for (JointNaming naming : {JointNaming::Bodyskel, JointNaming::Mixamo, JointNaming::Smpl}) {
    write_bvh(path, testing::rig_input(body), naming);
    const Bvh bvh = parse_bvh(path);
    // 16 joints with children (3 rotations each, 3 more positions at the root), 5 End Sites.
    ASSERT_EQ(bvh.joints.size(), static_cast<size_t>(kJointCount));
    EXPECT_EQ(bvh.channels, 6 + 15 * 3);
    EXPECT_EQ(bvh.frames, 1);
    ASSERT_EQ(bvh.frame.size(), static_cast<size_t>(bvh.channels));
    // The root sits at the origin in the hierarchy; the frame moves it to the pelvis.
    const Vec3 root_position(bvh.frame[0], bvh.frame[1], bvh.frame[2]);
    EXPECT_LT((root_position - body.joints[Joint::Pelvis]).norm(), 1e-5f);
    for (size_t c = 3; c < bvh.frame.size(); ++c) EXPECT_EQ(bvh.frame[c], 0.0f);
    for (const auto& [name, p] : bvh.joints) {
      const Vec3 world = p + root_position;
      const bool end = name.size() > 4 && name.ends_with("/end");
      Joint joint = Joint::Pelvis;
      bool matched = false;
      for (int j = 0; j < kJointCount && !matched; ++j) {
        const Joint cand = static_cast<Joint>(j);
        const std::string want(exported_joint_name(cand, naming));
        if (!end && want == name) matched = true, joint = cand;
        if (end) {  // the End Site is the only child of its parent joint
          const auto parent = joint_parent(cand);
          if (parent && child_joints(cand).empty() && std::string(exported_joint_name(*parent, naming)) + "/end" == name)
            matched = true, joint = cand;
        }
      }
      ASSERT_TRUE(matched) << name;
      EXPECT_LT((world - body.joints[joint]).norm(), 1e-4f) << name;
    }
  }
}

TEST(BvhWriter, UnwritablePathThrows) {
  const testing::CapsuleBody body = testing::make_capsule_body({.cell = 0.05f});
  EXPECT_THROW(write_bvh("/nonexistent-dir/rest.bvh", testing::rig_input(body)), OutputError);
}

}  // namespace
}  // namespace bodyskel
