#include "algo/limb_flesh.h"

#include "core/segment.h"

#include <tbb/parallel_for.h>

#include <algorithm>

namespace bodyskel {

namespace {

struct Limb {
  Part part;
  Joint root, middle, narrow;  // shoulder elbow wrist, hip knee ankle
};

constexpr Limb kLimbs[] = {
    {Part::LeftArm, Joint::LeftShoulder, Joint::LeftElbow, Joint::LeftWrist},
    {Part::RightArm, Joint::RightShoulder, Joint::RightElbow, Joint::RightWrist},
    {Part::LeftLeg, Joint::LeftHip, Joint::LeftKnee, Joint::LeftAnkle},
    {Part::RightLeg, Joint::RightHip, Joint::RightKnee, Joint::RightAnkle},
};

}  // namespace

void follow_limb_flesh(const Mesh& mesh, const JointPositions& joints, std::vector<uint8_t>& labels,
                       const LimbFleshOptions& opt) {
  constexpr uint8_t torso = static_cast<uint8_t>(Part::Torso);
  for (const Limb& limb : kLimbs) {
    const uint8_t part = static_cast<uint8_t>(limb.part);
    const Vec3 &a = joints[limb.root], &b = joints[limb.middle], &c = joints[limb.narrow];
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
