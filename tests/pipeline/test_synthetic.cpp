// Synthetic bodies from datasets_gen with exact ground truth: joint accuracy over mixed
// sets (poses, proportions, frames, units; clean and with scan artefacts) scored by
// ../shared/tools/score.py, and the part labels against the generator's.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <optional>
#include <random>
#include <span>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "algo/inside_test.h"
#include "algo/mesh_bvh.h"
#include "core/error.h"
#include "datasets_gen/synthetic_body.h"
#include "fixtures.h"
#include "io/mesh_cleanup.h"
#include "pipeline/extract.h"
#include "pipeline/outputs.h"
#include "support/cut_soles.h"
#include "support/mesh_pieces.h"
#include "support/rotations.h"

namespace bodyskel {
namespace {

namespace fs = std::filesystem;

// Generates the archive, extracts every body and scores the set with score.py; returns
// its summary. TBB engine only in this file: the scorer runs through popen (no fork after
// OpenCL).
nlohmann::json score_archive(ArchiveOptions archive) {
  const fs::path root = fs::temp_directory_path() / ("bodyskel_synth_" + std::to_string(::getpid()));
  archive.out_dir = (root / "gt").string();
  write_archive(archive);
  int failed = 0;
  for (const auto& dir : fs::directory_iterator(archive.out_dir)) {
    if (!dir.is_directory()) continue;
    try {
      const Mesh mesh = load_mesh((dir.path() / "mesh.obj").string());
      const ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
      OutputOptions out;
      out.glb = out.dae = out.bvh = out.svg = false;
      write_outputs((root / "pred" / dir.path().filename()).string(), mesh, r, out);
    } catch (const Error& e) {
      ++failed;
      ADD_FAILURE() << dir.path().filename() << ": " << e.what();
    }
  }
  EXPECT_EQ(failed, 0);
  const std::string cmd = "python3 " + std::string(BODYSKEL_SHARED_DIR) + "/tools/score.py --set " + archive.out_dir +
                          " " + (root / "pred").string() + " --json";
  FILE* pipe = popen(cmd.c_str(), "r");
  EXPECT_NE(pipe, nullptr);
  std::string text;
  char buf[4096];
  while (pipe && fgets(buf, sizeof buf, pipe)) text += buf;
  EXPECT_EQ(pipe ? pclose(pipe) : -1, 0) << text;
  fs::remove_all(root);
  return nlohmann::json::parse(text, nullptr, false)["summary"];
}

// 30 bodies: mixed poses and proportions, y or z up, any yaw, m / cm / mm, offset.
ArchiveOptions mixed_set() {
  ArchiveOptions archive;
  archive.count = 30;
  archive.seed = 7;
  archive.random_frame = true;
  archive.gen.target_triangles = 20000;
  archive.format = "obj";
  return archive;
}

// Every artefact on every body: `count` bodies of 30k triangles, any frame.
ArchiveOptions every_artefact_archive(uint64_t seed, uint32_t count) {
  ArchiveOptions archive;
  archive.count = count;
  archive.seed = seed;
  archive.random_frame = true;
  archive.gen.target_triangles = 30000;
  archive.gen.artefacts = Artefacts::all();
  archive.artefact_probability = 1.0f;
  archive.format = "obj";
  return archive;
}

TEST(Synthetic, MixedSetAccuracy) {
  const nlohmann::json summary = score_archive(mixed_set());
  EXPECT_EQ(summary["scored"], 30) << summary.dump();
  EXPECT_LE(summary["mean_core"].get<double>(), 2.0) << summary.dump();
}

// The same kind of set with every artefact (holes, noise, shells, skirt, specks, uneven
// density, duplicated vertices) applied to each body with probability 1/2: the issue's
// acceptance set. Measured 2026-12-13: 30/30, mean core 1.13 %, worst body 1.71 % (1.38 /
// 2.29 % on 2026-12-12).
TEST(Synthetic, MixedSetWithArtefactsAccuracy) {
  ArchiveOptions archive = mixed_set();
  archive.gen.artefacts = Artefacts::all();
  archive.artefact_probability = 0.5f;
  const nlohmann::json summary = score_archive(archive);
  EXPECT_EQ(summary["scored"], 30) << summary.dump();
  EXPECT_LE(summary["mean_core"].get<double>(), 2.0) << summary.dump();
}

// Mean distance of `a`'s joints from `b`'s turned by `turn`, over `stature`.
float mean_joint_distance(const JointPositions& a, const JointPositions& b, float stature,
                          const Eigen::Matrix3f& turn = Eigen::Matrix3f::Identity()) {
  float sum = 0;
  for (int j = 0; j < kJointCount; ++j) sum += (a.position[j] - turn * b.position[j]).norm();
  return sum / static_cast<float>(kJointCount) / stature;
}

// Mean joint error of an extraction against the generator's joints, in stature (the
// mixed sets measure about 0.011).
float mean_joint_error(const SyntheticBody& body, const ExtractResult& r) {
  return mean_joint_distance(r.joints, body.joints, r.frame.stature);
}

TEST(Synthetic, TPoseWiderThanTallIsReadUpright) {
  // Long arms in a T-pose span more than 1.15 x the stature: the arm span is the longest
  // extent, and the up axis must come from the feet, not from the extents.
  BodyParams params = random_body_params(2, RandomBodyOptions{.pose = Pose::T});
  params.arms = 0.36f;
  GenOptions gen;
  gen.target_triangles = 20000;
  const SyntheticBody body = generate_body(params, gen);
  const Aabb box = bounds(body.mesh);
  ASSERT_GT(box.extent().x(), 1.15f * box.extent().y()) << "the body must be wider than tall for this test";
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  EXPECT_EQ(r.frame.up.axis, Axis::Y);
  EXPECT_EQ(r.frame.up.sign, 1);
  EXPECT_LT(mean_joint_error(body, r), 0.025f);
}

// A body scan that kept the floor: a grid three statures across (20k triangles), `below`
// (fraction of stature) under the soles, and a wall (a backdrop) a stature behind the
// body; `fused`: the floor welded to the lowest body vertices by a triangle each, as a scan
// joins the soles to the floor.
struct ScanOnAFloor {
  SyntheticBody body;
  ExtractResult plain;  // the body alone
  Mesh scan;
  uint32_t first_floor_vertex = 0;  // the floor's and the wall's vertices follow the body's
  ScanOnAFloor(float below, bool fused) {
    GenOptions gen;
    gen.target_triangles = 20000;
    body = generate_body(random_body_params(5, RandomBodyOptions{.pose = Pose::A}), gen);
    plain = extract_skeleton(body.mesh, test::tbb_engine());
    const float H = plain.frame.stature;
    const Vec3 up = body.up.vector(), a = body.forward, b = up.cross(body.forward);
    std::vector<uint32_t> lowest(body.mesh.vertex_count());
    std::iota(lowest.begin(), lowest.end(), 0u);
    std::sort(lowest.begin(), lowest.end(),
              [&](uint32_t p, uint32_t q) { return body.mesh.positions[p].dot(up) < body.mesh.positions[q].dot(up); });
    const float sole = body.mesh.positions[lowest[0]].dot(up);
    scan = body.mesh;
    constexpr uint32_t n = 100;
    const float side = 3 * H;
    const Vec3 corner = (sole - below * H) * up - 0.5f * side * (a + b);
    first_floor_vertex = test::add_grid(scan, n, [&](float u, float v) { return Vec3(corner + side * (u * a + v * b)); });
    test::add_grid(scan, 40, [&](float u, float v) { return Vec3(corner + side * (v * b + 0.5f * u * up) + (0.5f * side - H) * a); });
    if (!fused) return;
    for (size_t k = 0; k < 12; ++k) {  // both feet's lowest vertices
      const Vec3 p = body.mesh.positions[lowest[k]] - corner;
      const uint32_t i = std::min(n - 1, static_cast<uint32_t>(std::lround(p.dot(a) / side * n)));
      const uint32_t j = std::min(n - 1, static_cast<uint32_t>(std::lround(p.dot(b) / side * n)));
      const uint32_t q = first_floor_vertex + i * (n + 1) + j;
      scan.triangles.push_back({lowest[k], q, q + 1});
    }
  }
};

// Every joint of `r` within `tolerance` (fraction of stature) of `reference`'s, turned
// by `turn` (the rotation that took the reference's input to r's).
void expect_same_joints(const ExtractResult& r, const ExtractResult& reference, float tolerance,
                        const Eigen::Matrix3f& turn = Eigen::Matrix3f::Identity()) {
  for (int j = 0; j < kJointCount; ++j)
    EXPECT_LT((r.joints.position[j] - turn * reference.joints.position[j]).norm(), tolerance * reference.frame.stature)
        << joint_name(static_cast<Joint>(j));
}

using test::warned;

TEST(Synthetic, FloorAndWallLargerThanTheBodyAreIgnored) {
  // A separate floor 2 cm under the soles and a wall behind, each larger than the body: by
  // size alone one was the body, and extraction failed ("no cross-section between the
  // armpits and the head top"). The floor goes as the ground plane, the wall as a flat
  // sheet: the same joints and labels as without them, their vertices labelled no part.
  const ScanOnAFloor s(0.012f, false);
  const ExtractResult r = extract_skeleton(s.scan, test::tbb_engine());
  EXPECT_TRUE(warned(r, "ground plane"));
  EXPECT_TRUE(warned(r, "flat sheet"));
  expect_same_joints(r, s.plain, 1e-4f);
  ASSERT_EQ(r.segmentation.vertex_part.size(), s.scan.vertex_count());
  for (uint32_t v = 0; v < s.scan.vertex_count(); ++v)
    ASSERT_EQ(r.segmentation.vertex_part[v], v < s.first_floor_vertex ? s.plain.segmentation.vertex_part[v] : kNoPart)
        << v;
}

TEST(Synthetic, FloorFusedToTheSolesIsIgnored) {
  // The floor at the soles' height and welded to them: one piece with the body, whose
  // largest flat area turned the up axis (the body came out upside down). The ground
  // plane goes, the soles with it: the up axis and the joints as without the floor, but
  // for the feet's lowest flesh (measured: two joints 0.3-0.4 % of stature off, the rest
  // under 0.001 %).
  const ScanOnAFloor s(0.0f, true);
  const ExtractResult r = extract_skeleton(s.scan, test::tbb_engine());
  EXPECT_TRUE(warned(r, "ground plane"));
  EXPECT_EQ(r.frame.up, s.plain.frame.up);
  expect_same_joints(r, s.plain, 0.01f);
  for (uint32_t v = s.first_floor_vertex; v < s.scan.vertex_count(); ++v)
    ASSERT_EQ(r.segmentation.vertex_part[v], kNoPart) << v;
}

TEST(Synthetic, FloorUnderAForwardLeanGivesUpExactly) {
  // The welded floor's scan leaning 10 degrees forward of its input's up axis: within
  // axis_snap_deg, so up was that axis and every slice cut the body aslant (measured on
  // nine generated bodies: 0.2-0.3 % of stature lost per joint). The floor's normal is up
  // now: the joints as upright, turned (measured: within 0.01 % of stature).
  const ScanOnAFloor s(0.0f, true);
  const Vec3 up = s.body.up.vector(), lateral = up.cross(s.body.forward);
  const Eigen::Matrix3f turn = test::rotation_deg(10, lateral);
  Mesh scan = s.scan;
  for (Vec3& p : scan.positions) p = turn * p;
  const ExtractResult upright = extract_skeleton(s.scan, test::tbb_engine());
  const ExtractResult r = extract_skeleton(scan, test::tbb_engine());
  EXPECT_NE(r.frame.up_source.find("floor"), std::string::npos) << r.frame.up_source;
  EXPECT_LT(test::degrees_between(r.frame.rotation.row(2).transpose(), turn * up), 0.05f);
  expect_same_joints(r, upright, 0.001f, turn);
}

// What a lean must be undone to: up within max_up_deg of the true up, its source naming
// how it turned, the mean joint within max_shift of stature of the upright extraction's.
struct LeanUndone {
  std::string how;
  float max_up_deg = 0, max_shift = 0;
};

// Each pose's 20k-triangle body from `seed`, leaned by each of `degrees` about
// axis_of(body) and extracted.
template <typename AxisOf>
void expect_lean_undone(uint64_t seed, std::initializer_list<float> degrees, AxisOf axis_of, const LeanUndone& want) {
  GenOptions gen;
  gen.target_triangles = 20000;
  for (Pose pose : {Pose::T, Pose::A, Pose::Down}) {
    const SyntheticBody body = generate_body(random_body_params(seed, RandomBodyOptions{.pose = pose}), gen);
    const ExtractResult upright = extract_skeleton(body.mesh, test::tbb_engine());
    EXPECT_EQ(upright.frame.up_source.find(want.how), std::string::npos) << upright.frame.up_source;
    for (float angle : degrees) {
      const Eigen::Matrix3f turn = test::rotation_deg(angle, axis_of(body));
      Mesh leaning = body.mesh;
      for (Vec3& p : leaning.positions) p = turn * p;
      const ExtractResult r = extract_skeleton(leaning, test::tbb_engine());
      SCOPED_TRACE("pose " + std::to_string(static_cast<int>(pose)) + ", " + std::to_string(angle) + " degrees");
      EXPECT_NE(r.frame.up_source.find(want.how), std::string::npos) << r.frame.up_source;
      EXPECT_LT(test::degrees_between(r.frame.rotation.row(2).transpose(), turn * body.up.vector()), want.max_up_deg);
      const float shift = mean_joint_distance(r.joints, upright.joints, upright.frame.stature, turn);
      const std::string key = want.how.substr(2) + "_pose" + std::to_string(static_cast<int>(pose)) + "_" +
                              std::to_string(static_cast<int>(angle)) + "_mean_joint_shift";
      ::testing::Test::RecordProperty(key, std::to_string(shift));
      EXPECT_LT(shift, want.max_shift);
    }
  }
}

TEST(Synthetic, ForwardOrBackLeanWithoutAFloorIsTurnedUpright) {
  // Leaning 8 degrees forward or back of the input's up axis, no floor: within
  // axis_snap_deg, so up was that axis, and nothing else saw the lean (the mirror plane
  // is as symmetric). The body's centre then lies 8 degrees off its shins; the balance
  // check turns up. Measured 2026-12-24 over 20 bodies: mean core 1.31 / 1.17 % leaning
  // forward / back -> 1.16 / 1.14 % (upright 1.16 %); on these six, up within 1.0 degree
  // of the true up and the mean joint within 0.25 % of stature of the upright extraction's.
  expect_lean_undone(
      5, {8.0f, -8.0f}, [](const SyntheticBody& b) { return Vec3(b.up.vector().cross(b.forward)); },
      {", balanced", 1.5f, 0.005f});
}

// The body without its soles: every triangle below `fraction` of its stature gone.
Mesh cut_soles(const SyntheticBody& body, float fraction) {
  return test::cut_soles(body.mesh, body.up.vector(), fraction);
}

TEST(Synthetic, FeetCutOffWarnThatTheFacingMayBeReversed) {
  // A scan that lost its feet at the floor (every triangle below 4 % of stature gone): the
  // facing direction then comes from the shanks, which are wrong for some bodies
  // (Synthetic.FeetCutOffFaceForwardFromTheShanks); joints.json says so. Intact, the feet
  // tell, and it does not.
  GenOptions gen;
  gen.target_triangles = 20000;
  const SyntheticBody body = generate_body(random_body_params(3, RandomBodyOptions{.pose = Pose::A}), gen);
  const ExtractResult intact = extract_skeleton(body.mesh, test::tbb_engine());
  EXPECT_FALSE(intact.frame.forward_uncertain());
  EXPECT_EQ(intact.frame.forward_source, "feet");
  EXPECT_FALSE(warned(intact, "facing direction"));
  const ExtractResult r = extract_skeleton(cut_soles(body, 0.04f), test::tbb_engine());
  EXPECT_TRUE(r.frame.forward_uncertain());
  EXPECT_EQ(r.frame.forward_source, "shanks");
  EXPECT_TRUE(warned(r, "facing direction"));
}

// Bodies of seeds [first, last) (traits 0.5, every other one a cartoon, 20k triangles,
// `artefacts`) with their soles cut 4 % of stature up: each faces forward, and its facing
// came from `source`.
void expect_facing_without_soles(uint64_t first, uint64_t last, const Artefacts& artefacts, const char* source) {
  GenOptions gen;
  gen.target_triangles = 20000;
  gen.artefacts = artefacts;
  for (uint64_t seed = first; seed < last; ++seed) {
    RandomBodyOptions options;
    options.trait_probability = 0.5f;
    options.cartoon = seed % 2 == 1;
    const SyntheticBody body = generate_body(random_body_params(seed, options), gen);
    const ExtractResult r = extract_skeleton(cut_soles(body, 0.04f), test::tbb_engine());
    EXPECT_GT(r.frame.forward.dot(body.forward), 0.9f) << "seed " << seed;
    EXPECT_EQ(r.frame.forward_source, source) << "seed " << seed;
  }
}

TEST(Synthetic, FeetCutOffFaceForwardFromTheShanks) {
  // With the soles cut 4 % of stature up, the feet's section centre no longer lies ahead of
  // the shins': the ankles' stubs sit behind the knees, so it read the shanks' forward lean
  // and 4 of these 10 bodies came out facing backwards (left and right swapped). Without
  // visible feet the knees' lean ahead of the ankles decides
  // (measured 2026-12-24, soles cut 1-8 % up: 1-3 of 67 bodies wrong per height, the
  // feet's offset 13-21 of 60).
  expect_facing_without_soles(200, 210, Artefacts{}, "shanks");
}

TEST(Synthetic, FeetCutOffUnderASkirtFaceForwardFromTheLegsInside) {
  // The same with a skirt hanging past the knees: its loop's centre stood for the knees'
  // and 4 of these 16 bodies faced backwards (37 of 240 over cut heights of 1-8 %). The
  // facing sections drop a loop around others, so the legs inside the skirt decide
  // (measured 2026-12-24: 7 of 240, all one cartoon, seed 225, at every cut height, as
  // without a skirt).
  Artefacts skirt;
  skirt.skirt = true;
  expect_facing_without_soles(200, 216, skirt, "shanks");
}

// The archive `gen --count 40 --tris 30000 --random-frame --seed S` generates (its other
// options set by the caller), for tests that take one body of it.
ArchiveOptions archive_40(uint64_t seed) {
  ArchiveOptions archive;
  archive.seed = seed;
  archive.count = 40;
  archive.gen.target_triangles = 30000;
  archive.random_frame = true;
  return archive;
}

// Cartoons with their hands on thighs pressed together: `gen --count 40 --tris 30000
// --random-frame --seed 132 --cartoon --traits 1 --thigh-contact 1 --touch hands_on_thighs
// --artefacts holes,shells,specks`.
ArchiveOptions hands_on_pressed_thighs_archive() {
  ArchiveOptions archive = archive_40(132);
  archive.body.cartoon = true;
  archive.body.trait_probability = 1.0f;
  archive.body.touch = Touch::HandsOnThighs;
  archive.body.thigh_contact = 1.0f;
  archive.gen.artefacts = parse_artefacts("holes,shells,specks");
  return archive;
}

// Arms down, elbows on the waist, knees together: `gen --count 40 --tris 30000
// --random-frame --seed 164 --pose down --traits 0.8 --touch elbows_on_waist
// --knees-together --hair pigtails --artefacts holes,noise,shells,specks,uneven_density`.
ArchiveOptions elbows_on_waist_archive() {
  ArchiveOptions archive = archive_40(164);
  archive.body.pose = Pose::Down;
  archive.body.trait_probability = 0.8f;
  archive.body.touch = Touch::ElbowsOnWaist;
  archive.body.knees_together = true;
  archive.body.hair = Hair::Pigtails;
  archive.gen.artefacts = parse_artefacts("holes,noise,shells,specks,uneven_density");
  return archive;
}

// A-poses with every trait, knees together and thighs pressed over their whole length:
// `gen --count 40 --tris 20000 --random-frame --seed 156 --pose a --traits 1
// --thigh-contact 1 --knees-together --artefacts all --artefact-prob 0.5`.
ArchiveOptions pressed_a_poses_archive() {
  ArchiveOptions archive = archive_40(156);
  archive.gen.target_triangles = 20000;
  archive.body.pose = Pose::A;
  archive.body.trait_probability = 1.0f;
  archive.body.thigh_contact = 1.0f;
  archive.body.knees_together = true;
  archive.gen.artefacts = Artefacts::all();
  archive.artefact_probability = 0.5f;
  return archive;
}

// "archive S body I", for a trace.
std::string body_name(const ArchiveOptions& archive, uint32_t index) {
  return "archive " + std::to_string(archive.seed) + " body " + std::to_string(index);
}

// Body `index` of `archive` as the loader gives it (duplicated vertices welded), and its
// extraction on the TBB backend.
struct ExtractedBody {
  SyntheticBody body;
  ExtractResult result;
};
ExtractedBody extract_welded(const ArchiveOptions& archive, uint32_t index) {
  ExtractedBody out{generate_archive_body(archive, index), {}};
  weld_and_clean(out.body.mesh, LoadOptions{});
  out.result = extract_skeleton(out.body.mesh, test::tbb_engine());
  return out;
}

// Arms down, elbows on the waist, every artefact with `probability`: `gen --count 40 --tris
// 30000 --random-frame --seed S --pose down --touch elbows_on_waist --artefacts all
// --artefact-prob P`.
ArchiveOptions elbows_on_waist_every_artefact(uint64_t seed, float probability) {
  ArchiveOptions archive = archive_40(seed);
  archive.body.pose = Pose::Down;
  archive.body.touch = Touch::ElbowsOnWaist;
  archive.gen.artefacts = Artefacts::all();
  archive.artefact_probability = probability;
  return archive;
}

// Extracts body `index` of `archive` (welded) and expects each of `joints` within
// `tolerance` (fraction of stature) of the generator's; returns it for further checks.
ExtractedBody expect_joints_within(const ArchiveOptions& archive, uint32_t index, std::initializer_list<Joint> joints,
                                   float tolerance) {
  SCOPED_TRACE(body_name(archive, index));
  ExtractedBody out = extract_welded(archive, index);
  for (Joint j : joints)
    EXPECT_LT((out.result.joints[j] - out.body.joints[j]).norm(), tolerance * out.result.frame.stature)
        << joint_name(j);
  return out;
}

// Body `index` of `archive` faces forward, as its feet say, and reads within 2.5 % of the
// stature on mean.
void expect_facing_from_feet(const ArchiveOptions& archive, uint32_t index) {
  const SyntheticBody body = generate_archive_body(archive, index);
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  EXPECT_GT(r.frame.forward.dot(body.forward), 0.9f);
  EXPECT_EQ(r.frame.forward_source, "feet");
  EXPECT_LT(mean_joint_error(body, r), 0.025f);
}

TEST(Synthetic, CartoonFeetOverThickShinsFaceForward) {
  // A cartoon with thick shins and small feet (0.1 of its stature long) whose knees are
  // pressed together: its feet's section has only 1.2 times the shins', under the 1.5 that
  // tells intact feet from ankles' stubs, though the feet lie 0.027 of the stature ahead.
  // The shanks decided, and its short legs put their knee band on the thighs, 0.0003
  // ahead of the ankles and the wrong way: it came out facing backwards, left and right
  // swapped (20 % mean core of the diagonal, 1.18 % swap-free). Where the shanks lean
  // that little and the lowest section is no stub (at least the shins'), the feet decide.
  ArchiveOptions archive = archive_40(100);
  archive.body.cartoon = true;
  archive.body.trait_probability = 0.4f;
  archive.body.touch = Touch::ElbowsOnWaist;
  archive.body.knees_together = true;
  archive.body.thigh_contact = 0.3f;
  expect_facing_from_feet(archive, 38);
}

TEST(Synthetic, FeetTornByHolesInBothSolesFaceForward) {
  // An adult A-pose with its thighs pressed together and holes of 3.3 % of the stature in
  // both soles (shells and specks besides): the feet's section 2 % up no longer closes
  // (area 0), so the area test failed, though the feet lay 3.7 % of the stature ahead,
  // and the shanks decided: they leaned 0.6 % of the stature the wrong way, and the body
  // faced backwards (14.9 % mean core, 1.15 % swap-free). An open feet section now
  // leaves the facing to the feet's offset, as sections open on both bands did.
  expect_facing_from_feet(hands_on_pressed_thighs_archive(), 39);
}

TEST(Synthetic, CartoonHandsHangingLowAreNoSupports) {
  // A cartoon with arms of 0.36 of its stature, hanging, and short legs whose knees are
  // pressed together: its hands hang to 15 % of the stature, where the slices first cut
  // them, and its shins merge into the body at the knees, so a shin's volume is no larger
  // than an arm's. Both arms counted as supports "at the floor" (born under 0.2 of the
  // stature) as large as a leg, and the body was refused as "4 separate supports at the
  // floor, not two legs". Supports now start within 0.05 of the stature of the lowest.
  ArchiveOptions archive = archive_40(131);
  archive.body.pose = Pose::Down;
  archive.body.cartoon = true;
  archive.body.hair = Hair::Ponytail;
  archive.body.knees_together = true;
  archive.body.trait_probability = 0.6f;
  archive.gen.artefacts = parse_artefacts("noise,holes,uneven_density");
  const SyntheticBody body = generate_archive_body(archive, 9);
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  EXPECT_EQ(r.segmentation.crotch_source, "slices");
  EXPECT_LT(mean_joint_error(body, r), 0.025f);
}

TEST(Synthetic, SidewaysLeanWithinTheAxisSnapIsTurnedUpright) {
  // Bodies leaning 10 degrees sideways in their input's frame: the input's up axis stood
  // (within axis_snap_deg), the mirror plane held square to it left both feet on one side,
  // and these three did not extract ("both supports at the floor lie on one side of the
  // body's mirror plane"). The mirror plane's roll turns up upright. Measured 2026-12-13:
  // up within 0.5 degrees, mean joint 0.1-0.3 % of stature from the upright extraction's.
  expect_lean_undone(3, {10.0f}, [](const SyntheticBody& b) { return b.forward; }, {", rolled", 1.0f, 0.01f});
}

TEST(Synthetic, PlatformUnderTheFeetIsIgnored) {
  // Standing on a box a stature across and a tenth deep (a scanning booth's platform, not
  // a flat sheet): the box's top was read as the floor, one region, so this body did not
  // extract (a T-pose came out 24 % off, left and right swapped). Its top is the ground
  // plane now, the rest of the box beneath it: the joints as without it.
  GenOptions gen;
  gen.target_triangles = 20000;
  const SyntheticBody body = generate_body(random_body_params(5, RandomBodyOptions{.pose = Pose::A}), gen);
  ASSERT_EQ(body.up, (SignedAxis{Axis::Y, 1}));
  const ExtractResult plain = extract_skeleton(body.mesh, test::tbb_engine());
  const float H = plain.frame.stature;
  const Aabb box = bounds(body.mesh);
  Mesh scan = body.mesh;
  const Vec3 c = box.center();
  test::add_box(scan, Vec3(c.x() - 0.5f * H, box.lo.y() - 0.1f * H, c.z() - 0.5f * H),
                Vec3(c.x() + 0.5f * H, box.lo.y(), c.z() + 0.5f * H));
  const ExtractResult r = extract_skeleton(scan, test::tbb_engine());
  EXPECT_TRUE(warned(r, "beneath the ground plane"));
  expect_same_joints(r, plain, 0.01f);
}

TEST(Synthetic, TiltedScanGivesTheUprightJoints) {
  // A scan in its scanner's frame, tilted 35 and 120 degrees: up is found as a direction
  // (orientation's principal axes), and the joints are the upright body's, turned.
  // Measured 2026-12-13: mean joint 0.01 and 0.4 % of stature from the upright
  // extraction's.
  GenOptions gen;
  gen.target_triangles = 20000;
  const SyntheticBody body = generate_body(random_body_params(7, RandomBodyOptions{.pose = Pose::T}), gen);
  const ExtractResult upright = extract_skeleton(body.mesh, test::tbb_engine());
  for (const auto& [degrees, axis] : {std::pair{35.0f, Vec3(1, 0.2f, 0.7f)}, std::pair{120.0f, Vec3(0.6f, -0.8f, 0.3f)}}) {
    const Eigen::Matrix3f turn = test::rotation_deg(degrees, axis);
    Mesh tilted = body.mesh;
    for (Vec3& p : tilted.positions) p = turn * p;
    const ExtractResult r = extract_skeleton(tilted, test::tbb_engine());
    EXPECT_NE(r.frame.up_source.find("tilted"), std::string::npos) << r.frame.up_source;
    const float mean = mean_joint_distance(r.joints, upright.joints, upright.frame.stature, turn);
    RecordProperty("tilt_" + std::to_string(static_cast<int>(degrees)) + "_mean_joint_shift", std::to_string(mean));
    EXPECT_LT(mean, 0.01f) << degrees << " degrees";
  }
}

TEST(Synthetic, LongHandsThumbIsNotTheShoulder) {
  // A T-pose with fingers (meshed fine enough for them: 600k triangles), a hand 0.109 of
  // its stature long and a right arm 9 % longer: the lateral sweep met the thumb 0.083 of
  // stature behind the finger tips, past the 0.08 that told a finger from the trunk, and
  // put both shoulder boundaries at the thumbs (shoulders 22-25 % off, mean core 5.65 %).
  // Measured 2026-12-13 with lateral_hand_length: mean core 0.72 %.
  ArchiveOptions archive;
  archive.count = 9;
  archive.seed = 905;
  archive.body.trait_probability = 1.0f;
  archive.gen.target_triangles = 600000;
  const SyntheticBody body = generate_archive_body(archive, 8);
  ASSERT_TRUE(body.params["body"]["fingers"].get<bool>());
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder}) {
    EXPECT_EQ(r.segmentation.arm_method[j == Joint::LeftShoulder ? 0 : 1], ArmMethod::Lateral);
    EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.03f * r.frame.stature) << joint_name(j);
  }
}

TEST(Synthetic, DenseNoisyScansMeasureAsTheCleanBodies) {
  // 600k triangles (edges ~0.15 % of stature) under the generator's noise (0.1 % along the
  // normals): finer than the noise, the surface zigzags and the lengths the method measures
  // grow with the density (algo/scan_noise). Measured 2026-12-13, mean joint error over
  // these six, without -> with the smoothing: clean 1.14 -> 1.05 %, noisy 1.18 -> 1.07 %;
  // noisy against clean, body by body, without it up to +0.31 % (a T-pose), with it up to
  // +0.09 % (an A-pose).
  double clean_sum = 0, noisy_sum = 0;
  int bodies = 0;
  for (Pose pose : {Pose::T, Pose::A, Pose::Down}) {
    for (uint64_t seed : {3u, 5u}) {
      RandomBodyOptions options;
      options.pose = pose;
      const BodyParams params = random_body_params(seed, options);
      GenOptions gen;
      gen.target_triangles = 600000;
      const SyntheticBody clean = generate_body(params, gen);
      gen.artefacts.noise = true;
      const SyntheticBody noisy = generate_body(params, gen);
      const ExtractResult rc = extract_skeleton(clean.mesh, test::tbb_engine());
      const ExtractResult rn = extract_skeleton(noisy.mesh, test::tbb_engine());
      EXPECT_TRUE(rn.scan_smoothed);
      const float ec = mean_joint_error(clean, rc), en = mean_joint_error(noisy, rn);
      EXPECT_LE(en, ec + 0.0015f) << "pose " << static_cast<int>(pose) << " seed " << seed;
      clean_sum += ec, noisy_sum += en, ++bodies;
    }
  }
  EXPECT_LE(noisy_sum / bodies, 0.0112) << "clean " << clean_sum / bodies;
}

TEST(Synthetic, HeavilyNoisyScanFacesTheWayItsSmoothedFeetPoint) {
  // Noise of 0.5 % of the body's height along the normals (9 mm: a consumer depth sensor)
  // frays the feet's section until no foot reaches ahead of the shins; the shanks' lean
  // read this body backwards (20.8 % mean joint error). Its smoothed copy shows the feet.
  GenOptions gen;
  gen.target_triangles = 300000;
  SyntheticBody body = generate_body(random_body_params(3), gen);
  const float height = bounds(body.mesh).extent().maxCoeff();
  std::vector<Vec3> normal(body.mesh.vertex_count(), Vec3::Zero());
  for (const Tri& t : body.mesh.triangles) {
    const Vec3& a = body.mesh.positions[t[0]];
    const Vec3 n = (body.mesh.positions[t[1]] - a).cross(body.mesh.positions[t[2]] - a);
    for (uint32_t v : t) normal[v] += n;
  }
  std::mt19937 rng(3);
  std::normal_distribution<float> deviate(0.0f, 0.005f * height);
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) body.mesh.positions[v] += deviate(rng) * normal[v].normalized();
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  EXPECT_EQ(r.frame.forward_source, "feet, smoothed");
  EXPECT_LT(mean_joint_error(body, r), 0.015f);  // measured 0.78 %
}

TEST(Synthetic, CartoonOnBentKneesKeepsItsCrotch) {
  // A cartoon body (head a third of the stature) on bent knees: its legs meet at 23 % of
  // the stature, below the plausible range's old floor of 25 %, and the hips came from the
  // proportional fallback (9.0 % error). Measured 2026-12-13: 1.8 %.
  ArchiveOptions archive;
  archive.count = 1;
  archive.seed = 61;
  archive.random_frame = true;
  archive.body.cartoon = true;
  archive.gen.target_triangles = 20000;
  archive.format = "obj";
  const nlohmann::json summary = score_archive(archive);
  EXPECT_EQ(summary["scored"], 1) << summary.dump();
  EXPECT_LE(summary["mean_core"].get<double>(), 2.5) << summary.dump();
}

// Bodies of 30k triangles in shirt, sleeves and the other clothing shells: both
// shoulders within `tolerance` of stature of the generator's.
void expect_shoulders_under_shells(Pose pose, std::initializer_list<uint64_t> seeds, float tolerance) {
  for (uint64_t seed : seeds) {
    GenOptions gen;
    gen.target_triangles = 30000;
    gen.artefacts.shells = true;
    const SyntheticBody body = generate_body(random_body_params(seed, RandomBodyOptions{.pose = pose}), gen);
    const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
    for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), tolerance * r.frame.stature) << joint_name(j) << " seed " << seed;
  }
}

TEST(Synthetic, TPoseShouldersUnderClothesShells) {
  // A shirt and sleeves as separate overlapping shells: the lateral sweep reaches the
  // trunk's side over a few planes, with no merge event. The shoulders stayed 4-6 % of
  // stature medial when the jump was measured against the largest section so far;
  // measured 2026-12-13 within 2.2 % (seed 11's right shoulder, where the sweep's
  // boundary lies 2 % medial; the others within 1.1 %).
  expect_shoulders_under_shells(Pose::T, {11u, 8u}, 0.03f);
}

TEST(Synthetic, TPoseArmUndersideIgnoresOnePlaneOfShells) {
  // Every artefact at 300k triangles: on the plane just outside the shoulder boundary the
  // arm's region took in a clothing shell's loops hanging below the arm (seeds 8 and 11)
  // or lost its lower side (seed 101's left arm), and that plane alone gave the arm's
  // underside: 0.64-0.67 H on one side against 0.75-0.76 H on the other and on the clean
  // body, which moved the chest (at the undersides' mean height) by 5 % of stature. The
  // clean bodies' undersides: 0.742-0.758 H; with every artefact now within 0.016 H of them
  // and 0.004 H of the other side (2026-12-24).
  for (uint64_t seed : {8u, 11u, 101u}) {
    const BodyParams params = random_body_params(seed, RandomBodyOptions{.pose = Pose::T});
    GenOptions gen;
    gen.target_triangles = 300000;
    const ExtractResult clean = extract_skeleton(generate_body(params, gen).mesh, test::tbb_engine());
    gen.artefacts = Artefacts::all();
    gen.artefacts.duplicate_vertices = false;
    const ExtractResult r = extract_skeleton(generate_body(params, gen).mesh, test::tbb_engine());
    const float stature = r.frame.stature;
    for (int side : {0, 1}) {
      ASSERT_EQ(r.segmentation.arm_method[side], ArmMethod::Lateral) << "seed " << seed;
      EXPECT_NEAR(r.segmentation.armpit_z[side] / stature, clean.segmentation.armpit_z[side] / clean.frame.stature,
                  0.02f)
          << "seed " << seed << " side " << side;
    }
    EXPECT_NEAR(r.segmentation.armpit_z[0], r.segmentation.armpit_z[1], 0.02f * stature) << "seed " << seed;
  }
}

TEST(Synthetic, LimbEndsUnderClothingRimsKeepTheirPart) {
  // Bodies of every-artefact sweep archives (30 bodies of 30k triangles each) where planes
  // along the rims of clothing shells cut a limb's sections to crumbs: the vertical sweep
  // lost the hand below a sleeve's rim (archives 72 and 73), and in a cartoon T-pose the
  // horizontal planes along both arms lost the trunk's sections, leaving the right arm's
  // regions unlinked and its hand with no part (archive 83). Wrists were 17.4, 11.6 and
  // 12.0 % of stature off; measured 2026-12-13 after the fixes: 0.6-2.5 %.
  struct Case {
    uint64_t archive_seed;
    uint32_t index;
    std::optional<Pose> pose;
    bool cartoon;
    Joint wrist;
  };
  for (const Case& c : {Case{72, 20, std::nullopt, false, Joint::RightWrist},
                        Case{73, 22, std::nullopt, false, Joint::LeftWrist},
                        Case{83, 27, Pose::T, true, Joint::RightWrist}}) {
    ArchiveOptions archive = every_artefact_archive(c.archive_seed, 30);
    archive.body.pose = c.pose;
    archive.body.cartoon = c.cartoon;
    SyntheticBody body = generate_archive_body(archive, c.index);
    weld_and_clean(body.mesh, LoadOptions{});  // its duplicated vertices, as the loader does
    const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
    EXPECT_LT((r.joints[c.wrist] - body.joints[c.wrist]).norm(), 0.03f * r.frame.stature)
        << "archive " << c.archive_seed << " body " << c.index;
  }
}

TEST(Synthetic, HangingArmShouldersUnderClothesShells) {
  // Arms down in shirt and sleeves (separate overlapping shells): the arm chain's last
  // isoline ended on the arm's outer side, up to 7 % of stature lateral of the shoulder,
  // and the joint, outside the body, was then pulled down its chain (3.7-7.9 % off in
  // all on these bodies). On the axis line: 0.8-2.5 % (measured 2026-12-13; the
  // generator's arms-down shoulders sit ~2 % higher than the armpit rule puts them).
  expect_shoulders_under_shells(Pose::Down, {3u, 10u, 15u, 16u}, 0.03f);
}

TEST(Synthetic, FootLiftedOffTheFloorIsStillALeg) {
  // A left leg 10 % longer stands on the floor; the right foot hangs 4 % of the stature
  // above it. Its foot tip, ankle and foot come from its own sole, not the floor.
  BodyParams params = random_body_params(6, RandomBodyOptions{.pose = Pose::A});
  params.asymmetric_limb = Limb::LeftLeg;
  params.asymmetry_length = 1.1f;
  GenOptions gen;
  gen.target_triangles = 20000;
  const SyntheticBody body = generate_body(params, gen);
  const float h = bounds(body.mesh).extent().y();
  ASSERT_GT(body.joints[Joint::RightAnkle].y() - body.joints[Joint::LeftAnkle].y(), 0.03f * h);
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  const uint32_t tip = r.segmentation.foot_tip[1];
  EXPECT_EQ(r.segmentation.vertex_part[tip], static_cast<uint8_t>(Part::RightLeg));
  for (Joint j : {Joint::RightAnkle, Joint::RightFoot, Joint::LeftAnkle})
    EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.03f * h) << joint_name(j);
  EXPECT_LT(mean_joint_error(body, r), 0.025f);
}

// Every artefact on every body at once (30k triangles, any frame). Seed 6 holds a T-pose
// whose shirt, collar hole and head shell cut the neck's sections away (the head,
// unlinked to the legs, merged into a torn shoulder piece off the mirror plane and lost
// its torso label: "no cross-section between the armpits and the head top"), and one
// whose arm nodes, torn by its sleeve, fitted a line across the arm (shoulder 95 % of
// stature off); seed 10's body 17 is a T-pose as wide as tall whose feet show one
// section, read lying on its side by the mirror-symmetry fallback; seed 14's body 3 has
// a crumpled dense patch that took most area samples and turned the mirror plane by 90
// degrees; seed 15's body 8 a crumpled dense shoe whose long contour pulled the feet's
// centre back (forward reversed); seed 33's body 9 stands on its longer leg (one shoe at
// the floor's section), in a skirt whose area below mid-height outweighed the arms above:
// it was read upside down (19.8 % error) until the legs above the floor were counted. The
// bodies of an archive do not depend on its count: the first 25, 18, 4, 9 and 10 hold
// them. Measured 2026-12-13 (05:55 UTC, OpenCL CLI) on 30 bodies each: all scored, mean
// core 1.14 % (seed 6), 1.10 % (10), 1.11 % (14), 1.13 % (15); worst 2.08 % (1.28-1.36 %
// and 2.48 % before the clothing shells were bridged).
TEST(Synthetic, EveryArtefactOnEveryBody) {
  for (const auto& [seed, count] : {std::pair<uint64_t, uint32_t>{6, 25}, {10, 18}, {14, 4}, {15, 9}, {33, 10}}) {
    const nlohmann::json summary = score_archive(every_artefact_archive(seed, count));
    EXPECT_EQ(summary["scored"], count) << "seed " << seed << ": " << summary.dump();
    EXPECT_LE(summary["mean_core"].get<double>(), 2.0) << "seed " << seed << ": " << summary.dump();
    EXPECT_LE(summary["worst_core"].get<double>(), 3.5) << "seed " << seed << ": " << summary.dump();
  }
}

// Clean bodies of 30k triangles (unless `artefacts` are given) of each seed in each pose,
// extracted with the TBB engine.
template <typename Check>
void for_each_body(std::initializer_list<Pose> poses, std::span<const uint64_t> seeds, const Artefacts& artefacts,
                   Check check) {
  for (Pose pose : poses) {
    RandomBodyOptions options;
    options.pose = pose;
    for (uint64_t seed : seeds) {
      GenOptions gen;
      gen.target_triangles = 30000;
      gen.artefacts = artefacts;
      const SyntheticBody body = generate_body(random_body_params(seed, options), gen);
      const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
      SCOPED_TRACE("pose " + std::to_string(static_cast<int>(pose)) + " seed " + std::to_string(seed));
      check(pose, seed, body, r);
    }
  }
}

// Two bodies in each pose (T, A, arms down).
template <typename Check>
void for_each_pose_body(Check check, const Artefacts& artefacts = {}) {
  constexpr std::array<uint64_t, 2> kSeeds{3, 11};
  for_each_body({Pose::T, Pose::A, Pose::Down}, kSeeds, artefacts, check);
}

// Fraction of the generator's labelled vertices that the pipeline labels alike.
double label_agreement(const SyntheticBody& body, const ExtractResult& r) {
  size_t agree = 0, counted = 0;
  for (size_t v = 0; v < body.vertex_part.size(); ++v) {
    if (body.vertex_part[v] == kNoPart) continue;
    ++counted;
    agree += body.vertex_part[v] == r.segmentation.vertex_part[v];
  }
  return static_cast<double>(agree) / static_cast<double>(counted);
}

// Clean bodies of seeds 300-309 in each of `poses`, for the arm joints' placement.
template <typename Check>
void for_each_arms_body(std::initializer_list<Pose> poses, Check check) {
  constexpr std::array<uint64_t, 10> kSeeds{300, 301, 302, 303, 304, 305, 306, 307, 308, 309};
  for_each_body(poses, kSeeds, {}, [&](Pose, uint64_t, const SyntheticBody& body, const ExtractResult& r) {
    check(body, r);
  });
}

TEST(Synthetic, HangingArmsShoulderSitsUnderTheTopOfTheShoulder) {
  // The armpit cut of an arm hanging against the flank lies under the axilla; 0.04 of the
  // stature over it put these shoulders 1.0 % of stature low on average, up to 2.5 %. Under
  // the shoulder's top (JointOptions::shoulder_below_top) they lie within 0.46 % of the
  // generator's height, 0.24 % on average (measured 2026-12-25).
  double off = 0;
  int shoulders = 0;
  for_each_arms_body({Pose::Down}, [&](const SyntheticBody& body, const ExtractResult& r) {
    for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder}) {
      const float dz = r.frame.to_canonical(r.joints[j]).z() - r.frame.to_canonical(body.joints[j]).z();
      EXPECT_LT(std::abs(dz), 0.008f * r.frame.stature) << joint_name(j);
      off += std::abs(dz) / r.frame.stature;
      ++shoulders;
    }
  });
  EXPECT_LT(off / shoulders, 0.004);
}

TEST(Synthetic, JointsStayWhereTheSurfaceIsMeshedFiner) {
  // Uneven density alone: two balls of the surface split to 4 and 16 times the triangles,
  // the new vertices on the old flat triangles, so the shape is the same. The skeleton's
  // nodes were their isolines' point means, which a dense patch on one side of a limb
  // pulls toward it: over these 12 bodies the joint that moved most moved 0.69 % of
  // stature on average (30 bodies: 0.93 %, at most 3.79 %, a chest). As moments of the
  // isolines' length (measured 2026-12-25): 0.35 % (30 bodies: 0.34 %, at most 1.36 %).
  Artefacts dense;
  dense.uneven_density = true;
  double sum = 0;
  int bodies = 0;
  for (Pose pose : {Pose::T, Pose::A, Pose::Down})
    for (uint64_t seed : {3u, 5u, 8u, 11u}) {
      const BodyParams params = random_body_params(seed, {.pose = pose});
      GenOptions gen;
      gen.target_triangles = 30000;
      const ExtractResult even = extract_skeleton(generate_body(params, gen).mesh, test::tbb_engine());
      gen.artefacts = dense;
      const ExtractResult uneven = extract_skeleton(generate_body(params, gen).mesh, test::tbb_engine());
      float most = 0;
      for (int j = 0; j < kJointCount; ++j)
        most = std::max(most, (uneven.joints.position[j] - even.joints.position[j]).norm() / even.frame.stature);
      sum += most;
      ++bodies;
    }
  RecordProperty("mean_largest_joint_move", std::to_string(sum / bodies));
  EXPECT_LT(sum / bodies, 0.005);
}

TEST(Synthetic, BentElbowsAndKneesAreFoundInTheBend) {
  // Elbows bent 30 degrees, knees 20. The elbow and the knee were the chain's points
  // nearest to a fraction of the straight line from the shoulder to the wrist (the hip to
  // the ankle), which runs inside the bend, where the chain is at a nearly even distance
  // from it: 36 bodies (seeds 1-12, three poses) had their elbows 2.10 % of stature off on
  // average, their knees 1.47 % (straight limbs: 1.16 and 0.83 %), these 12 1.87 and
  // 1.29 %. Where the chain passes that fraction of the way instead (measured
  // 2026-12-25): 1.13 and 0.98 %, these 12 0.95 and 0.95 %.
  double elbows = 0, knees = 0;
  int bodies = 0;
  for (Pose pose : {Pose::T, Pose::A, Pose::Down})
    for (uint64_t seed : {1u, 2u, 3u, 4u}) {
      BodyParams params = random_body_params(seed, {.pose = pose});
      params.elbow_bend = 30.0f;
      params.knee_bend = 20.0f;
      GenOptions gen;
      gen.target_triangles = 30000;
      const SyntheticBody body = generate_body(params, gen);
      const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
      const auto off = [&](Joint j) { return (r.joints[j] - body.joints[j]).norm() / r.frame.stature; };
      elbows += 0.5f * (off(Joint::LeftElbow) + off(Joint::RightElbow));
      knees += 0.5f * (off(Joint::LeftKnee) + off(Joint::RightKnee));
      ++bodies;
    }
  RecordProperty("mean_elbow_error", std::to_string(elbows / bodies));
  RecordProperty("mean_knee_error", std::to_string(knees / bodies));
  EXPECT_LT(elbows / bodies, 0.015);
  EXPECT_LT(knees / bodies, 0.012);
}

TEST(Synthetic, WristLiesPastTheForearmsNarrowestIsoline) {
  // The forearm's narrowest isoline lies short of the wrist joint. With the wrist placed
  // 0.01 of stature past it (JointOptions::wrist_past_narrowest), these arms-down and
  // A-pose wrists lie 0.89 % of stature from the generator's on average, 4.5 % at most
  // (measured 2026-12-25; at the isoline itself: 1.8 % on average).
  double sum = 0;
  int wrists = 0;
  for_each_arms_body({Pose::Down, Pose::A}, [&](const SyntheticBody& body, const ExtractResult& r) {
    for (Joint j : {Joint::LeftWrist, Joint::RightWrist}) {
      sum += (r.joints[j] - body.joints[j]).norm() / r.frame.stature;
      ++wrists;
    }
  });
  EXPECT_LT(sum / wrists, 0.013);
}

TEST(Synthetic, LabelsAgreeWithTheGenerator) {
  for_each_pose_body([](Pose pose, uint64_t seed, const SyntheticBody& body, const ExtractResult& r) {
    const double fraction = label_agreement(body, r);
    // The segmentation issue asks for 97 %. The generator gives the deltoid to the arm and
    // the buttocks to the leg (flesh of the nearest primitive); the paper's planar cuts
    // leave both to the torso (87-90 %), and algo/limb_flesh moves the boundaries to
    // capsules around the limbs' own axes: measured 2026-12-13 on these six 97.9-98.7 %,
    // on 30 more (seeds 100-109, three poses) 95.9-99.1 %, mean 98.1 % (the lowest: A-poses
    // with arms raised past 50 degrees, whose shoulders sat 2-4 % of stature lateral).
    // With those arms' shoulder boundary from the lateral sweep (2026-12-24): these six
    // 97.9-98.9 %, the 30 97.1-99.1 %, mean 98.3 %.
    EXPECT_GE(fraction, 0.97) << "pose " << static_cast<int>(pose) << " seed " << seed;
    RecordProperty("labels_pose" + std::to_string(static_cast<int>(pose)) + "_seed" + std::to_string(seed),
                   std::to_string(fraction));
  });
}

TEST(Synthetic, LabelsAgreeWithTheGeneratorUnderEachArtefact) {
  // One artefact at a time, 97 % on average over the six bodies. Measured 2026-12-13: means
  // noise 98.1, holes 98.1, specks 98.3, uneven density 97.9, clothes shells 97.8, skirt
  // 98.3 %; the lowest body 95.6 % (a densely meshed ball over one hip, where the
  // generator's leg and our capsule disagree by a band).
  using Flag = bool Artefacts::*;
  for (Flag flag : {&Artefacts::noise, &Artefacts::holes, &Artefacts::specks, &Artefacts::uneven_density,
                    &Artefacts::shells, &Artefacts::skirt}) {
    Artefacts artefacts;
    artefacts.*flag = true;
    SCOPED_TRACE(to_string(artefacts));
    double sum = 0;
    int bodies = 0;
    for_each_pose_body(
        [&](Pose, uint64_t, const SyntheticBody& body, const ExtractResult& r) {
          const double fraction = label_agreement(body, r);
          EXPECT_GE(fraction, 0.95);
          sum += fraction;
          ++bodies;
        },
        artefacts);
    EXPECT_GE(sum / bodies, 0.97);
  }
}

TEST(Synthetic, LabelsAgreeWithTheGeneratorUnderArtefacts) {
  // Every artefact at once but duplicated vertices (triangle soup: the loader welds it, and
  // these bodies skip the loader). Measured 2026-12-13: on these six 96.3-98.3 % (mean
  // 97.4 %); over 12 bodies (seeds 3, 5, 8, 11) mean 97.5 %, the lowest 94.6 %; on
  // 2026-12-25 (session 21) these six 95.5-98.8 % (mean 97.3 %). What is
  // left follows joint conventions (our hips, as high over the crotch as MakeHuman's rigs
  // put them, sit 1.1-1.3 % of stature below the generator's) and dense patches over a
  // hip, which multiply a band of disagreement by their vertex count (by area the lowest
  // body of the 12 agrees 97.9 %).
  Artefacts artefacts = Artefacts::all();
  artefacts.duplicate_vertices = false;
  double sum = 0;
  int bodies = 0;
  for_each_pose_body(
      [&](Pose pose, uint64_t seed, const SyntheticBody& body, const ExtractResult& r) {
        const double fraction = label_agreement(body, r);
        EXPECT_GE(fraction, 0.95) << "pose " << static_cast<int>(pose) << " seed " << seed;
        sum += fraction;
        ++bodies;
      },
      artefacts);
  EXPECT_GE(sum / bodies, 0.97);
}

TEST(Synthetic, RaisedArmsTakeTheLateralShoulderBoundary) {
  // A-poses with the arms held 52-74 degrees out from hanging: cut at the armpit, these
  // shoulders sat 3.7-5.5 % of stature lateral of the generator's and their deltoids went
  // to the torso (95.9-96.6 % of vertices labelled alike). Measured 2026-12-24 with the
  // lateral sweep's shoulder boundary: shoulders 0.8-1.6 %, labels 97.6-98.7 %.
  for (uint64_t seed : {101u, 103u, 104u}) {
    GenOptions gen;
    gen.target_triangles = 30000;
    const SyntheticBody body = generate_body(random_body_params(seed, RandomBodyOptions{.pose = Pose::A}), gen);
    const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
    SCOPED_TRACE("seed " + std::to_string(seed));
    for (int side : {0, 1}) {
      EXPECT_EQ(r.segmentation.arm_method[side], ArmMethod::Raised);
      EXPECT_GT(r.segmentation.arm_degrees[side], SegmentationOptions{}.raised_arm_degrees);
    }
    for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.025f * r.frame.stature) << joint_name(j);
    EXPECT_GE(label_agreement(body, r), 0.97);
  }
}

TEST(Synthetic, RaisedArmRefusesABoundaryPastItsArmpitCrease) {
  // Body 31 of `gen --count 100 --tris 30000 --random-frame --artefacts all --artefact-prob
  // 0.5 --traits 0.5 --cartoon --seed 9001` (holes, noise, uneven density, duplicated
  // vertices), arms 56-57 degrees out: the right arm's lateral sweep stopped at its hand,
  // 28 % of stature out, far beyond the armpit crease, and the shoulder went there (17 %
  // of the score's diagonal off). That boundary is refused; the arms are held alike, so
  // the right takes the left's, reflected (measured 2026-12-24: right shoulder 0.72 % of
  // the diagonal off; with the armpit cut kept instead, 2.43 %).
  ArchiveOptions archive = every_artefact_archive(9001, 100);
  archive.artefact_probability = 0.5f;
  archive.body.cartoon = true;
  archive.body.trait_probability = 0.5f;
  const SyntheticBody body = generate_archive_body(archive, 31);
  Mesh mesh = body.mesh;
  weld_and_clean(mesh, LoadOptions{});  // the duplicated vertices, as the loader does
  const ExtractResult r = extract_skeleton(mesh, test::tbb_engine());
  EXPECT_EQ(r.segmentation.arm_method[0], ArmMethod::Raised);
  EXPECT_EQ(r.segmentation.arm_method[1], ArmMethod::Raised);
  EXPECT_FLOAT_EQ(r.segmentation.shoulder_boundary_x[1], -r.segmentation.shoulder_boundary_x[0]);
  for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder})
    EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.025f * r.frame.stature) << joint_name(j);
}

TEST(Synthetic, MirroredArmsAreCutAlike) {
  // A-poses with every artefact but duplicated vertices whose two arms measure 48.8 / 51.3,
  // 50.2 / 49.9 and 50.5 / 49.7 degrees out: one arm was cut at the armpit, the other at
  // the lateral shoulder boundary (raised_arm_degrees 50), and the skeleton came out
  // lopsided. Slants within kMirroredArmsDegrees of each other decide together.
  GenOptions gen;
  gen.target_triangles = 30000;
  gen.artefacts = Artefacts::all();
  gen.artefacts.duplicate_vertices = false;
  for (uint64_t seed : {204u, 247u, 248u}) {
    const SyntheticBody body = generate_body(random_body_params(seed, RandomBodyOptions{.pose = Pose::A}), gen);
    const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
    EXPECT_EQ(r.segmentation.arm_method[0], r.segmentation.arm_method[1]) << "seed " << seed;
  }
}

TEST(Synthetic, ArmsTouchingTheBodyAreReadFromWhereTheyPart) {
  // Hands resting on the thighs, elbows on the waist: above the contact the slices kept the
  // arm in the touched part's component. With the hands on the thighs they found no arm,
  // and the lateral sweep put the shoulders 16-34 % of stature off (or left no torso); with
  // the elbows on the waist only the forearm, and the armpit at the elbow put the shoulders
  // 16 % off. Read again with splits (measured 2026-12-24, Down bodies of seeds 1-12, 30k
  // triangles): mean core error 1.22 % of stature with the hands on the thighs, 1.24 % with
  // the elbows on the waist, 1.21 % with the same arms free; labels 95.0-97.7 % (what is
  // left is the pad's flesh between the hand and the hip) and 96.8-99.1 %. With holes, an
  // upper arm born again above a hole at the elbow's contact (seed 3) counts its forearm
  // below the contact as its own: elbows 2.41 -> 1.63 % over seeds 1-12 (free 1.42 %).
  Artefacts holes;
  holes.holes = true;
  for (const Artefacts& artefacts : {Artefacts{}, holes})
    for (Touch touch : {Touch::HandsOnThighs, Touch::ElbowsOnWaist})
      for (uint64_t seed : {3u, 11u}) {
        SCOPED_TRACE(std::string(touch_name(touch)) + " seed " + std::to_string(seed) + " " + to_string(artefacts));
        GenOptions gen;
        gen.target_triangles = 30000;
        gen.artefacts = artefacts;
        const SyntheticBody free = generate_body(random_body_params(seed, {.pose = Pose::Down}), gen);
        const SyntheticBody body = generate_body(random_body_params(seed, {.pose = Pose::Down, .touch = touch}), gen);
        const ExtractResult apart = extract_skeleton(free.mesh, test::tbb_engine());
        const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
        EXPECT_FALSE(warned(apart, "touches the body"));
        EXPECT_TRUE(warned(r, "touches the body"));
        for (int side : {0, 1}) EXPECT_EQ(r.segmentation.arm_method[side], ArmMethod::Vertical);
        for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder, Joint::LeftElbow, Joint::RightElbow,
                        Joint::LeftWrist, Joint::RightWrist})
          EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
        const bool clean = !artefacts.any();
        EXPECT_LT(mean_joint_error(body, r), mean_joint_error(free, apart) + (clean ? 0.003f : 0.006f));
        EXPECT_GE(label_agreement(body, r), clean ? 0.95 : 0.94);
      }
  // Every artefact at once (but duplicated vertices): where a hole right above the elbow's
  // contact takes the upper arm's sections, the arm is born again above it, not split off,
  // and in the sweep with splits it takes the forearm below the contact too (seeds 11 and
  // 12: a shoulder 15-19 % of stature off before), not a crumb of the contact that lived
  // one plane (seed 9: 16.7 %). Elbows on the waist, seeds 1-12: 2.16 -> 1.81 %.
  Artefacts every = Artefacts::all();
  every.duplicate_vertices = false;
  for (uint64_t seed : {9u, 11u, 12u}) {
    SCOPED_TRACE("elbows_on_waist, every artefact, seed " + std::to_string(seed));
    GenOptions gen;
    gen.target_triangles = 30000;
    gen.artefacts = every;
    const SyntheticBody body =
        generate_body(random_body_params(seed, {.pose = Pose::Down, .touch = Touch::ElbowsOnWaist}), gen);
    const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
    EXPECT_TRUE(warned(r, "touches the body"));
    // Measured 2026-12-24: at most 4.6 % (seed 12's shoulders, under every artefact).
    for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder, Joint::LeftWrist, Joint::RightWrist})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.06f * r.frame.stature) << joint_name(j);
  }
}

// How far a body whose legs touch below the crotch may read from the same body with its
// legs apart: its pelvis, hips and knees (of stature), its mean joint error over the free
// body's (of stature), and the least label agreement.
struct LegsTouchingTolerance {
  float joints;
  float excess;
  double labels;
};

// Extracts `body`, whose legs touch below the crotch, and `free`, the same body with its
// legs apart, and checks the touching one against the free one: the warning, the crotch
// source (the inner shell under a skirt), and the tolerance.
void check_legs_touching(const SyntheticBody& body, const SyntheticBody& free, bool skirt,
                         const LegsTouchingTolerance& tolerance) {
  const ExtractResult apart = extract_skeleton(free.mesh, test::tbb_engine());
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  EXPECT_FALSE(warned(apart, "legs touch"));
  EXPECT_TRUE(warned(r, "legs touch"));
  EXPECT_EQ(r.segmentation.crotch_source, skirt ? "inner shell" : "slices");
  for (Joint j : {Joint::Pelvis, Joint::LeftHip, Joint::RightHip, Joint::LeftKnee, Joint::RightKnee})
    EXPECT_LT((r.joints[j] - apart.joints[j]).norm(), tolerance.joints * r.frame.stature) << joint_name(j);
  EXPECT_LT(mean_joint_error(body, r), mean_joint_error(free, apart) + tolerance.excess);
  EXPECT_GE(label_agreement(body, r), tolerance.labels);
}

// The same for body `seed` generated with `touching` (knees_together or thigh_contact) and
// without (both cleared).
void check_legs_touching(uint64_t seed, RandomBodyOptions touching, const Artefacts& artefacts,
                         const LegsTouchingTolerance& tolerance) {
  GenOptions gen;
  gen.target_triangles = 30000;
  gen.artefacts = artefacts;
  RandomBodyOptions apart_options = touching;
  apart_options.knees_together = false;
  apart_options.thigh_contact = 0;
  check_legs_touching(generate_body(random_body_params(seed, touching), gen),
                      generate_body(random_body_params(seed, apart_options), gen), artefacts.skirt, tolerance);
}

// The same for bodies `indices` of archive `apart` generated again with their thighs
// pressed over `thigh_contact` of their length.
void check_thighs_pressed(const ArchiveOptions& apart, float thigh_contact, std::initializer_list<uint32_t> indices,
                          const LegsTouchingTolerance& tolerance) {
  ArchiveOptions pressed = apart;
  pressed.body.thigh_contact = thigh_contact;
  for (uint32_t index : indices) {
    SCOPED_TRACE("body " + std::to_string(index));
    check_legs_touching(generate_archive_body(pressed, index), generate_archive_body(apart, index),
                        apart.gen.artefacts.skirt, tolerance);
  }
}

TEST(Synthetic, KneesTogetherAreReadWhereTheLegsPartAboveThem) {
  // Knees pressed together join the legs there: the crotch was read at the knees (hips
  // 20-26 % of stature off) or the legs lost their labels ("no vertices after labelling");
  // measured 2026-12-24 on seeds 1-12 (mixed poses, 30k triangles): 5 of 12 not extracted,
  // the rest 4.5-5.0 % mean error of all joints. The thighs part again above the knees and
  // meet at the crotch (read by a sweep with splits in session 12, by the sections over the
  // legs' join since session 13, with the same figures): 1.25 % against 1.23 % for the
  // same bodies with their knees apart, labels 98.3 % both. Under a skirt whose hem hangs
  // just above the knees, the thighs part inside it: a skirt's loop round the legs within
  // 0.1 of the stature above their join sends them to the inner shell (seeds 1-8 with a
  // skirt: 4.2 -> 1.27 %, knees apart 1.24 %; with every artefact 1.61 / 1.63 %).
  Artefacts skirt;
  skirt.skirt = true;
  for (const Artefacts& artefacts : {Artefacts{}, skirt})
    for (Pose pose : {Pose::T, Pose::A, Pose::Down})
      for (uint64_t seed : {3u, 11u}) {
        SCOPED_TRACE(std::string(pose_name(pose)) + " seed " + std::to_string(seed) + " " + to_string(artefacts));
        // Against the same body with its knees apart (the pelvis's own convention puts it
        // up to 5 % of stature from the generator's in either). Measured 2026-12-24: at
        // most 1.3 % (the knees, whose shape the pad changes).
        check_legs_touching(seed, {.pose = pose, .knees_together = true}, artefacts,
                            {.joints = 0.02f, .excess = 0.003f, .labels = 0.97});
      }
}

TEST(Synthetic, ThighsPressedTogetherAreReadWhereTheirSectionStopsShowingTwo) {
  // Thighs pressed together from the knees up never part (or part again more than 0.1 of
  // the stature above the knees): the crotch was read at the knees, with no warning.
  // Measured 2026-12-24 on seeds 1-12 (mixed poses, 30k triangles), mean error of all
  // joints: pressed over the whole thigh 4.66 %, over its lower 0.3 three bodies not
  // extracted ("no vertices after labelling"), the rest 1.2-5.1 %; 1.23 % with the thighs
  // apart. Above the join the section is two lobes whose front and back dip between them,
  // and the dip deepens again into the crotch: read there, 1.52 % (whole thigh) and 1.29 %
  // (lower 0.3), labels 97.3 / 97.7 % (98.3 % apart). Under a skirt the pressed thighs are
  // one loop inside its loop, which sends them to the inner shell (1.53 %). On these
  // bodies: pelvis, hips and knees at most 2.3 % of stature from the same body's with its
  // thighs apart, mean error at most 0.34 % above it, labels 96.3 % or more (with every
  // artefact 0.63 % and 94.9 %).
  Artefacts skirt;
  skirt.skirt = true;
  for (const auto& [contact, artefacts] :
       {std::pair{1.0f, Artefacts{}}, std::pair{1.0f, skirt}, std::pair{0.3f, Artefacts{}}})
    for (Pose pose : {Pose::T, Pose::A, Pose::Down})
      for (uint64_t seed : {3u, 11u}) {
        SCOPED_TRACE(std::string(pose_name(pose)) + " seed " + std::to_string(seed) + " contact " +
                     std::to_string(contact) + " " + to_string(artefacts));
        check_legs_touching(seed, {.pose = pose, .thigh_contact = contact}, artefacts,
                            {.joints = 0.03f, .excess = 0.005f, .labels = 0.95});
      }
  // Every artefact at once but duplicated vertices (the loader welds those). Seed 10's hole
  // at the crotch tears the planes where the dip deepens: 4.9 % of stature before such a
  // torn stretch was read as the crotch, 1.7 % now.
  Artefacts every = Artefacts::all();
  every.duplicate_vertices = false;
  RandomBodyOptions mixed;
  mixed.thigh_contact = 1.0f;
  for (uint64_t seed : {3u, 10u, 11u}) {
    SCOPED_TRACE("every artefact, seed " + std::to_string(seed));
    check_legs_touching(seed, mixed, every, {.joints = 0.03f, .excess = 0.01f, .labels = 0.94});
  }
}

TEST(Synthetic, ShortLegsTouchingBelowTheCrotchAreReadWhereTheThighsPart) {
  // A cartoon's legs can be a third of its stature (the hip joints at 0.31-0.34): knees
  // and thighs are shorter, and the thighs part over their knees' contact and meet at the
  // crotch within 0.1 of the stature. The knees' own dip was skipped over that fixed
  // reach, and the crotch read at the knees (the legs' join, below the plausible 20 %):
  // measured 2026-12-24 on the first ten cartoon seeds with legs of 0.36 or less, mean
  // error of all joints, legs apart 1.55 %, knees together 4.78 %, thighs pressed over
  // their whole length 5.85 %, over half 2.00 %. The reach now scales with the legs' join:
  // 1.59, 2.12 and 1.65 % (one whole-thigh body of the ten still read from proportions).
  // The labels' floor is the free bodies': a cartoon's thick thighs blend into its pelvis,
  // and seed 76 with its legs apart agrees on 91.7 % (seeds 10 and 41: 96-98 %).
  for (uint64_t seed : {10u, 41u, 76u}) {
    RandomBodyOptions cartoon;
    cartoon.cartoon = true;
    ASSERT_LE(random_body_params(seed, cartoon).legs, 0.36f) << "seed " << seed;
    RandomBodyOptions knees = cartoon, half = cartoon, whole = cartoon;
    knees.knees_together = true;
    half.thigh_contact = 0.5f;
    whole.thigh_contact = 1.0f;
    for (const RandomBodyOptions& touching : {knees, half, whole}) {
      SCOPED_TRACE("seed " + std::to_string(seed) + (touching.knees_together ? " knees" : " contact ") +
                   (touching.knees_together ? "" : std::to_string(touching.thigh_contact)));
      check_legs_touching(seed, touching, Artefacts{}, {.joints = 0.03f, .excess = 0.005f, .labels = 0.9});
    }
  }
}

TEST(Synthetic, ThighsPressedTooTightToDipAreReadWhereTheyPart) {
  // Thighs pressed over their lower 0.4 with every trait (legs nearly together among
  // them) can fill the groove between them: over 4-8 planes below where they part the
  // section dips less than 0.3 % of the stature, which ended the run of two-thigh sections
  // 5 planes over the join, too short, and the crotch was read at the knees (27 % of the
  // stature, inside the plausible 20-70 %, so nothing objected). The archive below (40
  // bodies): 1.42 % mean core, worst 5.33 %, three bodies 4.7-5.3 % (hips 13-16 % of the
  // diagonal off). The run now goes on over such shallow planes where a deeper plane or
  // one parted into two thighs follows within 0.1 of the stature: 1.12 %, worst 1.50 %,
  // those three 0.90-1.06 %. Measured 2026-12-24.
  ArchiveOptions archive = archive_40(94);
  archive.body.trait_probability = 1.0f;
  archive.body.touch = Touch::HandsOnThighs;
  check_thighs_pressed(archive, 0.4f, {5u, 21u, 34u}, {.joints = 0.03f, .excess = 0.005f, .labels = 0.95});
}

TEST(Synthetic, ThighsPressedTightUnderASkirtAreFoundInsideIt) {
  // A skirt over thighs pressed together over 0.7 of their length (A-pose, a ponytail,
  // holes and noise). Pressed tight, their groove dips 0.1-0.2 % of the stature inside the
  // skirt's loop, under the 0.3 % that the garment verdict asked of it (body 0), or one
  // plane of the run of two-thigh sections does (body 22, noise): the skirt was not seen,
  // or the run ended, and the crotch was read at the knees (5.4 % mean core of the
  // diagonal, the archive 1.39 % with both). The verdict now takes any dip between the
  // legs, and a shallow plane stays in the run when a deeper or parted one follows within
  // 0.1 of the stature: 0.96 and 1.07 %, the archive 1.17 %. Measured 2026-12-25.
  ArchiveOptions archive = archive_40(98);
  archive.body.pose = Pose::A;
  archive.body.trait_probability = 0.5f;
  archive.body.hair = Hair::Ponytail;
  archive.gen.artefacts = parse_artefacts("skirt,holes,noise");
  check_thighs_pressed(archive, 0.7f, {0u, 22u}, {.joints = 0.03f, .excess = 0.005f, .labels = 0.95});
}

TEST(Synthetic, UpperArmPressedToTheChestTakesItsTwinsArmpit) {
  // Arms hanging with the elbows on the waist, where the chest's section is torn (clothing
  // shells, holes): one upper arm stayed in the trunk's section down to the elbow, no plane
  // cut it off, and its armpit was read at the elbow, 0.13 of the stature below its
  // twin's: that shoulder 11-16 % of the stature low. Mirrored hanging arms leave the trunk
  // at one height (measured over 614 bodies: at most 0.04 apart); the lower armpit takes
  // its twin's.
  for (const auto& [archive, index] :
       {std::pair{elbows_on_waist_every_artefact(79, 0.5f), 10u}, std::pair{elbows_on_waist_archive(), 7u}}) {
    const ExtractResult r =
        expect_joints_within(archive, index, {Joint::LeftShoulder, Joint::RightShoulder}, 0.05f).result;
    EXPECT_NEAR(r.segmentation.armpit_z[0], r.segmentation.armpit_z[1], 0.01f * r.frame.stature)
        << body_name(archive, index);
  }
}

TEST(Synthetic, ClothingShellsOverTheChestAreNoUpperArmsPressedToIt) {
  // Arms hanging with the elbows on the waist and clothing shells: where the shirt and the
  // sleeves overlap, each plane holds two near copies of the trunk's arcs, whose ends lie
  // side by side. The gap closing joined each arc to its copy (a hairpin, a sliver of no
  // area), so the trunk's section vanished for a few planes above the elbows; the arms'
  // sections ran into the trunk's there, no plane cut the upper arms off, and both armpits
  // were read at the elbows: shoulders 10-15 % of the stature low. The bridge that
  // continues both arcs is now taken first.
  ArchiveOptions archive = elbows_on_waist_every_artefact(174, 0.6f);  // and --traits 1
  archive.body.trait_probability = 1.0f;
  for (const auto& [options, index] :
       {std::pair{archive, 3u}, std::pair{archive, 12u}, std::pair{archive, 13u}, std::pair{elbows_on_waist_archive(), 1u}})
    expect_joints_within(options, index, {Joint::LeftShoulder, Joint::RightShoulder, Joint::Chest}, 0.05f);
}

TEST(Synthetic, ForearmBelowAnElbowOnTheWaistIsFoundUnderAHole) {
  // Elbows on the waist, inside a skirt, under clothing shells: the forearm's section on
  // the plane below the elbow's contact is empty (a hole; the sweep bridges over it). The
  // forearm was looked for on that plane only, so the upper arm above the contact had no
  // piece below it, was too short for an arm, and the forearm alone was taken: the
  // shoulder on the forearm's axis, 7 % of the stature off. Its last section is now read
  // where it has one.
  ArchiveOptions archive = elbows_on_waist_every_artefact(184, 0.5f);  // and the options below
  archive.body.trait_probability = 0.8f;
  archive.body.knees_together = true;
  archive.body.hair = Hair::Ponytail;
  expect_joints_within(archive, 32, {Joint::LeftShoulder, Joint::LeftElbow, Joint::RightShoulder, Joint::RightElbow},
                       0.04f);
}

TEST(Synthetic, ChestTornOverPartedThighsIsNoSecondPairOfThighs) {
  // Knees together, elbows on the waist, clothing shells: over the thighs, parted from the
  // knees up to a hole at the crotch, the clothing shells and the elbows' contact tear the
  // chest's section on a few planes (60-65 % of the stature), and one of them came apart
  // into two scraps each over half a shin's section. That plane counted as the thighs
  // parted, confirmed the pelvis's fading dip below it, and the crotch was read there, at
  // 65 % of the stature (pelvis 17 % of it off). Thighs thicken up to the crotch: a parted
  // plane's sides must now be at least half those of the parted planes below it.
  const SyntheticBody body = generate_archive_body(elbows_on_waist_archive(), 7);
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  EXPECT_TRUE(warned(r, "legs touch"));
  for (Joint j : {Joint::Pelvis, Joint::LeftHip, Joint::RightHip, Joint::LeftKnee, Joint::RightKnee})
    EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.05f * r.frame.stature) << joint_name(j);
}

TEST(Synthetic, ShortPressedThighsWithAHoleAtTheCrotchAreReadInIt) {
  // Cartoons with legs of 0.30-0.32 of their stature, thighs pressed together from the
  // knees up and a hole at the crotch: the knees' dip fades all the way up such short
  // thighs, so no deeper dip marks the crotch; the run of two-thigh sections ends in the
  // hole's torn planes, over which only the pelvis's faint dip goes on. The crotch was read
  // at the knees, below the plausible 20 %, and placed by proportions (hips 13-15 % of the
  // stature off). A run that ends in a torn stretch with the groove still pressed below
  // it now reads the crotch in the hole. On others the pelvis's dip over the hole stayed
  // over kPressedDip for 1-7 planes, so the run went on past the hole (hips 10-13 % off):
  // such a fading tail may follow the hole now. One under a skirt (archive 194, read
  // inside it), one with its hands on its thighs (archive 81), one with holes alone
  // (archive 200).
  ArchiveOptions holes = archive_40(200);
  holes.body.cartoon = true;
  holes.body.trait_probability = 0.5f;
  holes.body.thigh_contact = 0.5f;
  holes.gen.artefacts = parse_artefacts("holes");
  ArchiveOptions skirted = archive_40(194);
  skirted.gen.target_triangles = 60000;
  skirted.body.trait_probability = 0.7f;
  skirted.body.thigh_contact = 0.5f;
  skirted.artefact_probability = 0.7f;
  ArchiveOptions t_poses = archive_40(170);
  t_poses.body.pose = Pose::T;
  t_poses.body.trait_probability = 0.8f;
  t_poses.body.thigh_contact = 0.5f;
  t_poses.artefact_probability = 0.6f;
  ArchiveOptions hands = archive_40(81);
  hands.body.trait_probability = 0.5f;
  hands.body.touch = Touch::HandsOnThighs;
  hands.body.thigh_contact = 0.6f;
  hands.artefact_probability = 0.5f;
  for (ArchiveOptions* archive : {&t_poses, &hands, &skirted}) {
    archive->body.cartoon = true;
    archive->body.hair = archive == &skirted ? Hair::None : Hair::Pigtails;
    archive->gen.artefacts = Artefacts::all();
  }
  for (const auto& [archive, index] : {std::pair{t_poses, 35u}, std::pair{hands, 0u}, std::pair{skirted, 36u},
                                       std::pair{hands, 19u}, std::pair{holes, 38u}}) {
    SCOPED_TRACE(body_name(archive, index));
    const auto [body, r] = extract_welded(archive, index);
    EXPECT_NE(r.segmentation.crotch_source, "proportions");
    for (Joint j : {Joint::LeftHip, Joint::RightHip})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
    // The pelvis: measured 2026-12-25 3.5-4.9 % of the stature off on these five.
    EXPECT_LT((r.joints[Joint::Pelvis] - body.joints[Joint::Pelvis]).norm(), 0.05f * r.frame.stature);
  }
}

TEST(Synthetic, KneesAndThighsPressedUnderASkirtAreFoundInsideIt) {
  // Knees together and thighs pressed over their whole length under a skirt whose hem
  // hangs below the crotch (A-poses, every trait): the legs join at the knees and their
  // one section runs up to the hem, where the crotch was read (36.5-37.5 % of the stature;
  // pelvis 11 %, hips 9 % of it off). The garment verdict measured the legs on the plane
  // below that crotch, which holds both in one section: their centres coincided, and the
  // thighs inside the skirt showed no dip. It measures them below their join now.
  const ArchiveOptions archive = pressed_a_poses_archive();
  for (uint32_t index : {13u, 38u}) {
    SCOPED_TRACE("body " + std::to_string(index));
    const auto [body, r] = extract_welded(archive, index);
    EXPECT_EQ(r.segmentation.crotch_source, "inner shell");
    for (Joint j : {Joint::LeftHip, Joint::RightHip})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
    EXPECT_LT(mean_joint_error(body, r), 0.02f);
  }
}

TEST(Synthetic, LegsEmptiedJustBelowTheirJoinInsideASkirtAreMeasuredLower) {
  // A T-pose with its knees together and its thighs pressed, under a skirt and clothing
  // shells: inside the skirt one leg has no section on the plane below the knees' join
  // (the sweep bridges over it), so the legs were measured as nothing there. The thighs
  // over the join showed no dip, the crotch was read at the knees (26 % of the stature)
  // and the right leg got no vertex: "not a standing humanoid". The legs are measured on
  // the nearest plane below the join that holds both now.
  ArchiveOptions archive = archive_40(202);
  archive.body.cartoon = true;
  archive.body.trait_probability = 0.7f;
  archive.body.thigh_contact = 0.3f;
  archive.body.knees_together = true;
  archive.gen.artefacts = parse_artefacts("holes,skirt,shells,noise");
  const auto [body, r] = extract_welded(archive, 39);
  EXPECT_EQ(r.segmentation.crotch_source, "inner shell");
  for (Joint j : {Joint::Pelvis, Joint::LeftHip, Joint::RightHip})
    EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
  EXPECT_LT(mean_joint_error(body, r), 0.02f);
}

TEST(Synthetic, ArmHeldBelowHorizontalKeepsItsHandBeyondTheShoulderBoundary) {
  // A-poses with the arms held out so far that the horizontal slices cut no arm off (the
  // hand less than min_arm_length below the armpit) take the lateral sweep's boundary, as a
  // T-pose does, and beyond it the arm down to just under its underside at the boundary.
  // These arms slope down to the hand, which hung below that and went to the torso: the
  // wrist or the hand 5-9 % of the stature off, or (a hand in a shell of its own) the
  // torso's skeleton running out to it and the chest on it, 26 % off. Beyond the boundary
  // the arm reaches down to its underside on each lateral plane out to there now.
  const ArchiveOptions a_poses = pressed_a_poses_archive();
  ArchiveOptions cartoons = archive_40(196);
  cartoons.body.pose = Pose::A;
  cartoons.body.cartoon = true;
  cartoons.body.knees_together = true;
  cartoons.body.trait_probability = 1.0f;
  cartoons.gen.artefacts = Artefacts::all();
  for (const auto& [archive, index] : {std::pair{a_poses, 2u}, std::pair{cartoons, 20u}, std::pair{cartoons, 25u},
                                       std::pair{cartoons, 28u}}) {
    SCOPED_TRACE(body_name(archive, index));
    const auto [body, r] = extract_welded(archive, index);
    EXPECT_TRUE(r.segmentation.arm_method[0] == ArmMethod::Lateral || r.segmentation.arm_method[1] == ArmMethod::Lateral);
    // Measured 2026-12-25: wrists and hands 0.1-3.3 %, chests 2.4-3.9 % of the stature;
    // with the wrist past the forearm's narrowest isoline (JointOptions::
    // wrist_past_narrowest), hands 0.3-2.9 %, wrists 0.2-0.9 % but on body 25, a cartoon
    // whose narrowest isoline lay past its wrist already (3.7 and 4.3 %).
    for (Joint j : {Joint::LeftHand, Joint::RightHand})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
    for (Joint j : {Joint::LeftWrist, Joint::RightWrist})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.05f * r.frame.stature) << joint_name(j);
    EXPECT_LT((r.joints[Joint::Chest] - body.joints[Joint::Chest]).norm(), 0.05f * r.frame.stature);
  }
}

TEST(Synthetic, ShortPressedThighsInsideASkirtNeedNoAdultsRun) {
  // A cartoon A-pose with legs of 0.30 of its stature, knees together and thighs pressed
  // over most of their length under a skirt: inside it the two-thigh sections ran 10
  // planes from the knees' join (16 % of the stature) to a hole at the crotch, under the
  // 12 an adult's run needs, so the join was read as the crotch and, below the plausible
  // 20 %, the hips came from proportions (17 % off). Inside the skirt, where no hem ends a
  // run, the run scales with the legs.
  ArchiveOptions archive = archive_40(214);
  archive.body.cartoon = true;
  archive.body.knees_together = true;
  archive.body.thigh_contact = 0.8f;
  archive.body.trait_probability = 0.6f;
  archive.gen.artefacts = parse_artefacts("holes,skirt,noise");
  const auto [body, r] = extract_welded(archive, 18);
  EXPECT_EQ(r.segmentation.crotch_source, "inner shell");
  for (Joint j : {Joint::LeftHip, Joint::RightHip})
    EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
  EXPECT_LT(mean_joint_error(body, r), 0.025f);  // measured 2026-12-25: 0.021 (0.054 before)
}

TEST(Synthetic, ShortArmsWithTheElbowsOnTheWaistAreReadAboveTheContact) {
  // Cartoons with arms of 0.26-0.34 of their stature, arms down and elbows on the waist:
  // above the contact the upper arms split off the trunk, but the arm from armpit to
  // fingertips spanned under the 0.25 of the stature an arm found only where sections
  // split must (an adult's 0.38), so the armpits were read at the elbows (shoulders 14-17 %
  // off). The span scales with the legs now.
  ArchiveOptions knees = archive_40(217);
  knees.body.pose = Pose::Down;
  knees.body.touch = Touch::ElbowsOnWaist;
  knees.body.cartoon = true;
  knees.body.knees_together = true;
  knees.body.trait_probability = 0.7f;
  knees.gen.artefacts = Artefacts::all();
  knees.artefact_probability = 0.6f;
  ArchiveOptions shells = archive_40(223);
  shells.body.pose = Pose::Down;
  shells.body.touch = Touch::ElbowsOnWaist;
  shells.body.cartoon = true;
  shells.body.trait_probability = 0.6f;
  shells.gen.artefacts = parse_artefacts("shells,holes,noise");
  for (const auto& [archive, index] : {std::pair{knees, 12u}, std::pair{shells, 7u}})
    expect_joints_within(archive, index, {Joint::LeftShoulder, Joint::RightShoulder, Joint::LeftElbow, Joint::RightElbow},
                         0.05f);
}

TEST(Synthetic, FootLiftedOffTheFloorWithAHoleInItsSoleIsASupport) {
  // Arms down, hands on the thighs, a skirt and clothing shells: its right leg is 9 %
  // longer, so the left foot hangs 5 % of the stature off the floor, and a hole in its sole
  // moved its first section higher still. The supports were looked for within 5 % of the
  // floor: one leg, "one cross-section at the floor", the crotch from proportions and the
  // arms taken for a T-pose's (shoulders 28 % off).
  ArchiveOptions archive = archive_40(213);
  archive.body.pose = Pose::Down;
  archive.body.cartoon = true;
  archive.body.touch = Touch::HandsOnThighs;
  archive.body.trait_probability = 0.8f;
  archive.gen.artefacts = parse_artefacts("skirt,shells,holes");
  const auto [body, r] = extract_welded(archive, 27);
  EXPECT_NE(r.segmentation.crotch_source, "proportions");
  for (int side : {0, 1}) EXPECT_EQ(r.segmentation.arm_method[side], ArmMethod::Vertical);
  EXPECT_LT(mean_joint_error(body, r), 0.02f);
}

TEST(Synthetic, HairHangingBehindTheHeadIsNoArm) {
  // A ponytail or pigtails hanging 0.1 of the stature from the back of the head are born
  // below it and join the trunk above the crotch, as an arm does, and later than the arm on
  // their side (in a T-pose, where no arm is cut off, they were the only candidates): they
  // were taken for arms. Measured 2026-12-24 on seeds 1-12 at 30k, mean error of all joints
  // in T / A / down: ponytail 5.0 / 5.1 / 8.5 %, pigtails 15.7 / 6.6 / 2.3 % of stature
  // (1.3 / 1.3 / 1.1 % without hair). Arms are now born off the mirror plane, do not hang
  // from above another candidate's top, and reach kMinArmReach times the cosine of their
  // slant below the armpit (seed 7's T-posed toddler has pigtails a quarter of its big
  // head's height out, beyond the mirror plane's 0.05: 7.8 % without that): ponytail
  // 1.37 / 1.28 / 1.09 %, pigtails 1.36 / 1.30 / 1.15 %.
  for (Hair hair : {Hair::Ponytail, Hair::Pigtails})
    for (Pose pose : {Pose::T, Pose::A, Pose::Down})
      for (uint64_t seed : {3u, 7u}) {
        SCOPED_TRACE(std::string(hair_name(hair)) + " " + std::string(pose_name(pose)) + " seed " +
                     std::to_string(seed));
        GenOptions gen;
        gen.target_triangles = 30000;
        const SyntheticBody bald = generate_body(random_body_params(seed, {.pose = pose}), gen);
        const SyntheticBody body = generate_body(random_body_params(seed, {.pose = pose, .hair = hair}), gen);
        const ExtractResult plain = extract_skeleton(bald.mesh, test::tbb_engine());
        const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
        for (int side : {0, 1}) EXPECT_EQ(r.segmentation.arm_method[side], plain.segmentation.arm_method[side]);
        for (Joint j : {Joint::LeftShoulder, Joint::RightShoulder, Joint::LeftElbow, Joint::RightElbow,
                        Joint::LeftWrist, Joint::RightWrist, Joint::LeftHand, Joint::RightHand})
          EXPECT_LT((r.joints[j] - plain.joints[j]).norm(), 0.02f * r.frame.stature) << joint_name(j);
        EXPECT_LT(mean_joint_error(body, r), mean_joint_error(bald, plain) + 0.003f);
      }
}

TEST(Synthetic, PigtailRestingOnTheShoulderIsNoArmAboveAContact) {
  // A cartoon (head 0.27 of its stature, neck 0.02) whose pigtails hang 0.1 of its stature
  // to rest on its shoulders, arms hanging: each pigtail split off the shoulder as an arm
  // does above a hand resting on a thigh, and the arm below was taken for its piece below
  // the contact. The armpits were read at 82.5 % of the stature, where the pigtails leave
  // the head: neck, chest and shoulders 17-21 % of the stature off. A piece below a contact
  // is now at most twice as thick as the limb above it (this arm: 14 times the pigtail).
  ArchiveOptions archive = archive_40(155);
  archive.body.cartoon = true;
  archive.body.trait_probability = 0.8f;
  archive.body.hair = Hair::Pigtails;
  archive.body.thigh_contact = 0.3f;
  archive.gen.artefacts = Artefacts::all();
  archive.artefact_probability = 0.6f;
  const auto [body, r] = extract_welded(archive, 33);
  for (Joint j : {Joint::Neck, Joint::Chest, Joint::LeftShoulder, Joint::RightShoulder})
    EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
  EXPECT_LT(mean_joint_error(body, r), 0.025f);
}

TEST(Synthetic, HandOnTheThighAtTheLegsJoinStaysOnTheArm) {
  // Hands resting on the thighs at the height where the legs join: the plane there held
  // the legs, the hips and both hands in one region, labelled the right leg until the
  // legs were split at the mirror plane, and the left hand's contact, read before that
  // split, takes only from its own side's leg. The left leg's part took in the hand, its
  // skeleton ran across to it, and the left hip was placed beside the wrist (10.8-15.3 %
  // of stature off, the pelvis 4.6-7.8 %). The legs are now split first.
  ArchiveOptions hanging = archive_40(154);
  hanging.body.pose = Pose::Down;
  hanging.body.cartoon = true;
  hanging.body.touch = Touch::HandsOnThighs;
  hanging.body.hair = Hair::Ponytail;
  hanging.body.trait_probability = 0.5f;
  hanging.gen.artefacts = parse_artefacts("holes,noise,shells,uneven_density");
  const ArchiveOptions pressed = hands_on_pressed_thighs_archive();
  for (const auto& [archive, index] : {std::pair{hanging, 33u}, std::pair{pressed, 24u}, std::pair{pressed, 29u}}) {
    SCOPED_TRACE(body_name(archive, index));
    const SyntheticBody body = generate_archive_body(archive, index);
    const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
    EXPECT_TRUE(warned(r, "touches the body"));
    for (Joint j : {Joint::Pelvis, Joint::LeftHip, Joint::RightHip})
      EXPECT_LT((r.joints[j] - body.joints[j]).norm(), 0.04f * r.frame.stature) << joint_name(j);
    EXPECT_GE(label_agreement(body, r), 0.94);
  }
}

TEST(Synthetic, DebugOutputsHoldTheLabelsAndTheSliceProfile) {
  // `extract --debug`: labels.ply carries every vertex's part (and its colour), and
  // slice_profile.json the loop counts and region areas of every plane and the critical
  // heights, as the segmentation has them.
  GenOptions gen;
  gen.target_triangles = 20000;
  const SyntheticBody body = generate_body(random_body_params(104, RandomBodyOptions{.pose = Pose::A}), gen);
  const ExtractResult r = extract_skeleton(body.mesh, test::tbb_engine());
  const fs::path dir = fs::temp_directory_path() / ("bodyskel_debug_" + std::to_string(::getpid()));
  OutputOptions out;
  out.glb = out.dae = out.bvh = out.svg = false;
  out.debug = true;
  write_outputs(dir.string(), body.mesh, r, out);

  std::ifstream ply(dir / "labels.ply", std::ios::binary);
  std::string line, header;
  while (std::getline(ply, line) && line != "end_header") header += line + "\n";
  EXPECT_NE(header.find("element vertex " + std::to_string(body.mesh.vertex_count()) + "\n"), std::string::npos);
  EXPECT_NE(header.find("property uchar part\n"), std::string::npos);
  size_t same = 0;
  for (uint32_t v = 0; v < body.mesh.vertex_count(); ++v) {
    char record[16];  // x y z, red green blue, part
    ply.read(record, sizeof record);
    same += static_cast<uint8_t>(record[15]) == r.segmentation.vertex_part[v];
  }
  EXPECT_TRUE(ply.good());
  EXPECT_EQ(same, body.mesh.vertex_count());

  std::ifstream json_file(dir / "slice_profile.json");
  const nlohmann::json profile = nlohmann::json::parse(json_file, nullptr, false);
  ASSERT_FALSE(profile.is_discarded());
  EXPECT_FLOAT_EQ(profile["crotch_height"].get<float>(), r.segmentation.crotch_z);
  EXPECT_FLOAT_EQ(profile["armpit_height"]["left"].get<float>(), r.segmentation.armpit_z[0]);
  EXPECT_EQ(profile["arm_method"]["right"], "horizontal slices, raised: lateral slices at the shoulder");
  EXPECT_FLOAT_EQ(profile["arm_degrees"]["right"].get<float>(), r.segmentation.arm_degrees[1]);
  const nlohmann::json& planes = profile["planes"];
  ASSERT_EQ(planes.size(), SegmentationOptions{}.planes);
  for (size_t k = 0; k < planes.size(); ++k) {
    const SlicePlaneStats& stats = r.segmentation.profile[k];
    EXPECT_EQ(planes[k]["loops"].get<int>(), stats.loops) << k;
    EXPECT_EQ(planes[k]["areas"].get<std::vector<float>>(), stats.region_areas) << k;
    EXPECT_GE(stats.loops, stats.regions) << k;
  }
  fs::remove_all(dir);
}

TEST(Synthetic, HipsAboveAHoleAtTheCrotch) {
  // Scan holes (crotch, armpits, a sole, the head top): the sections through the crotch
  // hole tear into arcs that the gap closing joins across the legs, and the sweep joined
  // the legs up to the hole's radius low (hips 2-3 % of stature low). Read at the middle
  // of the torn planes (2026-12-13), the hips over these six bodies were 1.26 % of stature
  // off in height on average; read at their top (2026-12-25), 0.26 %, against 0.93 % for
  // the same bodies without holes (whose clean join plane lies up to a plane over the
  // crotch, the top of a hole's torn planes 0-1 plane over that).
  Artefacts holes;
  holes.holes = true;
  const auto mean_hip_height_error = [](const Artefacts& artefacts) {
    double sum = 0;
    int count = 0;
    for_each_pose_body(
        [&](Pose, uint64_t, const SyntheticBody& body, const ExtractResult& r) {
          for (Joint j : {Joint::LeftHip, Joint::RightHip}) {
            const Vec3 d = r.frame.to_canonical(r.joints[j]) - r.frame.to_canonical(body.joints[j]);
            sum += std::abs(d.z()) / r.frame.stature;
            ++count;
          }
        },
        artefacts);
    return sum / count;
  };
  const double with_holes = mean_hip_height_error(holes), without = mean_hip_height_error({});
  RecordProperty("mean_hip_height_error", std::to_string(with_holes));
  RecordProperty("mean_hip_height_error_without_holes", std::to_string(without));
  EXPECT_LT(with_holes, without + 0.002);
}

float segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const float t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0f, 1.0f);
  return (a + t * ab - p).norm();
}

TEST(Synthetic, CurveSkeletonNodesLieInsideNearTheBones) {
  for_each_pose_body([](Pose pose, uint64_t seed, const SyntheticBody& body, const ExtractResult& r) {
    const Mesh canonical = canonical_copy(body.mesh, r.frame);
    const TriangleBvh bvh(canonical);
    const InsideTest inside(canonical, bvh);
    double sum = 0;
    int nodes = 0, outside = 0;
    for (const PartSkeleton& part : r.skeleton.parts)
      for (size_t i = 0, axis = part.axis_count(); i < axis; ++i) {
        const SkeletonNode& node = part.nodes[i];
        float nearest = std::numeric_limits<float>::infinity();
        for (int j = 0; j < kJointCount; ++j)
          if (const auto parent = joint_parent(static_cast<Joint>(j)))
            nearest = std::min(nearest, segment_distance(node.position, r.frame.to_canonical(body.joints[*parent]),
                                                         r.frame.to_canonical(body.joints[static_cast<Joint>(j)])));
        sum += nearest;
        ++nodes;
        outside += !inside.inside(node.position);
      }
    EXPECT_EQ(outside, 0) << "pose " << static_cast<int>(pose) << " seed " << seed;
    // The curve-skeleton issue asks for under 1 % of stature; measured 2026-12-12 over the
    // axis nodes: 0.69-0.87 % in every pose.
    EXPECT_LT(sum / nodes / r.frame.stature, 0.01)
        << "pose " << static_cast<int>(pose) << " seed " << seed;
  });
}

}  // namespace
}  // namespace bodyskel
