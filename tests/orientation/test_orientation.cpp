// find_body_frame on real models in every axis-aligned orientation, units and position,
// under arbitrary yaw, with overrides; and what it does with a sphere.
#include "algo/orientation.h"
#include "algo/segmentation.h"
#include "core/error.h"
#include "cross_sections/test_shapes.h"
#include "io/mesh_io.h"
#include "support/rotations.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

namespace bodyskel {
namespace {

// Each model's frame in its own file (datasets README, joints_gt.json "frame"), and the
// factors that take its units to metres and to millimetres.
struct Model {
  const char* name;
  Vec3 up, forward, left;
  float to_m, to_mm;
};

const Model kModels[] = {
    {"mh_male", Vec3::UnitY(), Vec3::UnitZ(), Vec3::UnitX(), 0.1f, 100.0f},          // decimetres
    {"ninja", Vec3::UnitY(), -Vec3::UnitZ(), -Vec3::UnitX(), 0.01f, 10.0f},          // ~192 tall: as cm
    {"cesiumman", Vec3::UnitZ(), Vec3::UnitX(), Vec3::UnitY(), 1.0f, 1000.0f},       // metres
};

std::string model_path(const Model& m) {
  return std::string(BODYSKEL_SHARED_DIR) + "/datasets/real/" + m.name + "/mesh.obj";
}

// Loaded once per process.
const Mesh* load(const Model& m) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<Mesh>> cache;
  std::lock_guard lock(mutex);
  auto it = cache.find(m.name);
  if (it == cache.end()) {
    std::unique_ptr<Mesh> mesh;
    if (std::filesystem::exists(model_path(m))) mesh = std::make_unique<Mesh>(load_mesh(model_path(m)));
    it = cache.emplace(m.name, std::move(mesh)).first;
  }
  return it->second.get();
}

const LevelSetEngine& tbb_engine() {
  static const auto engine = make_tbb_level_sets();
  return *engine;
}

// The 24 rotations that map coordinate axes onto coordinate axes: signed permutation
// matrices with determinant +1.
std::vector<Eigen::Matrix3f> axis_rotations() {
  std::vector<Eigen::Matrix3f> out;
  const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  for (const auto& p : perms)
    for (int signs = 0; signs < 8; ++signs) {
      Eigen::Matrix3f r = Eigen::Matrix3f::Zero();
      for (int i = 0; i < 3; ++i) r(i, p[i]) = (signs >> i & 1) ? -1.0f : 1.0f;
      if (r.determinant() > 0) out.push_back(r);
    }
  return out;
}

// p -> scale * rotation * p + offset.
Mesh transformed(const Mesh& mesh, const Eigen::Matrix3f& rotation, float scale, const Vec3& offset) {
  Mesh out = mesh;
  for (Vec3& p : out.positions) p = scale * (rotation * p) + offset;
  return out;
}

float extent_along(const Mesh& mesh, const Vec3& dir) {
  float lo = INFINITY, hi = -INFINITY;
  for (const Vec3& p : mesh.positions) lo = std::min(lo, dir.dot(p)), hi = std::max(hi, dir.dot(p));
  return hi - lo;
}

void expect_proper_frame(const BodyFrame& f) {
  EXPECT_TRUE((f.rotation * f.rotation.transpose()).isIdentity(1e-5f));
  EXPECT_NEAR(f.rotation.determinant(), 1.0f, 1e-5f);
  EXPECT_TRUE(f.rotation.row(0).transpose().isApprox(-f.left, 1e-5f));
  EXPECT_TRUE(f.rotation.row(1).transpose().isApprox(f.forward, 1e-5f));
  const Vec3 up = f.rotation.row(2).transpose();
  EXPECT_TRUE(f.left.isApprox(up.cross(f.forward), 1e-5f));
  // frame.up: the input axis nearest to up (up itself unless tilted, rolled or floored).
  Eigen::Index nearest;
  up.cwiseAbs().maxCoeff(&nearest);
  EXPECT_EQ(f.up, (SignedAxis{static_cast<Axis>(nearest), up[nearest] > 0 ? 1 : -1}));
  const bool turned = f.up_source.find("tilted") != std::string::npos ||
                      f.up_source.find("rolled") != std::string::npos || f.up_source.find("floor") != std::string::npos;
  if (!turned) {
    EXPECT_TRUE(up.isApprox(f.up.vector(), 1e-5f));
  }
}

class AxisAligned : public ::testing::TestWithParam<std::tuple<int, int>> {};

TEST_P(AxisAligned, FindsTheRotatedFrameInAnyUnitsAndPlace) {
  const auto [model_index, rotation_index] = GetParam();
  const Model& model = kModels[model_index];
  const Mesh* original = load(model);
  if (!original) GTEST_SKIP() << model_path(model) << " not found";
  const Eigen::Matrix3f rot = axis_rotations()[rotation_index];
  // Alternate metres and millimetres; move the body well off the origin.
  const float scale = rotation_index % 2 ? model.to_mm : model.to_m;
  const float height = scale * extent_along(*original, model.up);
  const Mesh mesh = transformed(*original, rot, scale, height * Vec3(0.7f, -1.3f, 2.1f));

  const BodyFrame f = find_body_frame(mesh, tbb_engine());
  expect_proper_frame(f);
  const Vec3 up = rot * model.up, forward = rot * model.forward, left = rot * model.left;
  EXPECT_TRUE(f.up.vector().isApprox(up)) << "up " << f.up.name() << ", truth " << up.transpose();
  EXPECT_GT(f.up.vector().dot(up), 0.98f);
  EXPECT_GT(f.forward.dot(forward), 0.98f) << "forward " << f.forward.transpose() << ", truth " << forward.transpose();
  EXPECT_GT(f.left.dot(left), 0.98f) << "left " << f.left.transpose() << ", truth " << left.transpose();
  EXPECT_EQ(f.up_source, "geometry");
  EXPECT_EQ(f.forward_source, "feet");
  EXPECT_NEAR(f.stature, height, 1e-4f * height);

  // The canonical copy stands on z = 0, stature tall, its mirror plane near x = 0 (the
  // models are nearly symmetric: their box is centred to a few % of stature).
  const Mesh canonical = canonical_copy(mesh, f);
  ASSERT_EQ(canonical.triangles, mesh.triangles);
  const Aabb box = bounds(canonical);
  EXPECT_NEAR(box.lo.z(), 0.0f, 1e-5f * height);
  EXPECT_NEAR(box.extent().z(), f.stature, 1e-4f * height);
  EXPECT_NEAR(box.center().x(), 0.0f, 0.03f * height);
  EXPECT_TRUE(canonical.positions[7].isApprox(f.to_canonical(mesh.positions[7])));
  EXPECT_LT((f.to_input(canonical.positions[7]) - mesh.positions[7]).norm(), 1e-5f * height);
}

INSTANTIATE_TEST_SUITE_P(RealModels, AxisAligned, ::testing::Combine(::testing::Range(0, 3), ::testing::Range(0, 24)),
                         [](const auto& info) {
                           return std::string(kModels[std::get<0>(info.param)].name) + "_rot" +
                                  std::to_string(std::get<1>(info.param));
                         });

TEST(AxisRotations, AreTheTwentyFourProperOnes) {
  const auto rots = axis_rotations();
  ASSERT_EQ(rots.size(), 24u);
  for (size_t i = 0; i < rots.size(); ++i)
    for (size_t j = i + 1; j < rots.size(); ++j) EXPECT_FALSE(rots[i].isApprox(rots[j]));
}

TEST(ReversedFacing, TurnsTheFrameHalfATurnAboutUp) {
  const BodyFrame f = find_body_frame(*load(kModels[0]), tbb_engine());
  const BodyFrame r = reversed_facing(f);
  EXPECT_TRUE(r.forward.isApprox(-f.forward));
  EXPECT_TRUE(r.left.isApprox(-f.left));
  EXPECT_TRUE(r.left.isApprox(r.rotation.row(2).transpose().cross(r.forward)));  // still up x forward
  EXPECT_NEAR(r.rotation.determinant(), 1.0f, 1e-5f);                            // still a rotation
  const Vec3 p(0.3f, -0.2f, 0.9f);
  const Vec3 c = f.to_canonical(p), q = r.to_canonical(p);
  EXPECT_TRUE(q.isApprox(Vec3(-c.x(), -c.y(), c.z()), 1e-5f));  // same origin, same heights
  EXPECT_EQ(r.stature, f.stature);
  EXPECT_TRUE(reversed_facing(r).rotation.isApprox(f.rotation));
}

class Yaw : public ::testing::TestWithParam<std::tuple<int, float>> {};

TEST_P(Yaw, ForwardWithinFiveDegrees) {
  const auto [model_index, degrees] = GetParam();
  const Model& model = kModels[model_index];
  const Mesh* original = load(model);
  if (!original) GTEST_SKIP() << model_path(model) << " not found";
  const Eigen::Matrix3f rot = test::rotation_deg(degrees, model.up);
  const Mesh mesh = transformed(*original, rot, 1.0f, Vec3::Zero());
  const BodyFrame f = find_body_frame(mesh, tbb_engine());
  expect_proper_frame(f);
  EXPECT_TRUE(f.up.vector().isApprox(model.up)) << f.up.name();
  EXPECT_LT(test::degrees_between(f.forward, rot * model.forward), 5.0f)
      << "forward " << f.forward.transpose() << ", truth " << (rot * model.forward).transpose();
  EXPECT_LT(test::degrees_between(f.left, rot * model.left), 5.0f);
}

INSTANTIATE_TEST_SUITE_P(RealModels, Yaw, ::testing::Combine(::testing::Range(0, 3), ::testing::Values(17.0f, 100.0f, 233.0f)),
                         [](const auto& info) {
                           return std::string(kModels[std::get<0>(info.param)].name) + "_" +
                                  std::to_string(static_cast<int>(std::get<1>(info.param)));
                         });

// Tilted and turned any way (a scan in its scanner's frame): up is found as a direction,
// on the body's principal axes, with forward and left.
class Tilted : public ::testing::TestWithParam<std::tuple<int, int>> {};

// Rotations that take every model's up well off the coordinate axes (checked below).
Eigen::Matrix3f tilt(int i) {
  const std::pair<float, Vec3> turns[] = {{25, Vec3(1, 0, 0.4f)}, {35, Vec3(1, 0.2f, 0.7f)},
                                          {120, Vec3(0.6f, -0.8f, 0.3f)}, {200, Vec3(0.3f, 1, -0.5f)}};
  const auto& [degrees, axis] = turns[i];
  return test::rotation_deg(degrees, axis);
}

TEST_P(Tilted, UpForwardAndLeftAsAnyDirection) {
  const auto [model_index, tilt_index] = GetParam();
  const Model& model = kModels[model_index];
  const Mesh* original = load(model);
  if (!original) GTEST_SKIP() << model_path(model) << " not found";
  const Eigen::Matrix3f rot = tilt(tilt_index);
  const Vec3 up = rot * model.up;
  ASSERT_LT(up.cwiseAbs().maxCoeff(), std::cos(20 * static_cast<float>(M_PI) / 180)) << "not tilted enough";
  const Mesh mesh = transformed(*original, rot, model.to_m, Vec3(0.3f, 0.2f, -0.1f));
  const BodyFrame f = find_body_frame(mesh, tbb_engine());
  expect_proper_frame(f);
  EXPECT_NE(f.up_source.find("tilted"), std::string::npos) << f.up_source;
  // The body's length leans a few degrees off up (0.4-3.6 on the real models).
  EXPECT_LT(test::degrees_between(f.rotation.row(2).transpose(), up), 5.0f);
  EXPECT_LT(test::degrees_between(f.forward, rot * model.forward), 8.0f);
  EXPECT_LT(test::degrees_between(f.left, rot * model.left), 8.0f);
  const float height = model.to_m * extent_along(*original, model.up);
  EXPECT_NEAR(f.stature, height, 0.02f * height);
}

INSTANTIATE_TEST_SUITE_P(RealModels, Tilted, ::testing::Combine(::testing::Range(0, 3), ::testing::Range(0, 4)),
                         [](const auto& info) {
                           return std::string(kModels[std::get<0>(info.param)].name) + "_tilt" +
                                  std::to_string(std::get<1>(info.param));
                         });

// Leaning sideways by less than axis_snap_deg: the input's axis is the first guess, and
// the mirror plane's roll turns it upright.
class Rolled : public ::testing::TestWithParam<std::tuple<int, float>> {};

TEST_P(Rolled, SidewaysLeanIsTurnedUpright) {
  const auto [model_index, degrees] = GetParam();
  const Model& model = kModels[model_index];
  const Mesh* original = load(model);
  if (!original) GTEST_SKIP() << model_path(model) << " not found";
  const Eigen::Matrix3f rot = test::rotation_deg(degrees, model.forward);
  const Mesh mesh = transformed(*original, rot, 1.0f, Vec3::Zero());
  const BodyFrame f = find_body_frame(mesh, tbb_engine());
  expect_proper_frame(f);
  EXPECT_EQ(f.up_source, "geometry, rolled");
  EXPECT_EQ(f.up.vector(), model.up);
  EXPECT_LT(test::degrees_between(f.rotation.row(2).transpose(), rot * model.up), 1.0f);
  // Left carries the mirror plane's yaw as well (upright: within 5 degrees, above).
  EXPECT_LT(test::degrees_between(f.left, rot * model.left), 3.0f);
}

INSTANTIATE_TEST_SUITE_P(RealModels, Rolled, ::testing::Combine(::testing::Range(0, 3), ::testing::Values(-6.0f, 9.0f)),
                         [](const auto& info) {
                           return std::string(kModels[std::get<0>(info.param)].name) + "_" +
                                  (std::get<1>(info.param) < 0 ? "minus" : "plus") +
                                  std::to_string(static_cast<int>(std::abs(std::get<1>(info.param))));
                         });

TEST(Floor, ItsNormalNearUpIsUp) {
  const Model& model = kModels[0];  // mh_male: up +y, forward +z
  const Mesh* original = load(model);
  if (!original) GTEST_SKIP() << model_path(model) << " not found";
  // Leaning 7 degrees forward: the input's axis stands, the mirror plane cannot see it;
  // the balance check turns it to the nominal lean, 2.2 degrees off the true up (upright,
  // this model's centre leans 3.4 degrees ahead of its shins); the floor gives it exactly.
  const Eigen::Matrix3f rot = test::rotation_deg(7, model.left);
  const Mesh mesh = transformed(*original, rot, 1.0f, Vec3::Zero());
  const BodyFrame plain = find_body_frame(mesh, tbb_engine());
  EXPECT_EQ(plain.up_source, "geometry, balanced");
  EXPECT_LT(test::degrees_between(plain.rotation.row(2).transpose(), rot * model.up), 3.0f);
  OrientationOptions opt;
  opt.floor_normal = -2.0f * (rot * model.up);  // any length, either sign
  const BodyFrame f = find_body_frame(mesh, tbb_engine(), opt);
  expect_proper_frame(f);
  EXPECT_EQ(f.up_source, "geometry, floor");
  EXPECT_LT(test::degrees_between(f.rotation.row(2).transpose(), rot * model.up), 1e-3f);
  EXPECT_LT(test::degrees_between(f.forward, rot * model.forward), 5.0f);
  // A wall's normal (square to up) is not the floor's; an up override wins over a floor.
  opt.floor_normal = rot * model.forward;
  EXPECT_EQ(find_body_frame(mesh, tbb_engine(), opt).up_source, "geometry, balanced");
  opt.floor_normal = rot * model.up;
  opt.up = SignedAxis{Axis::Y, 1};
  const BodyFrame forced = find_body_frame(mesh, tbb_engine(), opt);
  EXPECT_EQ(forced.up_source, "override");
  EXPECT_EQ(Vec3(forced.rotation.row(2).transpose()), Vec3::UnitY());
}

TEST(Overrides, UpAndForwardAreHonoured) {
  const Model& model = kModels[0];  // mh_male: up +y, forward +z
  const Mesh* mesh = load(model);
  if (!mesh) GTEST_SKIP() << model_path(model) << " not found";
  OrientationOptions opt;
  opt.up = SignedAxis{Axis::Y, 1};
  BodyFrame f = find_body_frame(*mesh, tbb_engine(), opt);
  EXPECT_EQ(f.up_source, "override");
  EXPECT_EQ(f.up, (SignedAxis{Axis::Y, 1}));
  EXPECT_GT(f.forward.dot(model.forward), 0.98f);  // still detected
  EXPECT_EQ(f.forward_source, "feet");

  // Upside down on purpose: the override wins over the geometry.
  opt.up = SignedAxis{Axis::Y, -1};
  f = find_body_frame(*mesh, tbb_engine(), opt);
  expect_proper_frame(f);
  EXPECT_EQ(f.up, (SignedAxis{Axis::Y, -1}));

  // Forward against the feet, with a component along up that is projected away.
  opt.up = SignedAxis{Axis::Y, 1};
  opt.forward = Vec3(0, 0.5f, -2);
  f = find_body_frame(*mesh, tbb_engine(), opt);
  expect_proper_frame(f);
  EXPECT_EQ(f.forward_source, "override");
  EXPECT_TRUE(f.forward.isApprox(-Vec3::UnitZ(), 1e-6f));
  EXPECT_TRUE(f.left.isApprox(-Vec3::UnitX(), 1e-6f));

  // Forward override alone: up still detected.
  OrientationOptions only_forward;
  only_forward.forward = Vec3(1, 0, 1);
  f = find_body_frame(*mesh, tbb_engine(), only_forward);
  EXPECT_EQ(f.up_source, "geometry");
  EXPECT_EQ(f.up, (SignedAxis{Axis::Y, 1}));
  EXPECT_TRUE(f.forward.isApprox(Vec3(1, 0, 1).normalized(), 1e-6f));

  opt.forward = Vec3(0, 3, 0);  // along up: no horizontal direction
  EXPECT_THROW(find_body_frame(*mesh, tbb_engine(), opt), NotHumanoidError);
}

TEST(Engines, OpenClGivesTheSameFrame) {
  std::unique_ptr<LevelSetEngine> opencl;
  try {
    opencl = make_opencl_level_sets();
  } catch (const BackendError& e) {
    GTEST_SKIP() << "no OpenCL: " << e.what();
  }
  for (const Model& model : kModels) {
    const Mesh* original = load(model);
    if (!original) continue;
    // A rotated copy, so the test does not ride on the file's own axes.
    const Mesh mesh = transformed(*original, axis_rotations()[13], model.to_m, Vec3(1, 2, 3));
    const BodyFrame a = find_body_frame(mesh, tbb_engine());
    const BodyFrame b = find_body_frame(mesh, *opencl);
    EXPECT_EQ(a.up, b.up) << model.name;
    EXPECT_TRUE(a.rotation.isApprox(b.rotation, 1e-5f)) << model.name;
    EXPECT_FLOAT_EQ(a.stature, b.stature);
    const float h = a.stature;
    for (const Vec3& p : {mesh.positions.front(), mesh.positions.back()})
      EXPECT_LT((a.to_canonical(p) - b.to_canonical(p)).norm(), 1e-5f * h) << model.name;
  }
}

TEST(MirrorPlane, StaysOnTheBodyBesideALargeCrumpledPatch) {
  // A finely zig-zagged sheet beside mh_male's right hip carries half as much surface area
  // as the body: the median of the surface samples moves toward it, the mirror symmetry of
  // the occupancy does not.
  const Model& model = kModels[0];
  const Mesh* original = load(model);
  ASSERT_NE(original, nullptr) << model_path(model);
  const BodyFrame clean = find_body_frame(*original, tbb_engine());
  const float h = clean.stature;
  Mesh mesh = *original;
  double body_area = 0;
  for (uint32_t t = 0; t < mesh.triangle_count(); ++t) body_area += mesh.triangle_area(t);
  // Sheet in the lateral-up plane 0.3 h right of the body's middle, 0.1 h wide and 0.3 h
  // tall, folded every 0.002 h with amplitude 0.025 h (about 12x its flat area).
  const Vec3 right = -clean.left, up = clean.up.vector();
  const Vec3 corner = clean.to_input(Vec3(0.30f * h, 0, 0.45f * h));
  constexpr int kFolds = 50, kRows = 10;
  const uint32_t base = mesh.vertex_count();
  for (int i = 0; i <= kFolds; ++i)
    for (int k = 0; k <= kRows; ++k)
      mesh.positions.push_back(corner + (0.1f * h * i / kFolds) * right + (0.3f * h * k / kRows) * up +
                               ((i % 2) ? 0.025f * h : 0.0f) * clean.forward);
  for (int i = 0; i < kFolds; ++i)
    for (int k = 0; k < kRows; ++k) {
      const uint32_t a = base + i * (kRows + 1) + k, b = a + 1, c = a + kRows + 1, d = c + 1;
      mesh.triangles.push_back({a, c, d});
      mesh.triangles.push_back({a, d, b});
    }
  double total = 0;
  for (uint32_t t = 0; t < mesh.triangle_count(); ++t) total += mesh.triangle_area(t);
  ASSERT_GT(total, 1.5 * body_area);
  const BodyFrame f = find_body_frame(mesh, tbb_engine());
  EXPECT_EQ(f.up_source, clean.up_source);
  EXPECT_NEAR(f.left.dot(f.origin - clean.origin), 0.0f, 0.01f * h);
}

TEST(BadShapes, EmptyAndFlatMeshesAreNotHumanoid) {
  EXPECT_THROW(find_body_frame(Mesh{}, tbb_engine()), NotHumanoidError);
  Mesh flat;
  flat.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 1, 0)};
  flat.triangles = {{0, 1, 2}};
  OrientationOptions opt;
  opt.up = SignedAxis{Axis::Z, 1};
  EXPECT_THROW(find_body_frame(flat, tbb_engine(), opt), NotHumanoidError);
}

// orientation.h says a sphere or a cube throws NotHumanoidError; what actually happens
// is that find_body_frame returns a (meaningless but proper) frame, and the error comes
// from segmentation, which sees one cross-section at the floor instead of two legs.
TEST(BadShapes, SphereAndCubeGetAFrameAndSegmentationRejectsThem) {
  const Mesh sphere = test_shapes::uv_sphere(0.5f, 64, 16, Vec3(1, 2, 3));
  const Mesh cube = test_shapes::voxel_surface(4, 4, 4, [](int, int, int) { return true; }, 0.25f);
  for (const Mesh* mesh : {&sphere, &cube}) {
    const BodyFrame f = find_body_frame(*mesh, tbb_engine());
    expect_proper_frame(f);
    // Up may be any direction (the sphere's roll is a matter of chance): the UV sphere is
    // 1 tall along its pole and 0.9993 across.
    EXPECT_NEAR(f.stature, 1.0f, 1e-3f);
    const Mesh canonical = canonical_copy(*mesh, f);
    try {
      segment_body(canonical, f.stature, tbb_engine());
      ADD_FAILURE() << "segment_body accepted a " << (mesh == &sphere ? "sphere" : "cube");
    } catch (const NotHumanoidError& e) {
      EXPECT_EQ(e.stage(), "segmentation") << e.what();
    }
  }
}

}  // namespace
}  // namespace bodyskel
