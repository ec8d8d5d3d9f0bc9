// Curve skeletons of tubes with known axes (the test): a capsule, a capsule with
// an irregular tessellation, and a tube bent along a quarter circle. Every node must lie
// within 0.5 % of the axis length from the true axis, in order along it (except, on the
// bent tube, the last few whose isolines no longer go round the tube: see
// make_bent_tube), and the OpenCL and TBB engines must agree.
//
// The mesh holds five translated copies of the shape, one per body part (torso, arms,
// legs), each copy's end point its first cap's pole, so extract_curve_skeleton sees a
// complete Segmentation and every part is a test case.
#include "algo/curve_skeleton.h"
#include "core/error.h"
#include "cross_sections/test_shapes.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>

namespace bodyskel {
namespace {

using namespace test_shapes;

// Where a point is relative to a shape's axis (in the shape's own frame).
struct AxisProbe {
  float distance;  // to the nearest point of the axis
  float along;     // arc length of that point from the start tip
};

struct Shape {
  TubeMesh tube;
  float axis_length = 0;  // tip to tip along the axis
  std::function<AxisProbe(const Vec3&)> probe;
  // Geodesic distance up to which every isoline is a loop around the tube, so its
  // centroid must be on the axis (see make_bent_tube); beyond it nodes need only stay
  // inside the tube.
  float loops_until = std::numeric_limits<float>::infinity();
};

// Capsule along z, tips at z = 0 and z = 1: the axis is the segment between them. (The
// medial axis ends at the cap centres, but isolines on a cap are latitude rings whose
// centres run on to the tip, so the tip-to-tip segment is the axis the nodes follow.)
constexpr float kRadius = 0.05f;
Shape make_capsule(const TubeStyle& style = {}) {
  Shape s;
  s.tube = capsule(kRadius, 1.0f - 2 * kRadius, 48, 12, 90, style);
  s.axis_length = 1.0f;
  s.probe = [](const Vec3& p) {
    const float z = std::clamp(p.z(), 0.0f, 1.0f);
    return AxisProbe{(p - Vec3(0, 0, z)).norm(), z};
  };
  return s;
}

// Quarter circle of radius R in the xy plane from angle 0 to 90 degrees, extended by one
// tube radius along the tangent at both ends (to the tips, for the reason above).
//
// The geodesic front runs ahead on the inside of the bend, where the wall is shorter
// ((R - r) pi / 2 against (R + r) pi / 2 outside). While it is on the bend an isoline
// is a tilted loop around the tube, whose centroid the tilt moves along the axis to
// first order and off it only to second order. But the front reaches the far cap on the
// inner side (after a quarter meridian of the first cap, pi r / 2, and the inner wall)
// while the outer side still lags; from then on the isolines close around the farthest
// point, on the outer side of the far cap, not around the axis, and their centroids
// drift outward by a good part of r (and may step back along the axis as they do). That
// is the geometry of geodesic isolines, not an error: those nodes are only required to
// stay inside the tube.
//
// Alternating diagonals by default: with one-way diagonals the edge graph's bias (see
// TubeStyle) tilts the isolines out of the bend plane as well (AnisotropicTessellation).
constexpr float kBend = 0.5f;
Shape make_bent_tube(const TubeStyle& style = {.jitter = {}, .alternate_diagonals = true}) {
  Shape s;
  s.tube = bent_tube(kBend, kRadius, 48, 12, 120, style);
  const float arc = float(kPi) / 2 * kBend;
  s.axis_length = arc + 2 * kRadius;
  s.loops_until = float(kPi) / 2 * kRadius + float(kPi) / 2 * (kBend - kRadius);
  s.probe = [arc](const Vec3& p) {
    const float theta = std::atan2(p.y(), p.x());
    if (theta >= 0 && theta <= float(kPi) / 2)
      return AxisProbe{std::hypot(Eigen::Vector2f(p.x(), p.y()).norm() - kBend, p.z()), kRadius + kBend * theta};
    // Straight ends: from (R, -r) to (R, 0), and from (0, R) to (-r, R).
    auto on_segment = [&](const Vec3& a, const Vec3& b, float along0) {
      const float t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0f, 1.0f);
      return AxisProbe{(p - (a + t * (b - a))).norm(), along0 + t * (b - a).norm()};
    };
    const AxisProbe start = on_segment(Vec3(kBend, -kRadius, 0), Vec3(kBend, 0, 0), 0);
    const AxisProbe end = on_segment(Vec3(0, kBend, 0), Vec3(-kRadius, kBend, 0), kRadius + arc);
    return start.distance < end.distance ? start : end;
  };
  return s;
}

constexpr float kCopySpacing = 2.0f;  // along x, far more than any shape's size
Vec3 copy_offset(int part) { return Vec3(kCopySpacing * part, 0, 0); }

struct Input {
  Mesh mesh;
  Segmentation seg;
};

Input five_parts(const Shape& shape) {
  Input in;
  const uint32_t n = shape.tube.mesh.vertex_count();
  uint32_t tips[kPartCount];
  for (int p = 0; p < kPartCount; ++p) {
    Mesh copy = shape.tube.mesh;
    for (Vec3& v : copy.positions) v += copy_offset(p);
    in.mesh = merged(std::move(in.mesh), copy);
    in.seg.vertex_part.insert(in.seg.vertex_part.end(), n, static_cast<uint8_t>(p));
    tips[p] = p * n + shape.tube.first_pole;
  }
  in.seg.head_top = tips[static_cast<int>(Part::Torso)];
  in.seg.hand_tip[0] = tips[static_cast<int>(Part::LeftArm)];
  in.seg.hand_tip[1] = tips[static_cast<int>(Part::RightArm)];
  in.seg.foot_tip[0] = tips[static_cast<int>(Part::LeftLeg)];
  in.seg.foot_tip[1] = tips[static_cast<int>(Part::RightLeg)];
  return in;
}

const LevelSetEngine& tbb_engine() {
  static const auto engine = make_tbb_level_sets();
  return *engine;
}

// Null (with the reason) when there is no OpenCL device.
const LevelSetEngine* opencl_engine(std::string* why) {
  static std::string reason;
  static const std::unique_ptr<LevelSetEngine> engine = []() -> std::unique_ptr<LevelSetEngine> {
    try {
      return make_opencl_level_sets();
    } catch (const BackendError& e) {
      reason = e.what();
      return nullptr;
    }
  }();
  *why = reason;
  return engine.get();
}

// The acceptance test, for every part of a five-copy input: nodes within
// `fraction` (0.5 %) of the axis length from the axis.
void expect_on_axis(const Shape& shape, const CurveSkeleton& sk, const CurveSkeletonOptions& opt,
                    float fraction = 0.005f) {
  const float tolerance = fraction * shape.axis_length;
  for (int p = 0; p < kPartCount; ++p) {
    SCOPED_TRACE(part_name(static_cast<Part>(p)));
    const PartSkeleton& part = sk.parts[p];
    EXPECT_EQ(part.part, static_cast<Part>(p));
    // Every level 1 .. m-1 crosses a closed tube in one closed loop.
    ASSERT_EQ(part.nodes.size(), opt.isolines - 1);
    float previous_along = -1;
    for (size_t i = 0; i < part.nodes.size(); ++i) {
      SCOPED_TRACE(i);
      const SkeletonNode& node = part.nodes[i];
      const AxisProbe at = shape.probe(node.position - copy_offset(p));
      const bool loop = node.distance <= shape.loops_until;
      EXPECT_LT(at.distance, loop ? tolerance : kRadius) << node.position.transpose() << " at distance " << node.distance;
      if (loop) {
        EXPECT_GT(at.along, previous_along);  // in order along the axis, from the tip inward
        previous_along = at.along;
      }
      EXPECT_NEAR(node.distance, part.max_distance * float(i + 1) / float(opt.isolines), 1e-5f * part.max_distance);
      if (i > 0) {
        EXPECT_GT(node.distance, part.nodes[i - 1].distance);
      }
      EXPECT_TRUE(node.closed);
      EXPECT_EQ(node.pieces, 1u);
      EXPECT_FLOAT_EQ(node.total_length, node.perimeter);
    }
  }
}

TEST(Fixtures, TubesAreClosed) {
  for (const Shape& s : {make_capsule(), make_capsule({.jitter = angular_jitter(48, 0.3, 7)}), make_bent_tube()}) {
    EXPECT_TRUE(is_closed_manifold(s.tube.mesh));
    EXPECT_GT(signed_volume(s.tube.mesh), 0.0);
    EXPECT_NEAR(s.probe(s.tube.mesh.positions[s.tube.first_pole]).distance, 0.0f, 1e-6f);
    EXPECT_NEAR(s.probe(s.tube.mesh.positions[s.tube.first_pole]).along, 0.0f, 1e-6f);
    EXPECT_NEAR(s.probe(s.tube.mesh.positions[s.tube.last_pole]).along, s.axis_length, 1e-5f);
  }
}

TEST(CurveSkeleton, CapsuleNodesLieOnTheAxisAtTheirGeodesicHeight) {
  const Shape shape = make_capsule();
  const Input in = five_parts(shape);
  const CurveSkeletonOptions opt;
  const CurveSkeleton sk = extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), opt);
  expect_on_axis(shape, sk, opt);
  // The tessellation is a latitude-longitude grid around the tip, so edge paths down the
  // meridians are true geodesics and every isoline is a ring of the grid's polygon: the
  // node's height follows from its distance (meridian arc over the caps, straight on the
  // cylinder), up to the caps' chord-versus-arc shortfall (under 1e-3 relative).
  const float r = kRadius, quarter = float(kPi) / 2 * r, cyl = 1.0f - 2 * r;
  for (const PartSkeleton& part : sk.parts) {
    EXPECT_NEAR(part.max_distance, 2 * quarter + cyl, 1e-3f * (2 * quarter + cyl));
    for (const SkeletonNode& node : part.nodes) {
      const float d = node.distance;
      const float z = d < quarter ? r - r * std::cos(d / r)
                      : d < quarter + cyl ? r + (d - quarter)
                                          : 1 - r + r * std::sin((d - quarter - cyl) / r);
      EXPECT_NEAR(node.position.z(), z, 2e-4f) << d;
      if (d > quarter && d < quarter + cyl) {  // a ring of the cylinder: points at about r
        EXPECT_NEAR(node.radius_mean, r, 0.01f * r);
        EXPECT_LT(node.radius_spread, 0.01f * r);
        EXPECT_NEAR(node.perimeter, 2 * float(kPi) * r, 0.01f * r);
      }
    }
  }
  // Legs hang from the last torso node.
  EXPECT_EQ(sk.attach[static_cast<int>(Part::LeftLeg)], sk[Part::Torso].nodes.size() - 1);
  EXPECT_EQ(sk.polylines().size(), static_cast<size_t>(kPartCount));
}

TEST(CurveSkeleton, IrregularCapsuleNodesLieNearTheAxis) {
  // Every ring vertex moved by up to 0.3 segments around the ring: edge paths zigzag, the
  // isolines are no longer rings of the grid, and the symmetry that puts the mean of the
  // points on the axis is gone.
  const Shape shape = make_capsule({.jitter = angular_jitter(48, 0.3, 7)});
  const Input in = five_parts(shape);
  const CurveSkeletonOptions opt;
  expect_on_axis(shape, extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), opt), opt);
}

TEST(CurveSkeleton, NoiseCrumbsAreNoPieces) {
  // One vertex in 23 pushed out by six edges (a dense scan's noise, where a vertex
  // sticks out by more than its neighbours' spacing): each is reached later than all its
  // neighbours, a local maximum of the edge-graph distance, and the isolines between its
  // neighbours' distance and its own close tiny loops around it, a few points each. They
  // are no fingers: every isoline of the cylinder is one piece, and its size the ring's.
  Shape shape = make_capsule();
  const float edge = 2 * float(kPi) * kRadius / 48;
  for (uint32_t v = 0; v < shape.tube.mesh.vertex_count(); v += 23) {
    Vec3& p = shape.tube.mesh.positions[v];
    if (p.z() > 2 * kRadius && p.z() < 1 - 2 * kRadius) p += 6 * edge * Vec3(p.x(), p.y(), 0).normalized();
  }
  const Input in = five_parts(shape);
  const CurveSkeleton sk = extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), {});
  const float quarter = float(kPi) / 2 * kRadius;
  size_t rings = 0;
  for (const SkeletonNode& node : sk[Part::LeftArm].nodes)
    if (node.distance > quarter + 0.1f && node.distance < quarter + 0.8f) {
      ++rings;
      EXPECT_EQ(node.pieces, 1u) << node.distance;
      EXPECT_NEAR(node.total_length, node.perimeter, 1e-6f) << node.distance;
    }
  EXPECT_GT(rings, 30u);
}

TEST(CurveSkeleton, BentTubeNodesFollowTheArc) {
  // On the bend the geodesic front runs ahead on the inner side, so an isoline is a
  // tilted loop, not a cross-section; its centroid still stays close to the arc (the
  // tilt moves it along the axis to first order, off it only to second order).
  const Shape shape = make_bent_tube();
  const Input in = five_parts(shape);
  const CurveSkeletonOptions opt;
  const CurveSkeleton sk = extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), opt);
  expect_on_axis(shape, sk, opt);
  // Tip to tip, the shortest path hugs the inside of the bend: between the inner wall's
  // length plus both caps and the axis's own length plus both caps.
  for (const PartSkeleton& part : sk.parts) {
    EXPECT_GT(part.max_distance, 0.99f * (float(kPi) * kRadius + float(kPi) / 2 * (kBend - kRadius)));
    EXPECT_LT(part.max_distance, float(kPi) * kRadius + float(kPi) / 2 * kBend);
  }
}

TEST(CurveSkeleton, AnisotropicTessellationStaysWithinOnePercent) {
  // All quads split along the same diagonal: edge paths favour one helical sense, the
  // isolines tilt out of the bend plane and the nodes drift up to about 0.13 r off it
  // (0.75 % of the axis length here). Edge-path distances are the paper's approximation
  // of geodesics, so this is a bound on the method's error on such meshes, not a target.
  const Shape shape = make_bent_tube({});
  const Input in = five_parts(shape);
  const CurveSkeletonOptions opt;
  expect_on_axis(shape, extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), opt), opt, 0.01f);
}

TEST(CurveSkeleton, MoreIsolinesMoreNodesSameAxis) {
  const Shape shape = make_bent_tube();
  const Input in = five_parts(shape);
  CurveSkeletonOptions opt;
  opt.isolines = 150;
  expect_on_axis(shape, extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), opt), opt);
  opt.isolines = 3;
  EXPECT_THROW(extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), opt), Error);
}

TEST(CurveSkeleton, OpenClAndTbbNodesAgree) {
  std::string why;
  const LevelSetEngine* opencl = opencl_engine(&why);
  if (!opencl) GTEST_SKIP() << "no OpenCL: " << why;
  for (const Shape& shape : {make_capsule({.jitter = angular_jitter(48, 0.3, 11)}), make_bent_tube()}) {
    const Input in = five_parts(shape);
    const CurveSkeletonOptions opt;
    const CurveSkeleton a = extract_curve_skeleton(in.mesh, in.seg, tbb_engine(), opt);
    const CurveSkeleton b = extract_curve_skeleton(in.mesh, in.seg, *opencl, opt);
    expect_on_axis(shape, b, opt);
    for (int p = 0; p < kPartCount; ++p) {
      ASSERT_EQ(a.parts[p].nodes.size(), b.parts[p].nodes.size());
      EXPECT_EQ(a.parts[p].max_distance, b.parts[p].max_distance);  // same SSSP on both
      for (size_t i = 0; i < a.parts[p].nodes.size(); ++i) {
        const SkeletonNode &x = a.parts[p].nodes[i], &y = b.parts[p].nodes[i];
        EXPECT_EQ(x.distance, y.distance);
        EXPECT_LT((x.position - y.position).norm(), 1e-5f * shape.axis_length) << p << " " << i;
        EXPECT_NEAR(x.perimeter, y.perimeter, 1e-5f * x.perimeter);
        EXPECT_EQ(x.pieces, y.pieces);
      }
    }
  }
}

TEST(CurveSkeleton, ASleeveShellContinuesTheRings) {
  // A sleeve: a second, wider capsule over the upper part of the first, joined to it by
  // no edge. Entered at one point (the nearest to the reached surface), its isolines were
  // circles around that point, their centres off to one side; entered at many points,
  // each continuing its nearest reached point's distance, they are rings round the axis.
  const float wide = 1.15f * kRadius;
  TubeMesh lower = capsule(kRadius, 0.6f - 2 * kRadius, 48, 12, 60);
  TubeMesh upper = capsule(wide, 0.5f - 2 * wide, 48, 12, 50);
  for (Vec3& v : upper.mesh.positions) v.z() += 0.5f;
  Shape shape;
  shape.tube.mesh = merged(lower.mesh, upper.mesh);
  shape.tube.first_pole = lower.first_pole;
  const Input in = five_parts(shape);
  const CurveSkeleton sk = extract_curve_skeleton(in.mesh, in.seg, tbb_engine());
  for (int p = 0; p < kPartCount; ++p) {
    SCOPED_TRACE(part_name(static_cast<Part>(p)));
    size_t sleeve_rings = 0;
    for (const SkeletonNode& node : sk.parts[p].nodes) {
      const Vec3 at = node.position - copy_offset(p);
      if (at.z() < 0.7f || at.z() > 0.9f) continue;  // the sleeve's cylinder, past the overlap
      ++sleeve_rings;
      EXPECT_LT(Eigen::Vector2f(at.x(), at.y()).norm(), 0.1f * kRadius) << "at height " << at.z();
      EXPECT_TRUE(node.closed) << "at height " << at.z();
    }
    EXPECT_GE(sleeve_rings, 5u);
  }
}

TEST(CurveSkeleton, APartWithoutTrianglesIsNotHumanoid) {
  const Shape shape = make_capsule();
  Input in = five_parts(shape);
  // The right arm's copy unlabelled: that part has no vertices, so no nodes.
  for (uint8_t& part : in.seg.vertex_part)
    if (part == static_cast<uint8_t>(Part::RightArm)) part = kNoPart;
  try {
    extract_curve_skeleton(in.mesh, in.seg, tbb_engine());
    ADD_FAILURE() << "no error";
  } catch (const NotHumanoidError& e) {
    EXPECT_EQ(e.stage(), "curve skeleton");
    EXPECT_NE(std::string(e.what()).find("right_arm"), std::string::npos) << e.what();
  }
}

TEST(PartSkeleton, AxisEndsAtTheLastClosedIsoline) {
  PartSkeleton part;
  for (bool closed : {true, true, false, true, false, false}) part.nodes.push_back(SkeletonNode{.closed = closed});
  EXPECT_EQ(part.axis_count(), 4u);  // an open isoline between closed ones (a hole) stays
  for (SkeletonNode& n : part.nodes) n.closed = false;
  EXPECT_EQ(part.axis_count(), part.nodes.size());  // no ring at all: every node
}

}  // namespace
}  // namespace bodyskel
