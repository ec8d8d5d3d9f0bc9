#include "pipeline/extract.h"

#include "algo/inside_test.h"
#include "algo/limb_flesh.h"
#include "algo/mesh_bvh.h"
#include "algo/scan_noise.h"
#include "algo/specks.h"

#include <chrono>

namespace bodyskel {

namespace {

class StageClock {
 public:
  explicit StageClock(std::vector<StageTiming>& out) : out_(out), start_(std::chrono::steady_clock::now()) {}
  void lap(const char* stage) {
    const auto now = std::chrono::steady_clock::now();
    out_.push_back({stage, std::chrono::duration<double>(now - start_).count()});
    start_ = now;
  }

 private:
  std::vector<StageTiming>& out_;
  std::chrono::steady_clock::time_point start_;
};

// Vertex indices of the body without its specks back to the input's; specks get no part.
void to_input_vertices(ExtractResult& r, const BodyPieces& pieces, uint32_t input_vertices) {
  Segmentation& s = r.segmentation;
  std::vector<uint8_t> part(input_vertices, kNoPart);
  for (uint32_t v = 0; v < pieces.input_vertex.size(); ++v) part[pieces.input_vertex[v]] = s.vertex_part[v];
  s.vertex_part = std::move(part);
  for (int side = 0; side < 2; ++side) {
    s.hand_tip[side] = pieces.input_vertex[s.hand_tip[side]];
    s.foot_tip[side] = pieces.input_vertex[s.foot_tip[side]];
  }
  s.head_top = pieces.input_vertex[s.head_top];
  for (PartSkeleton& p : r.skeleton.parts) p.source = pieces.input_vertex[p.source];
}

}  // namespace

std::vector<std::vector<Vec3>> ExtractResult::skeleton_polylines() const {
  std::vector<std::vector<Vec3>> lines = skeleton.polylines();
  for (auto& line : lines)
    for (Vec3& p : line) p = frame.to_input(p);
  return lines;
}

ExtractResult extract_skeleton(const Mesh& mesh, const LevelSetEngine& engine, const ExtractOptions& opt) {
  ExtractResult r;
  StageClock clock(r.timings);
  const BodyPieces pieces = drop_specks(mesh);
  const Mesh& body = pieces.dropped_any() ? pieces.mesh : mesh;
  if (pieces.ground_triangles)
    r.warnings.push_back("a ground plane (" + std::to_string(pieces.ground_triangles) + " triangles, " +
                         std::to_string(pieces.ground_vertices) +
                         " vertices on nothing else: a floor or a wall the scan kept) ignored as not the body");
  if (pieces.dropped_beneath)
    r.warnings.push_back(std::to_string(pieces.dropped_beneath) + " piece(s) beneath the ground plane (" +
                         std::to_string(pieces.dropped_beneath_vertices) +
                         " vertices: a platform under the feet) ignored as not the body");
  if (pieces.dropped_sheets)
    r.warnings.push_back(std::to_string(pieces.dropped_sheets) + " flat sheet(s) (" +
                         std::to_string(pieces.dropped_sheet_vertices) +
                         " vertices: a floor, a wall or a card) ignored as not the body");
  if (const uint32_t specks = pieces.dropped_pieces - pieces.dropped_sheets - pieces.dropped_beneath)
    r.warnings.push_back(std::to_string(specks) + " small floating piece(s) (" +
                         std::to_string(pieces.dropped_vertices - pieces.dropped_sheet_vertices -
                                        pieces.dropped_beneath_vertices) +
                         " vertices) ignored as specks");
  OrientationOptions orientation = opt.orientation;
  if (!orientation.floor_normal) orientation.floor_normal = pieces.ground_normal;
  r.frame = find_body_frame(body, engine, orientation);
  if (r.frame.forward_uncertain())
    r.warnings.push_back("no feet reach ahead of the shins (cut off or hidden at the floor?): the facing direction "
                         "came from the shanks' lean and, with left and right, may be reversed; check preview.svg "
                         "or pass --forward");
  Mesh canonical = canonical_copy(body, r.frame);
  clock.lap("orientation");

  // One adjacency for the smoothing, the labels and the five part graphs (smoothing moves
  // vertices, not edges).
  const Csr adjacency = vertex_adjacency(canonical);
  r.scan_smoothed = smooth_scan_noise(canonical, adjacency, r.frame.stature, opt.scan_noise);
  clock.lap("smoothing");

  SegmentationOptions seg_opt = opt.segmentation;
  JointOptions joint_opt = opt.joints;
  if (opt.hip_height) {
    const float f = opt.hip_height->fraction ? opt.hip_height->value
                                             : opt.hip_height->value / r.frame.stature;
    seg_opt.hip_height = joint_opt.hip_height = f;
  }
  r.segmentation = segment_body(canonical, adjacency, r.frame.stature, engine, seg_opt);
  clock.lap("segmentation");

  r.skeleton = extract_curve_skeleton(canonical, adjacency, r.segmentation, engine, opt.skeleton);
  clock.lap("curve_skeleton");

  std::optional<TriangleBvh> bvh;
  std::optional<InsideTest> inside;
  if (opt.refine) {
    bvh.emplace(canonical);
    inside.emplace(canonical, *bvh);
  }
  JointResult joints = place_joints(canonical, r.frame.stature, r.segmentation, r.skeleton,
                                    inside ? &*inside : nullptr, joint_opt);
  r.canonical_joints = joints.joints;
  for (int j = 0; j < kJointCount; ++j) r.joints.position[j] = r.frame.to_input(joints.joints.position[j]);
  r.bones_outside = joints.bones_outside;
  follow_limb_flesh(canonical, joints.joints, r.skeleton, r.segmentation.vertex_part);
  clock.lap("joints");

  if (pieces.dropped_any()) to_input_vertices(r, pieces, mesh.vertex_count());
  r.warnings.insert(r.warnings.end(), r.segmentation.warnings.begin(), r.segmentation.warnings.end());
  r.warnings.insert(r.warnings.end(), joints.warnings.begin(), joints.warnings.end());
  return r;
}

}  // namespace bodyskel
