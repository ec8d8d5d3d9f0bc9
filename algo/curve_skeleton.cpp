#include "algo/curve_skeleton.h"

#include "algo/polylines.h"
#include "algo/sssp.h"
#include "core/error.h"

#include <tbb/parallel_for.h>
#include <tbb/task_group.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace bodyskel {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();
// Shells smaller than this (vertices) are crumbs, not worth a bridge.
constexpr uint32_t kMinShell = 8;
constexpr size_t kBridgeSamples = 2000;

// Connected pieces of the part's graph, as lists of vertices.
std::vector<std::vector<uint32_t>> graph_components(const EdgeGraph& g, const std::vector<uint8_t>& keep) {
  std::vector<uint32_t> comp(g.vertex_count(), UINT32_MAX);
  std::vector<std::vector<uint32_t>> out;
  std::vector<uint32_t> stack;
  for (uint32_t s = 0; s < g.vertex_count(); ++s) {
    if (!keep[s] || comp[s] != UINT32_MAX) continue;
    out.emplace_back();
    comp[s] = static_cast<uint32_t>(out.size() - 1);
    stack.push_back(s);
    while (!stack.empty()) {
      uint32_t v = stack.back();
      stack.pop_back();
      out.back().push_back(v);
      for (uint32_t e = g.offsets[v]; e < g.offsets[v + 1]; ++e)
        if (comp[g.targets[e]] == UINT32_MAX) comp[g.targets[e]] = comp[s], stack.push_back(g.targets[e]);
    }
  }
  return out;
}

std::vector<uint32_t> subsample(const std::vector<uint32_t>& v, size_t at_most) {
  if (v.size() <= at_most) return v;
  std::vector<uint32_t> out;
  const double step = static_cast<double>(v.size()) / static_cast<double>(at_most);
  for (size_t i = 0; i < at_most; ++i) out.push_back(v[static_cast<size_t>(i * step)]);
  return out;
}

// Geodesic distance from `source` over the part, bridging shells (see header).
std::vector<float> part_distances(const Mesh& mesh, const EdgeGraph& g, const std::vector<uint8_t>& keep,
                                  uint32_t source, const DeltaSteppingOptions& opt) {
  const uint32_t src[1] = {source};
  std::vector<float> dist = delta_stepping(g, src, opt);
  std::vector<std::vector<uint32_t>> shells = graph_components(g, keep);
  std::sort(shells.begin(), shells.end(), [](const auto& a, const auto& b) { return a.size() > b.size(); });
  std::vector<uint32_t> reached;
  for (uint32_t v = 0; v < dist.size(); ++v)
    if (keep[v] && dist[v] < kInf) reached.push_back(v);
  for (const auto& shell : shells) {
    if (shell.size() < kMinShell || dist[shell[0]] < kInf) continue;
    const std::vector<uint32_t> from = subsample(reached, kBridgeSamples), to = subsample(shell, kBridgeSamples / 4);
    // Each sample continues the distance of its nearest reached sample across the straight
    // gap. Not the least reached distance plus gap over all samples: that jumps through the
    // air from wherever the reached distances are low, so next to a crumpled patch (whose
    // edge paths run far longer than straight lines) the shell's distances fell among the
    // patch's and its isolines among the patch's pieces.
    std::vector<SsspSeed> seeds;
    for (uint32_t v : to) {
      float gap = kInf, at = 0;
      for (uint32_t u : from)
        if (const float d = (mesh.positions[u] - mesh.positions[v]).norm(); d < gap) gap = d, at = dist[u];
      seeds.push_back({v, at + gap});
    }
    const std::vector<float> local = delta_stepping(g, seeds, opt);
    for (uint32_t v : shell)
      if (local[v] < kInf) dist[v] = local[v], reached.push_back(v);
  }
  return dist;
}

// Calls f(a, b) for every segment of the piece, its closing one too.
template <typename F>
void for_each_segment(const Polyline& p, F f) {
  for (size_t i = 0; i + 1 < p.points.size(); ++i) f(p.points[i], p.points[i + 1]);
  if (p.closed && p.points.size() > 1) f(p.points.back(), p.points.front());
}

float piece_length(const Polyline& p) {
  float len = 0;
  for_each_segment(p, [&](const Vec3& a, const Vec3& b) { len += (b - a).norm(); });
  return len;
}

// The node of one isoline from its main pieces: the longest piece when it is closed;
// otherwise the open pieces at least kArcShare of its length, since a ring the part
// boundary cuts (the torso between a T-pose's shoulder cuts, a limb's root) falls into
// arcs, and one arc's mean lies on the surface, not on the axis. (Torso nodes of T-poses:
// 1.8-2.6 % -> 0.8-1.6 % of stature from the bones.)
constexpr float kArcShare = 0.25f;  // arcs of one cut ring are of a size; crumbs are not

// A closed isoline piece of fewer points than this circles a vertex or two: a local
// maximum of the edge-graph distance, where a vertex sticks out farther than its
// neighbours' spacing (a dense scan's noise). No finger and no shell's rim: it counts
// neither among the isoline's pieces nor in its size. On the seven real models split to
// 0.9-1.8M triangles with noise of 0.03 % of their height (scripts/dense_scan.py) such
// crumbs sent the wrist search past them: 1.63 -> 1.54 % mean core (2026-12-13); the real
// set's score as before, the README's archives the same or up to 0.07 % better.
constexpr size_t kCrumbPoints = 8;

// The node's centre and radius are moments of the pieces as curves, weighted by length,
// not means over their points: an isoline crosses as many edges as the mesh has there,
// and a densely meshed patch on one side of a limb pulled the point mean toward it (a
// patch of 16 x the density over a hip moved the hips by 1-2 % of stature).
SkeletonNode node_of(const std::vector<const Polyline*>& main, float distance, uint32_t pieces) {
  SkeletonNode node;
  node.distance = distance;
  node.pieces = pieces;
  node.closed = main.size() == 1 && main[0]->closed;
  Vec3d sum = Vec3d::Zero();
  double length = 0;
  for (const Polyline* piece : main) {
    float piece_len = 0;  // summed as piece_length sums it, so perimeter matches total_length
    for_each_segment(*piece, [&](const Vec3& a, const Vec3& b) {
      const float l = (b - a).norm();
      piece_len += l;
      sum += 0.5 * static_cast<double>(l) * (a + b).cast<double>();
      length += l;
    });
    node.perimeter += piece_len;
  }
  // Pieces of one point each (length 0): their points' mean.
  if (!(length > 0)) {
    size_t n = 0;
    for (const Polyline* piece : main) {
      for (const Vec3& p : piece->points) sum += p.cast<double>();
      n += piece->points.size();
    }
    node.position = (sum / static_cast<double>(std::max<size_t>(n, 1))).cast<float>();
    return node;
  }
  node.position = (sum / length).cast<float>();
  // |point - centre| over each segment, taken at its ends: their mean, and the mean of
  // their squares, weighted by the segment's length.
  double s = 0, s2 = 0;
  for (const Polyline* piece : main)
    for_each_segment(*piece, [&](const Vec3& a, const Vec3& b) {
      const double l = (b - a).norm(), ra = (a - node.position).norm(), rb = (b - node.position).norm();
      s += 0.5 * l * (ra + rb), s2 += 0.5 * l * (ra * ra + rb * rb);
    });
  const double mean = s / length;
  node.radius_mean = static_cast<float>(mean);
  node.radius_spread = static_cast<float>(std::sqrt(std::max(0.0, s2 / length - mean * mean)));
  return node;
}

PartSkeleton part_skeleton(const Mesh& mesh, const Csr& adjacency, const Segmentation& seg, Part part, uint32_t source,
                           const LevelSetEngine& engine, const CurveSkeletonOptions& opt) {
  PartSkeleton out;
  out.part = part;
  out.source = source;
  std::vector<uint8_t> keep(mesh.vertex_count());
  for (uint32_t v = 0; v < keep.size(); ++v) keep[v] = seg.vertex_part[v] == static_cast<uint8_t>(part);
  const EdgeGraph graph = mesh_edge_graph(mesh, adjacency, keep);
  DeltaSteppingOptions sssp;
  sssp.delta = opt.delta;
  std::vector<float> dist = part_distances(mesh, graph, keep, source, sssp);
  std::vector<uint32_t> tris;
  for (uint32_t t = 0; t < mesh.triangle_count(); ++t) {
    const Tri& f = mesh.triangles[t];
    if (keep[f[0]] && keep[f[1]] && keep[f[2]]) tris.push_back(t);
  }
  for (uint32_t v = 0; v < dist.size(); ++v)
    if (keep[v] && dist[v] < kInf) out.max_distance = std::max(out.max_distance, dist[v]);
  if (!(out.max_distance > 0) || tris.empty()) return out;
  LevelSpacing spacing;
  spacing.step = out.max_distance / static_cast<float>(opt.isolines);
  spacing.first = spacing.step;
  spacing.count = opt.isolines - 1;
  const LevelSets sets = engine.compute(LevelSetQuery::isolines(mesh, dist, spacing, tris));
  const std::vector<std::vector<Polyline>> pieces = chain_polylines(sets);
  for (uint32_t k = 0; k < spacing.count; ++k) {
    if (pieces[k].empty()) continue;
    std::vector<float> length(pieces[k].size());
    size_t longest_index = 0;
    for (size_t i = 0; i < pieces[k].size(); ++i) {
      length[i] = piece_length(pieces[k][i]);
      if (length[i] > length[longest_index]) longest_index = i;
    }
    const Polyline* longest = &pieces[k][longest_index];
    const float best = length[longest_index];
    float total = 0;
    uint32_t counted = 0;
    for (size_t i = 0; i < pieces[k].size(); ++i)
      if (i == longest_index || !(pieces[k][i].closed && pieces[k][i].points.size() < kCrumbPoints))
        total += length[i], ++counted;
    std::vector<const Polyline*> main = {longest};
    if (!longest->closed) {
      main.clear();
      for (size_t i = 0; i < pieces[k].size(); ++i)
        if (!pieces[k][i].closed && length[i] >= kArcShare * best) main.push_back(&pieces[k][i]);
    }
    out.nodes.push_back(node_of(main, spacing.value(k), counted));
    out.nodes.back().total_length = total;
  }
  return out;
}

uint32_t nearest_axis_node(const PartSkeleton& s, const Vec3& p) {
  uint32_t best = 0;
  const size_t axis = s.axis_count();
  for (uint32_t i = 1; i < axis; ++i)
    if ((s.nodes[i].position - p).squaredNorm() < (s.nodes[best].position - p).squaredNorm()) best = i;
  return best;
}

}  // namespace

size_t PartSkeleton::axis_count() const {
  for (size_t n = nodes.size(); n > 0; --n)
    if (nodes[n - 1].closed) return n;
  return nodes.size();
}

std::vector<std::vector<Vec3>> CurveSkeleton::polylines() const {
  std::vector<std::vector<Vec3>> out;
  const PartSkeleton& torso = parts[static_cast<int>(Part::Torso)];
  for (int p = 0; p < kPartCount; ++p) {
    std::vector<Vec3> line;
    const size_t axis = parts[p].axis_count();
    for (size_t i = 0; i < axis; ++i) line.push_back(parts[p].nodes[i].position);
    if (p != static_cast<int>(Part::Torso) && !torso.nodes.empty() && !line.empty())
      line.push_back(torso.nodes[attach[p]].position);
    if (line.size() > 1) out.push_back(std::move(line));
  }
  return out;
}

CurveSkeleton extract_curve_skeleton(const Mesh& mesh, const Segmentation& seg, const LevelSetEngine& engine,
                                     const CurveSkeletonOptions& opt) {
  return extract_curve_skeleton(mesh, vertex_adjacency(mesh), seg, engine, opt);
}

CurveSkeleton extract_curve_skeleton(const Mesh& mesh, const Csr& adjacency, const Segmentation& seg,
                                     const LevelSetEngine& engine, const CurveSkeletonOptions& opt) {
  if (opt.isolines < 4) throw Error("curve skeleton: need at least 4 isolines per part");
  CurveSkeleton sk;
  const std::array<uint32_t, kPartCount> sources = {seg.head_top, seg.hand_tip[0], seg.hand_tip[1], seg.foot_tip[0],
                                                    seg.foot_tip[1]};
  tbb::task_group group;
  for (int p = 0; p < kPartCount; ++p)
    group.run([&, p] { sk.parts[p] = part_skeleton(mesh, adjacency, seg, static_cast<Part>(p), sources[p], engine, opt); });
  group.wait();
  for (int p = 0; p < kPartCount; ++p)
    if (sk.parts[p].nodes.size() < 3)
      throw NotHumanoidError("curve skeleton", "the " + std::string(part_name(static_cast<Part>(p))) +
                                                   " gave " + std::to_string(sk.parts[p].nodes.size()) +
                                                   " isoline nodes; it is too small or not a limb");
  const PartSkeleton& torso = sk.parts[static_cast<int>(Part::Torso)];
  for (int p = 1; p < kPartCount; ++p) {
    const PartSkeleton& limb = sk.parts[p];
    const bool leg = p == static_cast<int>(Part::LeftLeg) || p == static_cast<int>(Part::RightLeg);
    // Legs hang from the bottom of the torso; arms from the torso node nearest their root.
    sk.attach[p] = leg ? static_cast<uint32_t>(torso.axis_count() - 1)
                       : nearest_axis_node(torso, limb.nodes[limb.axis_count() - 1].position);
  }
  return sk;
}

}  // namespace bodyskel
