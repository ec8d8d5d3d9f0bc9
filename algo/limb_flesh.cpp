#include "algo/limb_flesh.h"

#include "core/segment.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace bodyskel {

void follow_limb_flesh(const Mesh& mesh, const JointPositions& joints, std::vector<uint8_t>& labels,
                       const LimbFleshOptions& opt) {
  constexpr uint8_t torso = static_cast<uint8_t>(Part::Torso);
  for (int q = 1; q < kPartCount; ++q) {
    const uint8_t part = static_cast<uint8_t>(q);
    // Root, middle and narrow joint: shoulder elbow wrist, hip knee ankle.
    const std::span<const Joint> chain = limb_chain(static_cast<Part>(q));
    const Vec3 &a = joints[chain[0]], &b = joints[chain[1]], &c = joints[chain[2]];
    std::vector<float> near;
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v)
      if (labels[v] == part) {
        const SegmentPoint s = nearest_on_segment(mesh.positions[v], a, b);
        if (s.t >= opt.radius_from && s.t <= opt.radius_to) near.push_back(s.distance);
      }
    if (near.empty()) continue;  // a degenerate bone: leave the cut as it is
    std::nth_element(near.begin(), near.begin() + static_cast<long>(near.size() / 2), near.end());
    const float radius = opt.tolerance * near[near.size() / 2];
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
