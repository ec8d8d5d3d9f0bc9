#include "pipeline/extract.h"

#include "algo/inside_test.h"
#include "algo/limb_flesh.h"
#include "algo/mesh_bvh.h"
#include "algo/scan_noise.h"
#include "algo/specks.h"
#include "core/error.h"

#include <chrono>
#include <exception>
#include <optional>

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
  if (pieces.separate_bodies)
    throw NotHumanoidError("pieces", "besides the body the mesh holds " + std::to_string(pieces.separate_bodies) +
                                         " more piece(s) of a body's size apart from it (two people side by "
                                         "side, or a body beside an object as large): crop the file to one body");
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
  if (pieces.dropped_rods)
    r.warnings.push_back(std::to_string(pieces.dropped_rods) + " slender piece(s) (" +
                         std::to_string(pieces.dropped_rod_vertices) +
                         " vertices: a staff, a pole or a blade apart from the body) ignored as not the body");
  if (const uint32_t specks =
          pieces.dropped_pieces - pieces.dropped_sheets - pieces.dropped_rods - pieces.dropped_beneath)
    r.warnings.push_back(std::to_string(specks) + " small floating piece(s) (" +
                         std::to_string(pieces.dropped_vertices - pieces.dropped_sheet_vertices -
                                        pieces.dropped_rod_vertices - pieces.dropped_beneath_vertices) +
                         " vertices) ignored as specks");
  OrientationOptions orientation = opt.orientation;
  if (!orientation.floor_normal) orientation.floor_normal = pieces.ground_normal;
  r.frame = find_body_frame(body, engine, orientation);
  clock.lap("orientation");

  // One adjacency for the smoothing, the labels and the five part graphs (smoothing moves
  // vertices, not edges; the canonical copy keeps them).
  const Csr adjacency = vertex_adjacency(body);
  // Noise of a consumer sensor (0.3-0.5 % of stature) frays the feet's section until no
  // foot reaches ahead of the shins, and the facing falls back on the shanks. A dense
  // scan's smoothed copy (algo/scan_noise) is then oriented too, and where it shows the
  // feet their facing is taken; the rest of the frame stays the surface's own.
  if (r.frame.forward_uncertain()) {
    Mesh smoothed = body;
    if (smooth_scan_noise(smoothed, adjacency, r.frame.stature, opt.scan_noise)) {
      const BodyFrame seen = find_body_frame(smoothed, engine, orientation);
      if (seen.forward_source == "feet") {
        if (seen.forward.dot(r.frame.forward) < 0) r.frame = reversed_facing(r.frame);
        r.frame.forward_source = "feet, smoothed";
      }
    }
  }
  SegmentationOptions seg_opt = opt.segmentation;
  JointOptions joint_opt = opt.joints;
  if (opt.hip_height) {
    const float f = opt.hip_height->fraction ? opt.hip_height->value
                                             : opt.hip_height->value / r.frame.stature;
    seg_opt.hip_height = joint_opt.hip_height = f;
  }
  // The body in a frame: its canonical copy, smoothed if it is a dense scan, segmented.
  struct Framed {
    BodyFrame frame;
    Mesh canonical;
    bool scan_smoothed = false;
    Segmentation segmentation;
  };
  const auto read_in = [&](const BodyFrame& frame, StageClock* laps) {
    Framed f{frame, canonical_copy(body, frame), false, {}};
    f.scan_smoothed = smooth_scan_noise(f.canonical, adjacency, frame.stature, opt.scan_noise);
    if (laps) laps->lap("smoothing");
    f.segmentation = segment_body(f.canonical, adjacency, frame.stature, engine, seg_opt);
    return f;
  };
  // An up sign from the surface's balance alone is a guess (BodyFrame::up_sign_guessed):
  // where the slices read no legs that way up, or no body at all, the body is read the
  // other way up too and taken so if its legs are read there (a dress to the floor on a
  // scan that lost its soles puts more surface below mid-height). Not for a tilted up: the
  // reversed read takes an input axis.
  const auto legs_read = [](const Segmentation& s) {
    return s.crotch_source == "slices" || s.crotch_source == "inner shell";
  };
  const bool may_reverse = r.frame.up_sign_guessed() && r.frame.up_source.find("tilted") == std::string::npos;
  std::optional<Framed> read;
  std::exception_ptr failure;
  try {
    read = read_in(r.frame, &clock);
  } catch (const NotHumanoidError&) {
    if (!may_reverse) throw;
    failure = std::current_exception();
  }
  if (may_reverse && (!read || !legs_read(read->segmentation))) {
    OrientationOptions reversed = orientation;
    reversed.up = SignedAxis{r.frame.up.axis, -r.frame.up.sign};
    try {
      Framed other = read_in(find_body_frame(body, engine, reversed), nullptr);
      if (legs_read(other.segmentation)) {
        other.frame.up_source = "legs";
        read = std::move(other);
      }
    } catch (const NotHumanoidError&) {
      // No body that way up either: the first reading (or its error) stands.
    }
  }
  if (!read) std::rethrow_exception(failure);
  r.frame = read->frame;
  Mesh canonical = std::move(read->canonical);
  r.scan_smoothed = read->scan_smoothed;
  r.segmentation = std::move(read->segmentation);
  clock.lap("segmentation");
  if (r.frame.up_sign_guessed())
    r.warnings.push_back("no feet or legs show at either end and the file declares no up axis: up was guessed "
                         "from the surface's balance; pass --up if the result stands upside down");
  if (r.frame.forward_uncertain())
    r.warnings.push_back("no feet reach ahead of the shins (cut off or hidden at the floor?): the facing direction "
                         "came from the shanks' lean and, with left and right, may be reversed; check preview.svg "
                         "or pass --forward");

  r.skeleton = extract_curve_skeleton(canonical, adjacency, r.segmentation, engine, opt.skeleton);
  clock.lap("curve_skeleton");

  const TriangleBvh bvh(canonical);
  std::optional<InsideTest> inside;
  if (opt.refine) inside.emplace(canonical, bvh);
  JointResult joints = place_joints(canonical, r.frame.stature, r.segmentation, r.skeleton,
                                    {&bvh, inside ? &*inside : nullptr}, joint_opt);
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
