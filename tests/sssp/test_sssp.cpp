#include "algo/sssp.h"
#include "core/error.h"
#include "test_meshes.h"

#include <gtest/gtest.h>
#include <tbb/global_control.h>
#include <tbb/task_arena.h>
#include <tbb/task_group.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#if __has_include("io/mesh_io.h")
#include "io/mesh_io.h"
#define BODYSKEL_HAVE_MESH_IO 1
#endif

namespace bodyskel {
namespace {

using test::graph_from_edges;
using test::WEdge;
constexpr float kInf = std::numeric_limits<float>::infinity();

// Equal, or both +inf; finite values to a relative float tolerance.
void expect_same_distances(const std::vector<float>& want, const std::vector<float>& got) {
  ASSERT_EQ(want.size(), got.size());
  size_t mismatches = 0;
  for (size_t v = 0; v < want.size(); ++v) {
    const bool ok = std::isinf(want[v]) ? std::isinf(got[v])
                                        : std::abs(want[v] - got[v]) <= 1e-5f * std::max(1.0f, want[v]);
    if (!ok && ++mismatches <= 5) ADD_FAILURE() << "vertex " << v << ": dijkstra " << want[v] << ", got " << got[v];
  }
  EXPECT_EQ(mismatches, 0u);
}

std::vector<uint32_t> random_sources(uint32_t n, uint32_t count, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> pick(0, n - 1);
  std::vector<uint32_t> s(count);
  for (auto& x : s) x = pick(rng);
  return s;
}

// Random graph on n vertices split into `parts` components (vertex v in component
// v % parts), weights spread over four orders of magnitude so that delta-stepping sees
// both light and heavy edges and far buckets.
EdgeGraph random_graph(uint32_t n, uint32_t parts, uint32_t edges, uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_int_distribution<uint32_t> pick(0, n - 1);
  std::uniform_real_distribution<float> expo(-2.0f, 2.0f);
  std::vector<WEdge> list;
  while (list.size() < edges) {
    const uint32_t a = pick(rng);
    uint32_t b = pick(rng);
    b -= b % parts;
    b += a % parts;
    if (b >= n) b -= parts;
    if (a != b) list.push_back({a, b, std::pow(10.0f, expo(rng))});
  }
  return graph_from_edges(n, list);
}

TEST(MeshEdgeGraph, QuadHasFiveUniqueEdgesWithLengths) {
  Mesh m;
  m.positions = {{0, 0, 0}, {3, 0, 0}, {3, 4, 0}, {0, 4, 0}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}};
  const EdgeGraph g = mesh_edge_graph(m);
  ASSERT_EQ(g.vertex_count(), 4u);
  EXPECT_EQ(g.offsets, (std::vector<uint32_t>{0, 3, 5, 8, 10}));
  EXPECT_EQ(g.targets, (std::vector<uint32_t>{1, 2, 3, 0, 2, 0, 1, 3, 0, 2}));
  const std::vector<float> want = {3, 5, 4, 3, 4, 5, 4, 3, 4, 3};
  for (size_t e = 0; e < want.size(); ++e) EXPECT_FLOAT_EQ(g.weights[e], want[e]) << "entry " << e;
  EXPECT_FLOAT_EQ(g.mean_weight(), 3.8f);
}

TEST(MeshEdgeGraph, DuplicateAndDegenerateFacesAddNothing) {
  const Mesh clean = test::jittered_grid(20, 15, 7);
  Mesh messy = clean;
  for (uint32_t t = 0; t < clean.triangle_count(); t += 3) {
    const Tri& f = clean.triangles[t];
    messy.triangles.push_back(f);                  // duplicate face
    messy.triangles.push_back({f[2], f[1], f[0]});  // flipped duplicate
    messy.triangles.push_back({f[0], f[0], f[1]});  // degenerate: an existing edge and a self-loop
  }
  const EdgeGraph a = mesh_edge_graph(clean), b = mesh_edge_graph(messy);
  EXPECT_EQ(a.offsets, b.offsets);
  EXPECT_EQ(a.targets, b.targets);
  EXPECT_EQ(a.weights, b.weights);
  for (uint32_t v = 0; v < a.vertex_count(); ++v)
    for (uint32_t e = a.offsets[v]; e < a.offsets[v + 1]; ++e) ASSERT_NE(a.targets[e], v);
}

TEST(MeshEdgeGraph, MatchesCoreAdjacencyAndIsSymmetric) {
  const Mesh m = test::jittered_grid(40, 30, 3);
  const EdgeGraph g = mesh_edge_graph(m);
  const Csr adj = vertex_adjacency(m);
  EXPECT_EQ(g.offsets, adj.offsets);
  EXPECT_EQ(g.targets, adj.targets);
  for (uint32_t v = 0; v < g.vertex_count(); ++v)
    for (uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) {
      const uint32_t u = g.targets[e];
      const auto row = std::span(g.targets).subspan(g.offsets[u], g.offsets[u + 1] - g.offsets[u]);
      const auto it = std::lower_bound(row.begin(), row.end(), v);
      ASSERT_TRUE(it != row.end() && *it == v);
      EXPECT_EQ(g.weights[g.offsets[u] + (it - row.begin())], g.weights[e]);
      EXPECT_FLOAT_EQ(g.weights[e], (m.positions[u] - m.positions[v]).norm());
    }
}

TEST(MeshEdgeGraph, KeepMaskDropsVerticesAndTheirEdges) {
  const Mesh m = test::jittered_grid(10, 10, 1);
  std::vector<uint8_t> keep(m.vertex_count(), 1);
  for (uint32_t v = 0; v < m.vertex_count(); v += 7) keep[v] = 0;
  const EdgeGraph g = mesh_edge_graph(m, keep);
  const EdgeGraph full = mesh_edge_graph(m);
  ASSERT_EQ(g.vertex_count(), m.vertex_count());
  size_t expected = 0;
  for (uint32_t v = 0; v < m.vertex_count(); ++v) {
    if (!keep[v]) {
      EXPECT_EQ(g.offsets[v], g.offsets[v + 1]) << "dropped vertex " << v << " has edges";
      continue;
    }
    for (uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e) EXPECT_TRUE(keep[g.targets[e]]);
    for (uint32_t e = full.offsets[v]; e < full.offsets[v + 1]; ++e) expected += keep[full.targets[e]];
  }
  EXPECT_EQ(g.targets.size(), expected);
}

TEST(MeshEdgeGraph, RejectsBadMaskAndBadIndices) {
  Mesh m = test::jittered_grid(4, 4, 1);
  std::vector<uint8_t> short_mask(3, 1);
  EXPECT_THROW(mesh_edge_graph(m, short_mask), Error);
  m.triangles.push_back({0, 1, 99});
  EXPECT_THROW(mesh_edge_graph(m), Error);
}

TEST(Dijkstra, HandComputedPathGraph) {
  // 0 -1- 1 -1- 2, and a direct 0-2 edge of 3: the two-hop path wins. 3 is isolated.
  const EdgeGraph g = graph_from_edges(4, {{0, 1, 1.0f}, {1, 2, 1.0f}, {0, 2, 3.0f}});
  const uint32_t src[] = {0};
  EXPECT_EQ(dijkstra(g, src), (std::vector<float>{0.0f, 1.0f, 2.0f, kInf}));
  EXPECT_EQ(delta_stepping(g, src), (std::vector<float>{0.0f, 1.0f, 2.0f, kInf}));
  const uint32_t two[] = {0, 2};
  EXPECT_EQ(dijkstra(g, two), (std::vector<float>{0.0f, 1.0f, 0.0f, kInf}));
}

TEST(DeltaStepping, EqualsDijkstraOnJitteredGrids) {
  for (uint32_t seed = 1; seed <= 4; ++seed) {
    const Mesh m = test::jittered_grid(60 + 17 * seed, 50 + 11 * seed, seed, 0.1f * seed);
    const EdgeGraph g = mesh_edge_graph(m);
    for (uint32_t sources : {1u, 5u}) {
      const auto src = random_sources(g.vertex_count(), sources, seed * 10 + sources);
      SCOPED_TRACE("seed " + std::to_string(seed) + ", sources " + std::to_string(sources));
      const auto want = dijkstra(g, src);
      expect_same_distances(want, delta_stepping(g, src));
      for (float factor : {0.5f, 1.0f, 8.0f}) expect_same_distances(want, delta_stepping(g, src, {0.0f, factor}));
    }
  }
}

TEST(DeltaStepping, EqualsDijkstraOnALargeFrontier) {
  // Many sources on a big grid: frontiers exceed the serial cut-off, so relaxation runs
  // in parallel.
  const Mesh m = test::jittered_grid(400, 300, 9);
  const EdgeGraph g = mesh_edge_graph(m);
  const auto src = random_sources(g.vertex_count(), 200, 5);
  const auto want = dijkstra(g, src);
  expect_same_distances(want, delta_stepping(g, src));
  expect_same_distances(want, delta_stepping(g, src, {.delta = 1e6f}));
}

TEST(DeltaStepping, EqualsDijkstraOnRandomGraphsWithComponents) {
  for (uint32_t seed = 1; seed <= 6; ++seed) {
    const uint32_t parts = 1 + seed % 4;
    const EdgeGraph g = random_graph(3000, parts, 6000, seed);
    const uint32_t src[] = {seed % parts};  // in component seed % parts
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto want = dijkstra(g, src);
    const size_t unreachable = std::count(want.begin(), want.end(), kInf);
    EXPECT_GE(unreachable, 3000u / parts * (parts - 1));
    expect_same_distances(want, delta_stepping(g, src));
    for (float delta : {0.01f, 0.3f, 10.0f}) expect_same_distances(want, delta_stepping(g, src, {.delta = delta}));
  }
}

TEST(DeltaStepping, DeltaExtremes) {
  const Mesh m = test::jittered_grid(70, 40, 11);
  const EdgeGraph g = mesh_edge_graph(m);
  const auto src = random_sources(g.vertex_count(), 3, 1);
  const auto want = dijkstra(g, src);
  const float mean = g.mean_weight();
  // Tiny: one vertex per bucket, and most pushes land beyond the dense window.
  expect_same_distances(want, delta_stepping(g, src, {.delta = 1e-6f * mean}));
  expect_same_distances(want, delta_stepping(g, src, {.delta = std::numeric_limits<float>::denorm_min()}));
  // Huge: everything in bucket 0 (Bellman-Ford-like).
  expect_same_distances(want, delta_stepping(g, src, {.delta = 1e30f}));
  expect_same_distances(want, delta_stepping(g, src, {.delta = kInf}));
}

TEST(DeltaStepping, ParallelEdgesZeroWeightsAndIsolatedVertices) {
  // Duplicate edges with different weights (the lighter must win), zero-length edges
  // (coincident vertices), isolated vertices 6 and 7.
  const EdgeGraph g = graph_from_edges(8, {{0, 1, 5.0f},
                                           {0, 1, 2.0f},
                                           {1, 0, 7.0f},
                                           {1, 2, 0.0f},
                                           {2, 3, 0.0f},
                                           {3, 4, 1.5f},
                                           {3, 4, 1.5f},
                                           {4, 5, 100.0f},
                                           {0, 5, 200.0f}});
  const uint32_t src[] = {0};
  const std::vector<float> want = {0.0f, 2.0f, 2.0f, 2.0f, 3.5f, 103.5f, kInf, kInf};
  EXPECT_EQ(dijkstra(g, src), want);
  for (float delta : {0.0f, 1e-3f, 1.0f, 50.0f, 1e9f}) EXPECT_EQ(delta_stepping(g, src, {.delta = delta}), want);
}

TEST(DeltaStepping, DegenerateInputs) {
  const EdgeGraph empty;
  const std::vector<uint32_t> none;
  const std::vector<SsspSeed> no_seeds;
  EXPECT_TRUE(delta_stepping(empty, none).empty());
  EXPECT_TRUE(dijkstra(empty, none).empty());
  const EdgeGraph g = graph_from_edges(3, {{0, 1, 1.0f}});
  EXPECT_EQ(delta_stepping(g, none), (std::vector<float>(3, kInf)));
  EXPECT_EQ(delta_stepping(g, no_seeds), (std::vector<float>(3, kInf)));
  const uint32_t dup[] = {1, 1, 1};
  EXPECT_EQ(delta_stepping(g, dup), (std::vector<float>{1.0f, 0.0f, kInf}));
  // No edges at all, or only zero weights: the automatic delta must still be valid.
  const EdgeGraph zero = graph_from_edges(3, {{0, 1, 0.0f}, {1, 2, 0.0f}});
  EXPECT_EQ(delta_stepping(zero, dup), (std::vector<float>(3, 0.0f)));
}

TEST(Dijkstra, SeedsStartAtTheirOwnDistance) {
  // 0 -1- 1 -1- 2 -1- 3: seeded at 0 with 5 and at 3 with 0.5, vertex 1 is nearer by way
  // of 3 (0.5 + 2) than of 0 (5 + 1).
  const EdgeGraph g = graph_from_edges(4, {{0, 1, 1.0f}, {1, 2, 1.0f}, {2, 3, 1.0f}});
  const SsspSeed seeds[] = {{0, 5.0f}, {3, 0.5f}};
  EXPECT_EQ(dijkstra(g, seeds), (std::vector<float>{3.5f, 2.5f, 1.5f, 0.5f}));
  EXPECT_EQ(delta_stepping(g, seeds), (std::vector<float>{3.5f, 2.5f, 1.5f, 0.5f}));
}

TEST(DeltaStepping, SeededEqualsTheLeastOverSingleSourceRuns) {
  // The verifier: each seed alone from 0, shifted by its distance, then the minimum.
  for (uint32_t seed = 1; seed <= 3; ++seed) {
    const Mesh m = test::jittered_grid(80, 60, seed, 0.2f);
    const EdgeGraph g = mesh_edge_graph(m);
    const auto src = random_sources(g.vertex_count(), 6, seed);
    std::vector<SsspSeed> seeds;
    std::vector<float> want(g.vertex_count(), kInf);
    for (size_t i = 0; i < src.size(); ++i) {
      // Start distances spread over many buckets and beyond the dense window.
      const float start = static_cast<float>(i * i) * 3.0f * g.mean_weight() * (seed == 3 ? 100.0f : 1.0f);
      seeds.push_back({src[i], start});
      const uint32_t one[] = {src[i]};
      const std::vector<float> alone = dijkstra(g, one);
      for (size_t v = 0; v < want.size(); ++v) want[v] = std::min(want[v], alone[v] + start);
    }
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_same_distances(want, dijkstra(g, seeds));
    expect_same_distances(want, delta_stepping(g, seeds));
    expect_same_distances(want, delta_stepping(g, seeds, {.delta = 0.01f * g.mean_weight()}));
  }
}

TEST(DeltaStepping, RejectsBadInput) {
  const EdgeGraph g = graph_from_edges(3, {{0, 1, 1.0f}});
  const uint32_t ok[] = {0}, bad[] = {3};
  EXPECT_THROW(delta_stepping(g, bad), Error);
  EXPECT_THROW(dijkstra(g, bad), Error);
  for (float start : {-1.0f, kInf, std::nanf("")}) {
    const SsspSeed seed[] = {{0, start}};
    EXPECT_THROW(delta_stepping(g, seed), Error) << start;
    EXPECT_THROW(dijkstra(g, seed), Error) << start;
  }
  EXPECT_THROW(delta_stepping(g, ok, {.delta = -1.0f}), Error);
  EXPECT_THROW(delta_stepping(g, ok, {.delta = std::nanf("")}), Error);
  EXPECT_THROW(delta_stepping(g, ok, {.delta = 0.0f, .delta_factor = 0.0f}), Error);
  EdgeGraph negative = graph_from_edges(3, {{0, 1, -1.0f}});
  EXPECT_THROW(delta_stepping(negative, ok), Error);
  EXPECT_THROW(dijkstra(negative, ok), Error);
  EdgeGraph nan_weight = graph_from_edges(3, {{0, 1, std::nanf("")}});
  EXPECT_THROW(delta_stepping(nan_weight, ok), Error);
  EdgeGraph bad_target = g;
  bad_target.targets[0] = 17;
  EXPECT_THROW(delta_stepping(bad_target, ok), Error);
  EdgeGraph bad_offsets = g;
  bad_offsets.offsets = {0, 2, 1, 2};
  EXPECT_THROW(delta_stepping(bad_offsets, ok), Error);
  EdgeGraph short_weights = g;
  short_weights.weights.pop_back();
  EXPECT_THROW(dijkstra(short_weights, ok), Error);
}

TEST(DeltaStepping, ConcurrentCallsInATaskGroupAndOneThread) {
  // Five parts at once, as the curve-skeleton stage runs them.
  std::vector<EdgeGraph> graphs;
  std::vector<std::vector<uint32_t>> sources;
  for (uint32_t p = 0; p < 5; ++p) {
    graphs.push_back(mesh_edge_graph(test::jittered_grid(150 + 20 * p, 100, p + 1)));
    sources.push_back(random_sources(graphs.back().vertex_count(), 1 + p, p));
  }
  std::vector<std::vector<float>> got(5);
  tbb::task_group group;
  for (uint32_t p = 0; p < 5; ++p) group.run([&, p] { got[p] = delta_stepping(graphs[p], sources[p]); });
  group.wait();
  for (uint32_t p = 0; p < 5; ++p) expect_same_distances(dijkstra(graphs[p], sources[p]), got[p]);

  tbb::task_arena single(1);
  std::vector<float> serial;
  single.execute([&] { serial = delta_stepping(graphs[0], sources[0]); });
  EXPECT_EQ(serial, got[0]);
}

#ifdef BODYSKEL_HAVE_MESH_IO
TEST(DeltaStepping, EqualsDijkstraOnRealModels) {
  for (const char* name : {"mh_male", "ninja"}) {
    const std::filesystem::path path = std::filesystem::path(BODYSKEL_SHARED_DIR) / "datasets/real" / name / "mesh.obj";
    if (!std::filesystem::exists(path)) GTEST_SKIP() << path << " not found";
    SCOPED_TRACE(name);
    const Mesh m = load_mesh(path.string());
    const EdgeGraph g = mesh_edge_graph(m);
    ASSERT_GT(g.targets.size(), 0u);
    const auto src = random_sources(g.vertex_count(), 2, 42);
    const auto want = dijkstra(g, src);
    expect_same_distances(want, delta_stepping(g, src));
    expect_same_distances(want, delta_stepping(g, src, {.delta = 0.0f, .delta_factor = 1.0f}));
  }
}
#endif

}  // namespace
}  // namespace bodyskel
