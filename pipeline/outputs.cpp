#include "pipeline/outputs.h"

#include "core/error.h"
#include "export/bvh_writer.h"
#include "export/collada_rig_writer.h"
#include "export/gltf_writer.h"
#include "export/preview_svg.h"
#include "export/rig.h"
#include "export/skin_weights.h"
#include "io/file_util.h"
#include "io/number_text.h"

#include <tbb/task_group.h>

#include <filesystem>
#include <optional>
#include <ostream>

namespace bodyskel {

namespace {

nlohmann::json vec(const Vec3& p) { return nlohmann::json::array({p.x(), p.y(), p.z()}); }

// A position of the mesh (a joint, a skeleton node) in the file's coordinates.
nlohmann::json file_vec(const Mesh& mesh, const Vec3& p) {
  const Vec3d q = mesh.meta.file_point(p);
  return nlohmann::json::array({q.x(), q.y(), q.z()});
}

void write_json(const std::string& path, const nlohmann::json& j) {
  write_atomically(path, [&](std::ostream& os) { os << j.dump(1) << '\n'; });
}

void write_curve_skeleton(const std::string& dir, const Mesh& mesh, const ExtractResult& r) {
  const auto lines = r.skeleton_polylines();
  write_atomically(dir + "/curve_skeleton.obj", [&](std::ostream& os) {
    os << "# bodyskel curve skeleton: one polyline per body part, ending at its attachment\n";
    size_t base = 1;
    std::string v;
    for (const auto& line : lines) {
      for (const Vec3& p : line) {
        v.assign(1, 'v');
        for (int k = 0; k < 3; ++k) {
          v += ' ';
          append_coordinate(v, mesh.meta.origin[k], p[k]);
        }
        os << v << '\n';
      }
      os << 'l';
      for (size_t i = 0; i < line.size(); ++i) os << ' ' << base + i;
      os << '\n';
      base += line.size();
    }
  });
  nlohmann::json parts = nlohmann::json::object();
  for (int p = 0; p < kPartCount; ++p) {
    const PartSkeleton& part = r.skeleton.parts[p];
    nlohmann::json nodes = nlohmann::json::array();
    for (const SkeletonNode& n : part.nodes)
      nodes.push_back({{"position", file_vec(mesh, r.frame.to_input(n.position))},
                       {"geodesic", n.distance},
                       {"perimeter", n.perimeter},
                       {"closed", n.closed},
                       {"pieces", n.pieces},
                       {"radius_mean", n.radius_mean},
                       {"radius_spread", n.radius_spread}});
    parts[std::string(part_name(static_cast<Part>(p)))] = {
        {"source_vertex", part.source}, {"max_geodesic", part.max_distance}, {"nodes", nodes},
        {"axis_nodes", part.axis_count()},
        {"attached_to_torso_node", p == 0 ? nlohmann::json(nullptr) : nlohmann::json(r.skeleton.attach[p])}};
  }
  write_json(dir + "/curve_skeleton.json", {{"parts", parts}});
}

void write_debug(const std::string& dir, const Mesh& mesh, const ExtractResult& r) {
  // Parts coloured: torso grey, left arm red, right arm green, left leg blue, right leg yellow.
  static const uint8_t kColors[kPartCount + 1][3] = {
      {160, 160, 160}, {220, 50, 50}, {50, 180, 60}, {50, 90, 220}, {230, 200, 40}, {0, 0, 0}};
  // In the file's coordinates: as floats, or as doubles where float cannot hold them.
  const bool far = !mesh.meta.origin.isZero();
  const char* type = far ? "double" : "float";
  write_atomically(dir + "/labels.ply", [&](std::ostream& os) {
    os << "ply\nformat binary_little_endian 1.0\ncomment bodyskel part labels\n"
       << "element vertex " << mesh.vertex_count() << "\nproperty " << type << " x\nproperty " << type
       << " y\nproperty " << type << " z\n"
       << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar part\n"
       << "element face " << mesh.triangle_count() << "\nproperty list uchar uint vertex_indices\nend_header\n";
    for (uint32_t v = 0; v < mesh.vertex_count(); ++v) {
      if (far) {
        const Vec3d p = mesh.meta.file_point(mesh.positions[v]);
        os.write(reinterpret_cast<const char*>(p.data()), 24);
      } else {
        os.write(reinterpret_cast<const char*>(mesh.positions[v].data()), 12);
      }
      const uint8_t part = r.segmentation.vertex_part[v];
      os.write(reinterpret_cast<const char*>(kColors[std::min<int>(part, kPartCount)]), 3);
      os.put(static_cast<char>(part));
    }
    for (const Tri& t : mesh.triangles) {
      os.put(3);
      os.write(reinterpret_cast<const char*>(t.data()), 12);
    }
  });
  const Segmentation& s = r.segmentation;
  nlohmann::json planes = nlohmann::json::array();
  for (const SlicePlaneStats& p : s.profile)
    planes.push_back({{"height", p.height}, {"loops", p.loops}, {"regions", p.regions}, {"areas", p.region_areas}});
  auto method = [](ArmMethod m) {
    switch (m) {
      case ArmMethod::Vertical: return "horizontal slices";
      case ArmMethod::Raised: return "horizontal slices, raised: lateral slices at the shoulder";
      case ArmMethod::Lateral: return "lateral slices";
    }
    return "";
  };
  write_json(dir + "/slice_profile.json",
             {{"frame", "canonical: +x anatomical right, +y forward, +z up, z = 0 at the lowest point; input units"},
              {"stature", r.frame.stature},
              {"crotch_height", s.crotch_z},
              {"crotch_source", s.crotch_source},
              {"armpit_height", {{"left", s.armpit_z[0]}, {"right", s.armpit_z[1]}}},
              {"shoulder_boundary_x", {{"left", s.shoulder_boundary_x[0]}, {"right", s.shoulder_boundary_x[1]}}},
              {"arm_method", {{"left", method(s.arm_method[0])}, {"right", method(s.arm_method[1])}}},
              {"arm_degrees", {{"left", s.arm_degrees[0]}, {"right", s.arm_degrees[1]}}},
              {"planes", planes}});
}

}  // namespace

nlohmann::json joints_json(const Mesh& mesh, const ExtractResult& r) {
  nlohmann::json joints = nlohmann::json::object(), parents = nlohmann::json::object();
  for (int j = 0; j < kJointCount; ++j) {
    const Joint joint = static_cast<Joint>(j);
    joints[std::string(joint_name(joint))] = file_vec(mesh, r.joints[joint]);
    if (auto p = joint_parent(joint)) parents[std::string(joint_name(joint))] = std::string(joint_name(*p));
  }
  nlohmann::json timings = nlohmann::json::object();
  for (const StageTiming& t : r.timings) timings[t.stage] = t.seconds;
  const std::string units = mesh.meta.unit_name.empty() ? "unspecified" : mesh.meta.unit_name;
  return {{"joints", joints},
          {"parents", parents},
          {"units", units},
          {"unit_meters", mesh.meta.unit_meters ? nlohmann::json(*mesh.meta.unit_meters) : nlohmann::json(nullptr)},
          {"up_axis", r.frame.up.name()},
          {"frame",
           {{"up", vec(r.frame.rotation.row(2).transpose())},
            {"forward", vec(r.frame.forward)},
            {"anatomical_left", vec(r.frame.left)},
            {"up_source", r.frame.up_source},
            {"forward_source", r.frame.forward_source},
            {"forward_uncertain", r.frame.forward_uncertain()},
            {"stature", r.frame.stature}}},
          {"source", mesh.meta.source_path},
          {"bones_outside", r.bones_outside},
          {"scan_smoothed", r.scan_smoothed},
          {"warnings", r.warnings},
          {"timings", timings}};
}

void write_outputs(const std::string& out_dir, const Mesh& mesh, const ExtractResult& r, const OutputOptions& opt) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) throw OutputError(out_dir, "cannot create the output folder: " + ec.message());
  write_curve_skeleton(out_dir, mesh, r);
  if (opt.debug) write_debug(out_dir, mesh, r);
  if (opt.glb || opt.dae || opt.bvh || opt.svg) {
    const std::optional<JointNaming> naming = parse_joint_naming(opt.naming);
    if (!naming) throw OutputError(out_dir, "unknown joint naming '" + opt.naming + "' (bodyskel, mixamo, smpl)");
    RigInput rig;
    rig.mesh = &mesh;
    rig.joints = r.joints;
    rig.vertex_part = r.segmentation.vertex_part;
    rig.curve_skeleton = r.skeleton_polylines();
    rig.up = r.frame.up;
    rig.up_direction = Vec3(r.frame.rotation.row(2).transpose());
    rig.forward = r.frame.forward;
    rig.declared_up = mesh.meta.declared_up;
    rig.unit_meters = mesh.meta.unit_meters;
    rig.unit_name = mesh.meta.unit_name;
    const std::string base = out_dir + "/" + opt.stem;
    // The files are independent: the preview and the BVH are written beside the skin
    // weights, the glTF beside the Collada file (the longest: 0.2 s at 1M triangles).
    // (A writer that throws leaves the group's destructor to wait for the others.)
    std::optional<SkinWeights> skin;
    tbb::task_group writers;
    if (opt.bvh) writers.run([&] { write_bvh(base + ".bvh", rig, *naming); });
    if (opt.svg) writers.run([&] { write_preview_svg(out_dir + "/preview.svg", rig); });
    if (opt.glb || opt.dae) {
      skin = compute_skin_weights(rig);
      if (opt.glb) writers.run([&] { write_glb(base + ".glb", rig, *skin, *naming); });
      if (opt.dae) write_collada_rig(base + ".dae", rig, *skin, *naming);
    }
    writers.wait();
  }
  write_json(out_dir + "/joints.json", joints_json(mesh, r));
}

}  // namespace bodyskel
