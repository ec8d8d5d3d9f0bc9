#include "algo/limb_flesh.h"

#include "core/line_fit.h"
#include "core/segment.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace bodyskel {

namespace {

struct Bone {
  Vec3 a, b;
};

// The upper bone a -> b moved onto the line through the limb's round axis nodes along it
// (see LimbFleshOptions); the bone itself when too few qualify.
Bone flesh_axis(const PartSkeleton& limb, const Bone& bone, const LimbFleshOptions& opt) {
  std::vector<Vec3> nodes;
  for (size_t i = 0, n = limb.axis_count(); i < n; ++i) {
    const SkeletonNode& node = limb.nodes[i];
    const float t = nearest_on_segment(node.position, bone.a, bone.b).t;
    if (t >= opt.axis_from && t <= opt.axis_to && node.radius_spread < opt.max_spread * node.radius_mean)
      nodes.push_back(node.position);
  }
  if (nodes.size() < opt.min_axis_nodes) return bone;
  const std::optional<Line> line = fit_line(nodes);
  if (!line) return bone;
  return {line->project(bone.a), line->project(bone.b)};
}

// The distance below which half of the samples' weight lies (of their count when they
// weigh nothing: points without triangles).
float weighted_median(std::vector<std::pair<float, float>>& distance_weight) {
  std::sort(distance_weight.begin(), distance_weight.end());
  double total = 0;
  for (const auto& [d, w] : distance_weight) total += w;
  if (total <= 0) return distance_weight[distance_weight.size() / 2].first;
  double below = 0;
  for (const auto& [d, w] : distance_weight)
    if ((below += w) >= 0.5 * total) return d;
  return distance_weight.back().first;
}

}  // namespace

void follow_limb_flesh(const Mesh& mesh, const JointPositions& joints, const CurveSkeleton& skeleton,
                       std::vector<uint8_t>& labels, const LimbFleshOptions& opt) {
  constexpr uint8_t torso = static_cast<uint8_t>(Part::Torso);
  const std::vector<float> area = vertex_areas(mesh);
  for (int q = 1; q < kPartCount; ++q) {
    const uint8_t part = static_cast<uint8_t>(q);
    // Root, middle and narrow joint: shoulder elbow wrist, hip knee ankle.
    const std::span<const Joint> chain = limb_chain(static_cast<Part>(q));
    const Bone upper = flesh_axis(skeleton[static_cast<Part>(q)], {joints[chain[0]], joints[chain[1]]}, opt);
    const Vec3 &a = upper.a, &b = upper.b, &c = joints[chain[2]];
    std::vector<std::pair<float, float>> near;  // distance from the bone, vertex area
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
      if (labels[v] == part) {
        const SegmentPoint s = nearest_on_segment(mesh.positions[v], a, b);
        if (s.t >= opt.radius_from && s.t <= opt.radius_to) near.emplace_back(s.distance, area[v]);
      }
    if (near.empty()) continue;  // a degenerate bone: leave the cut as it is
    const float radius = opt.tolerance * weighted_median(near);
    // Each vertex reads and writes only its own label: the order does not matter.
    tbb::parallel_for(uint32_t(0), mesh.vertex_count(), [&](uint32_t v) {
      const uint8_t label = labels[v];
      if (label != torso && label != part) return;
      const Vec3& p = mesh.positions[v];
      const SegmentPoint s = nearest_on_segment(p, a, b);
      if (label == torso && s.distance < radius)
        labels[v] = part;
      else if (label == part && s.distance > radius && s.t < 0.5f && s.distance < nearest_on_segment(p, b, c).distance)
        labels[v] = torso;
    });
  }
}

}  // namespace bodyskel
