// The BVH and the inside test on real models: q_adventurer (39 overlapping pieces with
// open boundaries) and mh_male (one closed body). Their ground-truth joints lie inside
// the body; the counts asserted are the ones measured (see the printed summaries).
#include "algo/inside_test.h"
#include "io/mesh_io.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>

namespace bodyskel {
namespace {

struct RealModel {
  Mesh mesh;
  std::map<std::string, Vec3> semantic;  // role -> ground-truth joint position
};

std::optional<RealModel> load_model(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(BODYSKEL_SHARED_DIR) / "datasets/real" / name;
  if (!std::filesystem::exists(dir / "mesh.obj")) return std::nullopt;
  RealModel m{load_mesh((dir / "mesh.obj").string()), {}};
  std::ifstream in(dir / "joints_gt.json");
  const nlohmann::json gt = nlohmann::json::parse(in);
  for (const auto& [role, joint] : gt.at("semantic").items()) {
    const auto& p = gt.at("joints").at(joint.get<std::string>());
    m.semantic[role] = Vec3(p[0].get<float>(), p[1].get<float>(), p[2].get<float>());
  }
  return m;
}

// Roles whose joints test outside (printed with the count inside).
std::vector<std::string> outside_roles(const RealModel& m, const InsideTest& test) {
  std::vector<std::string> out;
  for (const auto& [role, p] : m.semantic)
    if (!test.inside(p)) out.push_back(role);
  std::cout << m.semantic.size() - out.size() << " of " << m.semantic.size()
            << " semantic joints inside; outside:";
  for (const auto& r : out) std::cout << " " << r;
  std::cout << "\n";
  return out;
}

// Spine and limb bones between semantic joints, by role.
const std::pair<const char*, const char*> kBones[] = {
    {"hip", "chest"},          {"chest", "neck"},         {"neck", "head"},
    {"l_shoulder", "l_elbow"}, {"l_elbow", "l_wrist"},    {"r_shoulder", "r_elbow"},
    {"r_elbow", "r_wrist"},    {"l_upper_leg", "l_knee"}, {"l_knee", "l_ankle"},
    {"r_upper_leg", "r_knee"}, {"r_knee", "r_ankle"}};

// The largest outside fraction of 32 samples over those bones (each printed if > 0).
float worst_bone(const RealModel& m, const InsideTest& test) {
  float worst = 0;
  for (const auto& [a, b] : kBones) {
    const float f = test.outside_fraction(m.semantic.at(a), m.semantic.at(b), 32);
    if (f > 0) std::cout << "bone " << a << "-" << b << ": " << f << " of its samples outside\n";
    worst = std::max(worst, f);
  }
  return worst;
}

// The fast test against the brute-force reference on random points around the model.
void expect_matches_reference(const Mesh& mesh, const InsideTest& test, int n) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<float> u(0, 1);
  const Aabb box = bounds(mesh);
  int inside = 0;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = box.lo + Vec3(u(rng), u(rng), u(rng)).cwiseProduct(box.extent());
    const bool in = test.inside(p);
    ASSERT_EQ(in, reference_inside(mesh, {}, p)) << p.transpose();
    inside += in;
  }
  EXPECT_GT(inside, 0);
}

TEST(InsideTestReal, QAdventurerJointsInsideTheUnionOfPieces) {
  const auto m = load_model("q_adventurer");
  if (!m) GTEST_SKIP() << "no q_adventurer under " << BODYSKEL_SHARED_DIR;
  const TriangleBvh bvh(m->mesh);
  const InsideTest test(m->mesh, bvh);
  EXPECT_EQ(test.component_count(), 39u);
  ASSERT_EQ(m->semantic.size(), 18u);
  EXPECT_TRUE(outside_roles(*m, test).empty());
  // Measured: hip-chest has 3 of 32 samples in a gap at the waist that no piece closes,
  // each shin 1 of 32 between trousers and boots; every other bone stays inside.
  EXPECT_LE(worst_bone(*m, test), 0.1f);
  for (const auto& [role, p] : m->semantic) EXPECT_TRUE(reference_inside(m->mesh, {}, p)) << role;
  expect_matches_reference(m->mesh, test, 300);
}

TEST(InsideTestReal, MhMaleJointsInsideButTheHeadTop) {
  const auto m = load_model("mh_male");
  if (!m) GTEST_SKIP() << "no mh_male under " << BODYSKEL_SHARED_DIR;
  const TriangleBvh bvh(m->mesh);
  const InsideTest test(m->mesh, bvh);
  // head_top is the tail of the head bone, 0.07 dm above the scalp.
  EXPECT_EQ(outside_roles(*m, test), std::vector<std::string>{"head_top"});
  EXPECT_GT(bvh.nearest(m->semantic.at("head_top")).distance, 0.05f);
  EXPECT_EQ(worst_bone(*m, test), 0.0f);
  expect_matches_reference(m->mesh, test, 200);
}

// Bones of the real rig against the surface: segment queries match the brute force.
TEST(TriangleBvhReal, SegmentQueriesMatchReferenceOnQAdventurer) {
  const auto m = load_model("q_adventurer");
  if (!m) GTEST_SKIP() << "no q_adventurer under " << BODYSKEL_SHARED_DIR;
  const TriangleBvh bvh(m->mesh);
  std::vector<TriangleBvh::Hit> hits, ref;
  int crossing = 0;
  for (const auto& [ra, pa] : m->semantic)
    for (const auto& [rb, pb] : m->semantic) {
      bvh.all_hits(pa, pb, hits);
      reference_all_hits(m->mesh, pa, pb, ref);
      ASSERT_EQ(hits.size(), ref.size()) << ra << "-" << rb;
      for (size_t k = 0; k < hits.size(); ++k) EXPECT_EQ(hits[k].triangle, ref[k].triangle);
      EXPECT_EQ(bvh.segment_crosses_surface(pa, pb), !ref.empty());
      crossing += !ref.empty();
    }
  EXPECT_GT(crossing, 100);  // most joint pairs (e.g. hand to hand) leave the body
}

}  // namespace
}  // namespace bodyskel
