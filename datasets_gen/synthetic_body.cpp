#include "datasets_gen/synthetic_body.h"

#include "core/error.h"
#include "datasets_gen/body_field.h"
#include "datasets_gen/body_model.h"
#include "datasets_gen/marching_cubes.h"
#include "datasets_gen/rng.h"
#include "io/file_util.h"
#include "io/mesh_io.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>

namespace bodyskel {

namespace {

// Surface ~ kAreaPerH2 * girth * stature^2; marching cubes gives ~kTrianglesPerCell2
// triangles per cell^2 of surface. Only the first guess: counts are measured after.
constexpr double kAreaPerH2 = 0.6;
constexpr double kTrianglesPerCell2 = 2.7;
constexpr double kTolerance = 0.04;
constexpr uint32_t kPilotTriangles = 200000;
constexpr uint32_t kMinTriangles = 1000, kMaxTriangles = 100000000;

float estimated_cell(const BodyParams& b, uint32_t target) {
  return float(std::sqrt(kTrianglesPerCell2 * kAreaPerH2 * b.girth * b.stature * b.stature / target));
}

// The largest connected component (by triangles), vertices renumbered in order.
Mesh largest_component(Mesh m) {
  const Components c = connected_components(m);
  if (c.count <= 1) return m;
  std::vector<uint64_t> size(c.count, 0);
  for (const Tri& t : m.triangles) ++size[c.vertex_component[t[0]]];
  const uint32_t keep = uint32_t(std::max_element(size.begin(), size.end()) - size.begin());
  std::vector<uint32_t> remap(m.vertex_count(), UINT32_MAX);
  Mesh out;
  out.meta = m.meta;
  for (uint32_t v = 0; v < m.vertex_count(); ++v)
    if (c.vertex_component[v] == keep) {
      remap[v] = out.vertex_count();
      out.positions.push_back(m.positions[v]);
    }
  for (const Tri& t : m.triangles)
    if (c.vertex_component[t[0]] == keep) out.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  return out;
}

struct Meshed {
  Mesh mesh;
  float cell = 0.0f;
};

// Meshes at cells corrected from measured counts (triangles ~ 1/cell^2) until within
// kTolerance of the target; keeps the closest.
Meshed mesh_to_target(const BodyField& field, float cell, uint32_t target) {
  auto corrected = [&](float c, uint32_t got) {
    return got == 0 ? 0.5f * c : c * float(std::sqrt(double(got) / target));
  };
  if (target > kPilotTriangles) {
    const float pilot = cell * float(std::sqrt(double(target) / kPilotTriangles));
    cell = corrected(pilot, marching_cubes(field, {.cell = pilot}).triangle_count());
  }
  Meshed best;
  double best_err = std::numeric_limits<double>::infinity();
  for (int attempt = 0; attempt < 3; ++attempt) {
    Mesh m = largest_component(marching_cubes(field, {.cell = cell}));
    const uint32_t got = m.triangle_count();
    const double err = std::abs(double(got) - target) / target;
    if (err < best_err) {
      best_err = err;
      best.mesh = std::move(m);
      best.cell = cell;
    }
    if (err <= kTolerance) break;
    cell = corrected(cell, got);
  }
  return best;
}

std::string axis_text(const Vec3& v) {
  for (int a = 0; a < 3; ++a)
    if (std::abs(std::abs(v[a]) - 1.0f) < 1e-6f) return SignedAxis{Axis(a), v[a] > 0 ? 1 : -1}.name();
  return {};
}

nlohmann::json vec_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

}  // namespace

SyntheticBody generate_body(const BodyParams& body, const GenOptions& options) {
  validate(body);
  if (options.target_triangles < kMinTriangles || options.target_triangles > kMaxTriangles)
    throw InputError("generator options", "target_triangles " + std::to_string(options.target_triangles) +
                                              " is outside [1000, 100000000]");
  const FrameTransform to_out = frame_transform(options.frame);

  // The model adapts thin parts to the cell it is meshed with; if the measured cell moves
  // more than 10 % from the one the model was built for, rebuild once for the new cell.
  float model_cell = estimated_cell(body, options.target_triangles);
  BodyModel model;
  Meshed meshed;
  for (int pass = 0; pass < 2; ++pass) {
    model = build_body_model(body, model_cell);
    meshed = mesh_to_target(BodyField(model.shape), model_cell, options.target_triangles);
    if (std::abs(meshed.cell / model_cell - 1.0f) <= 0.1f) break;
    model_cell = meshed.cell;
  }
  const BodyField field(model.shape);

  SyntheticBody out;
  out.mesh = std::move(meshed.mesh);
  const uint32_t body_triangles = out.mesh.triangle_count();
  out.vertex_part = field.dominant_parts(out.mesh.positions);
  nlohmann::json applied = apply_artefacts(options.artefacts, options.seed, model, field, out.mesh, out.vertex_part);

  tbb::parallel_for(size_t(0), out.mesh.positions.size(), [&](size_t i) { out.mesh.positions[i] = to_out.point(out.mesh.positions[i]); });
  for (int j = 0; j < kJointCount; ++j) out.joints.position[j] = to_out.point(model.joints.position[j]);
  out.up = options.frame.up;
  out.forward = to_out.direction(Vec3::UnitZ()).normalized();
  out.anatomical_left = to_out.direction(Vec3::UnitX()).normalized();
  out.units = std::string(units_name(options.frame.units));
  out.mesh.meta.declared_up = out.up;
  out.mesh.meta.unit_meters = 1.0 / units_per_metre(options.frame.units);
  out.mesh.meta.unit_name = out.units;

  out.params = {
      {"seed", options.seed},
      {"body", to_json(body)},
      {"model",
       {{"arm_angle", model.arm_angle},
        {"leg_spread", model.leg_spread},
        {"leg_gap_m", model.leg_gap},
        {"arm_gap_m", model.arm_gap},
        {"fingers", model.fingers},
        {"height_m", model.height},
        {"crotch_height_m", model.crotch_height}}},
      {"mesh",
       {{"target_triangles", options.target_triangles},
        {"body_triangles", body_triangles},
        {"triangles", out.mesh.triangle_count()},
        {"vertices", out.mesh.vertex_count()},
        {"cell_m", meshed.cell}}},
      {"artefacts", {{"enabled", to_string(options.artefacts)}, {"applied", applied}}},
      {"frame",
       {{"up", out.up.name()},
        {"yaw_deg", options.frame.yaw},
        {"units", units_symbol(options.frame.units)},
        {"offset", vec_json(options.frame.offset)}}},
  };
  return out;
}

nlohmann::json ground_truth_json(const SyntheticBody& b) {
  nlohmann::json joints = nlohmann::json::object(), parents = nlohmann::json::object();
  for (int j = 0; j < kJointCount; ++j) {
    const std::string name(joint_name(Joint(j)));
    joints[name] = vec_json(b.joints.position[j]);
    if (auto p = joint_parent(Joint(j))) parents[name] = std::string(joint_name(*p));
  }
  // score.py's roles onto the project's names (identity through its own mapping).
  nlohmann::json semantic = {{"hip", "pelvis"}, {"chest", "chest"}, {"neck", "neck"}, {"head", "head"},
                             {"head_top", "head_top"}};
  for (const char* j : {"shoulder", "elbow", "wrist", "hand", "hip", "knee", "ankle", "foot"}) {
    const std::string role = std::string(j) == "hip" ? "upper_leg" : j;
    semantic["l_" + role] = std::string("left_") + j;
    semantic["r_" + role] = std::string("right_") + j;
  }
  auto direction = [](const Vec3& v) -> nlohmann::json {
    std::string axis = axis_text(v);
    return axis.empty() ? vec_json(v) : nlohmann::json(axis);
  };
  return {
      {"up_axis", std::string(1, "xyz"[static_cast<int>(b.up.axis)])},
      {"units", b.units},
      {"joints", joints},
      {"parents", parents},
      {"semantic", semantic},
      {"frame",
       {{"forward", direction(b.forward)},
        {"anatomical_left", direction(b.anatomical_left)},
        {"forward_vector", vec_json(b.forward)},
        {"anatomical_left_vector", vec_json(b.anatomical_left)},
        {"source_l_is_anatomical_left", true}}},
      {"source", "bodyskel datasets_gen (synthetic body, implicit surface meshed by marching cubes)"},
      {"notes", "Exact ground truth: joints are the generator's skeleton, placed as a rigger would "
                "(datasets_gen/body_model.h); mesh frame and units."},
      {"generator", b.params},
  };
}

void write_body(const SyntheticBody& b, const std::string& dir, const std::string& format) {
  if (format != "ply" && format != "obj" && format != "stl" && format != "dae")
    throw OutputError(dir, "unknown mesh format '" + format + "' (use ply, obj, stl or dae)");
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw OutputError(dir, "cannot create the folder: " + ec.message());
  save_mesh(dir + "/mesh." + format, b.mesh);
  const std::string text = ground_truth_json(b).dump(1) + "\n";
  write_atomically(dir + "/joints_gt.json", [&](std::ostream& os) { os << text; });
}

namespace {

void check_archive_options(const ArchiveOptions& o) {
  if (o.count == 0) throw InputError("archive options", "count must be at least 1");
  if (!(o.artefact_probability >= 0.0f && o.artefact_probability <= 1.0f))
    throw InputError("archive options", "artefact_probability must be in [0, 1]");
}

std::string archive_body_name(const ArchiveOptions& o, uint32_t index) {
  const size_t width = std::max<size_t>(4, std::to_string(o.count - 1).size());
  const std::string digits = std::to_string(index);
  return o.prefix + std::string(width - std::min(width, digits.size()), '0') + digits;
}

}  // namespace

SyntheticBody generate_archive_body(const ArchiveOptions& o, uint32_t index) {
  check_archive_options(o);
  RandomBodyOptions body_options = o.body;
  body_options.mesh_cell = estimated_cell(BodyParams{}, o.gen.target_triangles);
  const uint64_t seed = sub_seed(o.seed, index);
  Rng r(sub_seed(seed, 0x61726368));
  GenOptions gen = o.gen;
  gen.seed = sub_seed(seed, 0x61727466);
  Artefacts& a = gen.artefacts;
  for (bool* flag : {&a.noise, &a.holes, &a.specks, &a.duplicate_vertices, &a.uneven_density, &a.shells, &a.skirt})
    *flag = *flag && r.chance(o.artefact_probability);
  if (o.random_frame) {
    gen.frame.up = r.chance(0.5f) ? SignedAxis{Axis::Y, 1} : SignedAxis{Axis::Z, 1};
    gen.frame.yaw = r.uniform(0.0f, 360.0f);
    gen.frame.units = std::array<Units, 3>{Units::M, Units::Cm, Units::Mm}[r.below(3)];
    const float reach = 2.0f * units_per_metre(gen.frame.units);
    gen.frame.offset = Vec3(r.uniform(-reach, reach), r.uniform(-reach, reach), r.uniform(-reach, reach));
  }
  SyntheticBody b = generate_body(random_body_params(seed, body_options), gen);
  b.params["archive"] = {{"seed", o.seed}, {"index", index}, {"name", archive_body_name(o, index)}};
  return b;
}

ArchiveResult write_archive(const ArchiveOptions& o) {
  if (o.out_dir.empty()) throw OutputError(o.out_dir, "no output folder given");
  check_archive_options(o);
  if (o.format != "ply" && o.format != "obj" && o.format != "stl" && o.format != "dae")
    throw OutputError(o.out_dir, "unknown mesh format '" + o.format + "' (use ply, obj, stl or dae)");
  std::error_code ec;
  std::filesystem::create_directories(o.out_dir, ec);
  if (ec) throw OutputError(o.out_dir, "cannot create the folder: " + ec.message());

  ArchiveResult result;
  for (uint32_t i = 0; i < o.count; ++i) result.names.push_back(archive_body_name(o, i));
  tbb::parallel_for(uint32_t(0), o.count, [&](uint32_t i) {
    write_body(generate_archive_body(o, i), o.out_dir + "/" + result.names[i], o.format);
  });
  result.manifest = o.out_dir + "/manifest.txt";
  write_atomically(result.manifest, [&](std::ostream& os) {
    for (const std::string& n : result.names) os << n << "/mesh." << o.format << "\n";
  });
  return result;
}

}  // namespace bodyskel
