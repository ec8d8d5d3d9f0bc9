// Welding and cleanup: the grid weld agrees with the brute-force reference, and
// weld_and_clean drops exactly the faces and vertices it should.
#include "core/error.h"
#include "io/mesh_cleanup.h"
#include "io/mesh_stats.h"

#include "io_test_util.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <tbb/task_arena.h>

#include <random>

namespace bodyskel {
namespace {

// Points in clusters: each cluster has copies jittered well inside, at, and beyond the
// weld distance, so both "merge" and "keep" decisions occur, near cell borders too.
std::vector<Vec3> clustered_points(uint32_t clusters, double distance, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> centre(-1.0f, 1.0f);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<Vec3> pts;
  for (uint32_t c = 0; c < clusters; ++c) {
    const Vec3 p(centre(rng), centre(rng), centre(rng));
    pts.push_back(p);
    for (double scale : {0.0, 0.3, 0.9, 1.5, 3.0}) {
      Eigen::Vector3d d(unit(rng), unit(rng), unit(rng));
      d = d.normalized() * scale * distance;
      pts.push_back((p.cast<double>() + d).cast<float>());
    }
  }
  std::shuffle(pts.begin(), pts.end(), rng);
  return pts;
}

TEST(WeldMap, MatchesBruteForceReference) {
  for (double distance : {0.0, 1e-6, 1e-3, 0.05}) {
    for (uint32_t seed : {1u, 2u, 3u}) {
      const std::vector<Vec3> pts = clustered_points(400, distance > 0 ? distance : 1e-4, seed);
      const std::vector<uint32_t> fast = weld_map(pts, distance);
      const std::vector<uint32_t> ref = weld_map_reference(pts, distance);
      ASSERT_EQ(fast, ref) << "distance " << distance << " seed " << seed;
      size_t merged = 0;
      for (size_t i = 0; i < fast.size(); ++i) merged += fast[i] != i;
      if (distance > 0) {
        EXPECT_GT(merged, 0u);  // the test data does exercise merging
      }
    }
  }
}

// Inputs for the weld's harder paths, at distance d in the box [-1, 1]^3 (sparse for the
// weld's grid, but for the last): short chains of points 0.9 d apart (each decision hangs
// on the one before, across cells and out of index order), STL-like exact copies (six a
// point) with some near copies, clusters of four points each within 0.6 d of the one
// before, and a dense cloud (most points have a neighbour: crowded cells).
std::vector<Vec3> chains(double d, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3> pts;
  for (int c = 0; c < 1000; ++c) {
    const Vec3 start(u(rng), u(rng), u(rng)), dir = Vec3(u(rng), u(rng), u(rng)).normalized();
    for (int k = 0; k < 5; ++k) pts.push_back(start + float(0.9 * d * k) * dir);
  }
  return pts;
}
std::vector<Vec3> copies(double d, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3> pts;
  for (int c = 0; c < 3000; ++c) {
    const Vec3 p(u(rng), u(rng), u(rng));
    for (int k = 0; k < 6; ++k) pts.push_back(p);
    if (c % 10 == 0) pts.push_back(p + float(0.5 * d) * Vec3(u(rng), u(rng), u(rng)).normalized());
  }
  return pts;
}
std::vector<Vec3> clusters(double d, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(-1, 1);
  std::vector<Vec3> pts;
  for (int c = 0; c < 2500; ++c) {
    Vec3 p(u(rng), u(rng), u(rng));
    for (int k = 0; k < 4; ++k) pts.push_back(p += float(0.6 * d) * Vec3(u(rng), u(rng), u(rng)).normalized());
  }
  return pts;
}
std::vector<Vec3> dense(double d, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0, float(15 * d));
  std::vector<Vec3> pts(5000);
  for (Vec3& p : pts) p = Vec3(u(rng), u(rng), u(rng));
  return pts;
}

TEST(WeldMap, HardCasesMatchBruteForceReference) {
  const double d = 1e-3;
  std::mt19937 rng(9);
  for (auto make : {chains, copies, clusters, dense}) {
    std::vector<Vec3> pts = make(d, rng);
    std::shuffle(pts.begin(), pts.end(), rng);
    const std::vector<uint32_t> fast = weld_map(pts, d);
    ASSERT_EQ(fast, weld_map_reference(pts, d));
    size_t merged = 0;
    for (size_t i = 0; i < fast.size(); ++i) merged += fast[i] != i;
    EXPECT_GT(merged, pts.size() / 10);  // the data does exercise merging
    EXPECT_LT(merged, pts.size() - pts.size() / 20);
  }
}

TEST(WeldMap, SameOnOneThreadAsOnAll) {
  const double d = 1e-4;  // sparse for the grid at this size
  std::mt19937 rng(4);
  std::vector<Vec3> pts;
  for (int i = 0; i < 12; ++i)
    for (auto make : {chains, copies, clusters}) {
      const std::vector<Vec3> part = make(d, rng);
      pts.insert(pts.end(), part.begin(), part.end());
    }
  std::shuffle(pts.begin(), pts.end(), rng);
  ASSERT_GT(pts.size(), 300000u);  // many chunks of the parallel passes
  for (double distance : {0.0, d}) {
    std::vector<uint32_t> serial;
    tbb::task_arena(1).execute([&] { serial = weld_map(pts, distance); });
    EXPECT_EQ(weld_map(pts, distance), serial) << "distance " << distance;
  }
}

TEST(WeldMap, ExactDuplicatesOnlyAtZeroDistance) {
  const std::vector<Vec3> pts = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 0), Vec3(1, 0, 1e-7f), Vec3(1, 0, 0)};
  EXPECT_EQ(weld_map(pts, 0.0), (std::vector<uint32_t>{0, 1, 0, 3, 1}));
  EXPECT_EQ(weld_map(pts, 1e-6), (std::vector<uint32_t>{0, 1, 0, 1, 1}));
}

TEST(WeldAndClean, WeldsDropsDegenerateAndUnreferenced) {
  Mesh m = test::pyramid();
  // Split vertex 2 (as along a UV seam), add an unused vertex, a sliver of zero area, a
  // face with a repeated vertex, and one out of range.
  m.positions.push_back(m.positions[2]);  // 5: copy of 2
  m.positions.push_back(Vec3(9, 9, 9));   // 6: unused
  m.positions.push_back(Vec3(0.5f, 0, 0)); // 7: on edge 0-1
  m.triangles[1] = {0, 3, 5};
  m.triangles.push_back({0, 7, 1});       // zero area
  m.triangles.push_back({4, 4, 1});       // repeated vertex
  m.triangles.push_back({0, 1, 42});      // out of range
  m.meta.source_path = "in-memory";
  const CleanupReport r = weld_and_clean(m, {});
  EXPECT_EQ(r.input_vertices, 8u);
  EXPECT_EQ(r.input_triangles, 9u);
  EXPECT_EQ(r.welded_vertices, 1u);
  EXPECT_EQ(r.degenerate_triangles, 2u);
  EXPECT_EQ(r.out_of_range_triangles, 1u);
  EXPECT_EQ(r.unreferenced_vertices, 2u);  // 6, and 7 once its sliver is gone
  EXPECT_EQ(m.meta.welded_vertices, 1u);
  EXPECT_EQ(m.meta.dropped_triangles, 3u);
  const Mesh py = test::pyramid();
  EXPECT_EQ(m.positions, py.positions);
  EXPECT_EQ(m.triangles, py.triangles);
  const MeshStats s = mesh_stats(m);
  EXPECT_EQ(s.boundary_edges, 0u);
  EXPECT_EQ(s.components, 1u);
}

TEST(WeldAndClean, OptionsTurnStepsOff) {
  Mesh m = test::pyramid();
  m.positions.push_back(m.positions[0]);
  m.triangles.push_back({5, 1, 0});  // degenerate only once 5 is welded to 0
  LoadOptions off;
  off.weld = false;
  off.drop_degenerate = false;
  off.drop_unreferenced = false;
  Mesh a = m;
  const CleanupReport ra = weld_and_clean(a, off);
  EXPECT_EQ(ra.welded_vertices + ra.dropped_triangles() + ra.unreferenced_vertices, 0u);
  EXPECT_EQ(a.positions, m.positions);
  EXPECT_EQ(a.triangles, m.triangles);
  Mesh b = m;
  const CleanupReport rb = weld_and_clean(b, {});
  EXPECT_EQ(rb.welded_vertices, 1u);
  EXPECT_EQ(rb.degenerate_triangles, 1u);
  EXPECT_EQ(b.triangle_count(), 6u);
}

TEST(WeldAndClean, RejectsANegativeTolerance) {
  Mesh m = test::pyramid();
  LoadOptions bad;
  bad.weld_tolerance = -1e-7;
  EXPECT_THROW(weld_and_clean(m, bad), std::invalid_argument);
}

TEST(WeldAndClean, NonFiniteCoordinateIsAnInputError) {
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), std::numeric_limits<float>::infinity()}) {
    Mesh m = test::pyramid();
    m.positions[3].y() = bad;
    m.meta.source_path = "scan.ply";
    EXPECT_THAT([&] { weld_and_clean(m, {}); },
                testing::ThrowsMessage<InputError>(testing::AllOf(testing::StartsWith("scan.ply: vertex 3"),
                                                                  testing::HasSubstr("non-finite"))));
  }
}

TEST(MeshStats, CountsEdgesComponentsAndFaces) {
  Mesh m = test::pyramid();
  m.triangles.erase(m.triangles.begin() + 2);  // open: boundary 0-1, 1-4, 4-0
  const uint32_t far = m.vertex_count();
  for (const Vec3& p : test::pyramid().positions) m.positions.push_back(p + Vec3(5, 0, 0));
  for (Tri t : test::pyramid().triangles) m.triangles.push_back({t[0] + far, t[1] + far, t[2] + far});
  m.triangles.push_back({far + 0, far + 1, far + 2});  // same vertex set as {0, 2, 1}
  m.triangles.push_back({far + 3, far + 3, far + 1});  // repeated vertex: its edges do not count
  m.positions.push_back(Vec3(7, 7, 7));                // unused: in no component
  const MeshStats s = mesh_stats(m);
  EXPECT_EQ(s.vertices, 11u);
  EXPECT_EQ(s.triangles, 13u);
  EXPECT_EQ(s.components, 2u);
  EXPECT_EQ(s.duplicate_faces, 1u);
  EXPECT_EQ(s.degenerate_faces, 1u);
  // First pyramid, one side removed: its three edges are boundary. Second pyramid: the
  // duplicate puts a third face on edges 0-1, 1-2 and 0-2.
  EXPECT_EQ(s.boundary_edges, 3u);
  EXPECT_EQ(s.non_manifold_edges, 3u);
  EXPECT_EQ(s.box.lo, Vec3(0, 0, 0));
  EXPECT_EQ(s.box.hi, Vec3(7, 7, 7));
}

}  // namespace
}  // namespace bodyskel
