#include "export/preview_svg.h"

#include "capsule_body.h"
#include "core/error.h"
#include "external_tools.h"

#include <gtest/gtest.h>
#include <pugixml.hpp>

#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

namespace bodyskel {
namespace {

struct Box2 {
  float x0 = std::numeric_limits<float>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
  void add(float x, float y) {
    x0 = std::min(x0, x);
    y0 = std::min(y0, y);
    x1 = std::max(x1, x);
    y1 = std::max(y1, y);
  }
};

// Points of an outline path written as "Mx,y x,y ...Z".
Box2 path_box(const char* d, size_t* points = nullptr) {
  Box2 box;
  std::string s(d);
  for (char& c : s)
    if (c == 'M' || c == 'Z' || c == ',') c = ' ';
  std::istringstream in(s);
  float x, y;
  size_t n = 0;
  while (in >> x >> y) {
    box.add(x, y);
    ++n;
  }
  if (points) *points = n;
  return box;
}

struct Preview {
  pugi::xml_document doc;
  size_t bytes = 0;
};

void render(const testing::CapsuleBody& body, Preview& out, const std::string& name) {
  RigInput rig = testing::rig_input(body);
  rig.curve_skeleton = {{body.joints[Joint::Pelvis], body.joints[Joint::Chest], body.joints[Joint::Neck]},
                        {body.joints[Joint::LeftHip], body.joints[Joint::LeftKnee], body.joints[Joint::LeftAnkle]}};
  const std::string path = testing::scratch_dir("svg_" + name) + "/preview.svg";
  write_preview_svg(path, rig);
  out.bytes = std::filesystem::file_size(path);
  ASSERT_TRUE(out.doc.load_file(path.c_str())) << path;
}

pugi::xml_node part_path(const pugi::xml_node& view, Part p) {
  for (pugi::xml_node path : view.children("path"))
    if (std::string(path.child_value("title")) == part_name(p)) return path;
  return {};
}

TEST(PreviewSvg, TwoViewsWithPartsBonesAndNamedJoints) {
  const testing::CapsuleBody body = testing::make_capsule_body({.cell = 0.02f});
  Preview svg;
  render(body, svg, "views");
  const pugi::xml_node root = svg.doc.child("svg");
  ASSERT_TRUE(root);
  for (const char* id : {"front", "side"}) {
    const pugi::xml_node view = root.find_child_by_attribute("g", "id", id);
    ASSERT_TRUE(view) << id;
    std::set<std::string> names;
    for (pugi::xpath_node c : view.select_nodes(".//circle")) names.insert(c.node().child_value("title"));
    EXPECT_EQ(names.size(), static_cast<size_t>(kJointCount));
    for (int j = 0; j < kJointCount; ++j) EXPECT_TRUE(names.count(std::string(joint_name(static_cast<Joint>(j)))));
    EXPECT_EQ(view.select_nodes(".//line").size(), 20u);
    EXPECT_EQ(view.select_nodes(".//polyline").size(), 2u);
  }
  // Front view: looking at the face, the character's left arm is on the right.
  const pugi::xml_node front = root.find_child_by_attribute("g", "id", "front");
  for (int p = 0; p < kPartCount; ++p) ASSERT_TRUE(part_path(front, static_cast<Part>(p))) << p;
  const Box2 left = path_box(part_path(front, Part::LeftArm).attribute("d").value());
  const Box2 right = path_box(part_path(front, Part::RightArm).attribute("d").value());
  const Box2 torso = path_box(part_path(front, Part::Torso).attribute("d").value());
  EXPECT_GT(left.x0, torso.x0);
  EXPECT_GT(left.x0, right.x1);
  // The body spans the raster height: head at the top, feet at the bottom (y down).
  const Box2 leg = path_box(part_path(front, Part::LeftLeg).attribute("d").value());
  EXPECT_LT(torso.y0, 12.0f);
  EXPECT_GT(leg.y1, 320.0f);
  // Side view (from the character's right): the right arm is in front of the left one,
  // and the feet point to the right (the face is +x on screen).
  const pugi::xml_node side = root.find_child_by_attribute("g", "id", "side");
  EXPECT_TRUE(part_path(side, Part::RightArm));
  EXPECT_FALSE(part_path(side, Part::LeftArm));
  const Box2 side_torso = path_box(part_path(side, Part::Torso).attribute("d").value());
  const Box2 side_leg = path_box(part_path(side, Part::RightLeg).attribute("d").value());
  EXPECT_GT(side_leg.x1, side_torso.x1);
}

TEST(PreviewSvg, StaysSmallForADenseMesh) {
  const testing::CapsuleBody coarse = testing::make_capsule_body({.cell = 0.03f});
  const testing::CapsuleBody dense = testing::make_capsule_body({.cell = 0.006f});
  ASSERT_GT(dense.mesh.triangle_count(), 400000u);
  Preview a, b;
  render(coarse, a, "coarse");
  render(dense, b, "dense");
  size_t points = 0;
  for (pugi::xpath_node p : b.doc.select_nodes("//path")) {
    size_t n = 0;
    path_box(p.node().attribute("d").value(), &n);
    points += n;
  }
  EXPECT_LT(points, 3000u);
  EXPECT_LT(b.bytes, 60000u);
  // Outline size depends on the raster, not on the triangle count.
  EXPECT_LT(b.bytes, 2 * a.bytes);
}

TEST(PreviewSvg, RejectsBadOptionsAndPaths) {
  const testing::CapsuleBody body = testing::make_capsule_body({.cell = 0.05f});
  const RigInput rig = testing::rig_input(body);
  EXPECT_THROW(write_preview_svg("/nonexistent-dir/p.svg", rig), OutputError);
  const std::string path = testing::scratch_dir("svg_bad") + "/p.svg";
  EXPECT_THROW(write_preview_svg(path, rig, {.raster_height = 2}), OutputError);
  EXPECT_FALSE(std::filesystem::exists(path));
}

}  // namespace
}  // namespace bodyskel
