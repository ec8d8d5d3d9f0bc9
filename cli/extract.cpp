#include "cli/extract.h"

#include "cli/backend.h"
#include "cli/exit_code.h"
#include "datasets_gen/synthetic_body.h"
#include "io/mesh_io.h"
#include "pipeline/extract.h"
#include "pipeline/outputs.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <memory>

namespace bodyskel::cli {

namespace {

struct ExtractArgs {
  std::string input;
  std::string out = "out";
  std::string backend = "opencl";
  std::string up, forward, hip_height, names = "bodyskel";
  uint32_t planes = 100;
  uint32_t isolines = 60;
  bool no_glb = false, no_dae = false, no_bvh = false, no_svg = false, debug = false, quiet = false;
  bool no_smoothing = false;
};

std::optional<HeightAssist> parse_height(const std::string& text) {
  if (text.empty()) return std::nullopt;
  HeightAssist h;
  std::string t = text;
  if (!t.empty() && t.back() == '%') {
    h.fraction = true;
    t.pop_back();
  }
  size_t used = 0;
  try {
    h.value = std::stof(t, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != t.size() || t.empty())
    throw CLI::ValidationError("--hip-height", "'" + text + "' is not a number (give input units, or a percentage like 53%)");
  if (h.fraction) h.value /= 100.0f;
  return h;
}

Vec3 parse_direction(const std::string& text) {
  if (auto axis = SignedAxis::parse(text)) return axis->vector();
  throw CLI::ValidationError("--forward", "'" + text + "' is not an axis (+x, -z, ...)");
}

void run_extract(const ExtractArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  // Options first: a usage error must not wait for a mesh to load.
  ExtractOptions opt;
  if (!a.up.empty()) {
    opt.orientation.up = SignedAxis::parse(a.up);
    if (!opt.orientation.up) throw CLI::ValidationError("--up", "'" + a.up + "' is not an axis (+y, z, -z, ...)");
  }
  if (!a.forward.empty()) opt.orientation.forward = parse_direction(a.forward);
  opt.hip_height = parse_height(a.hip_height);
  opt.segmentation.planes = a.planes;
  opt.skeleton.isolines = a.isolines;
  if (a.no_smoothing) opt.scan_noise.radius = 0;
  // The OpenCL engine's start (PoCL's libraries loaded, the device opened, the kernels
  // built or taken from the cache: ~0.1 s, one thread) overlaps the load.
  std::future<std::unique_ptr<LevelSetEngine>> engine_start =
      std::async(std::launch::async, [backend = a.backend] { return make_engine(backend); });
  Mesh mesh;
  if (a.input.empty()) {
    // No input: a generated sample body, so a newcomer sees the whole job run.
    const BodyParams body = random_body_params(1);
    GenOptions gen;
    gen.target_triangles = 200000;
    mesh = generate_body(body, gen).mesh;
    mesh.meta.source_path = "(generated sample body, seed 1)";
    if (!a.quiet) fmt::print("no input given: extracting from a generated sample body ({} triangles)\n", mesh.triangle_count());
  } else {
    mesh = load_mesh(a.input);
  }
  const std::unique_ptr<LevelSetEngine> engine = engine_start.get();
  ExtractResult result = extract_skeleton(mesh, *engine, opt);
  result.timings.insert(result.timings.begin(), {"load", mesh.meta.load_seconds});
  OutputOptions out;
  out.glb = !a.no_glb;
  out.dae = !a.no_dae;
  out.bvh = !a.no_bvh;
  out.svg = !a.no_svg;
  out.debug = a.debug;
  out.naming = a.names;
  out.stem = a.input.empty() ? "sample" : std::filesystem::path(a.input).stem().string();
  write_outputs(a.out, mesh, result, out);
  if (!a.quiet) {
    const double total = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    fmt::print("{}: {} joints written to {}/joints.json in {:.3f} s ({}, up {}, {})\n",
               a.input.empty() ? "sample" : a.input, kJointCount, a.out, total, engine->name(), result.frame.up.name(),
               result.segmentation.crotch_source == "slices" ? "crotch from slices"
                                                              : "crotch from " + result.segmentation.crotch_source);
    for (const std::string& w : result.warnings) fmt::print("warning: {}\n", w);
  }
}

}  // namespace

void add_extract_command(CLI::App& app) {
  auto args = std::make_shared<ExtractArgs>();
  CLI::App* cmd = app.add_subcommand("extract", "Find the skeleton of one mesh (a generated sample body when no MESH is given)");
  cmd->add_option("mesh", args->input, "Input mesh: .obj .ply .stl .off .dae .gltf .glb");
  cmd->add_option("-o,--out", args->out, "Output folder")->capture_default_str();
  add_backend_option(*cmd, args->backend);
  cmd->add_option("--up", args->up, "Up axis of the input (+y, -z, ...); default: detected");
  cmd->add_option("--forward", args->forward, "Facing direction of the input (+z, -x, ...); default: detected from the feet");
  cmd->add_option("--hip-height", args->hip_height,
                  "Hip height for skirts and coats: input units, or percent of stature (e.g. 53%)");
  cmd->add_option("--planes", args->planes, "Horizontal slicing planes")->check(CLI::Range(20u, 2000u))->capture_default_str();
  cmd->add_option("--isolines", args->isolines, "Geodesic isolines per body part")->check(CLI::Range(8u, 1000u))->capture_default_str();
  cmd->add_option("--names", args->names, "Joint names in the rigged files")->check(CLI::IsMember({"bodyskel", "mixamo", "smpl"}))->capture_default_str();
  cmd->add_flag("--no-smoothing", args->no_smoothing, "Do not smooth a dense scan's noise before measuring it");
  cmd->add_flag("--no-glb", args->no_glb, "Do not write the rigged glTF binary");
  cmd->add_flag("--no-dae", args->no_dae, "Do not write the rigged Collada file");
  cmd->add_flag("--no-bvh", args->no_bvh, "Do not write the BVH skeleton");
  cmd->add_flag("--no-svg", args->no_svg, "Do not write preview.svg");
  cmd->add_flag("--debug", args->debug, "Also write labels.ply (parts coloured) and slice_profile.json");
  cmd->add_flag("-q,--quiet", args->quiet, "Print errors only");
  cmd->callback([args] { run_extract(*args); });
}

}  // namespace bodyskel::cli
