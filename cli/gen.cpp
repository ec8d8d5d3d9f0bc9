#include "cli/gen.h"

#include "datasets_gen/synthetic_body.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>

#include <chrono>
#include <memory>

namespace bodyskel::cli {

namespace {

struct GenArgs {
  std::string out;
  uint32_t count = 1;
  uint32_t tris = 100000;
  uint64_t seed = 1;
  std::string pose = "mixed";
  std::string artefacts = "none";
  float artefact_probability = 1.0f;
  std::string format = "obj";
  std::string up = "y";
  float yaw = 0.0f;
  std::string units = "m";
  bool random_frame = false;
  bool cartoon = false;
  float traits = 0.3f;
  std::string touch = "none";
  bool knees_together = false;
  float thigh_contact = 0.0f;
  std::string hair = "none";
  bool quiet = false;
};

ArchiveOptions archive_options(const GenArgs& a) {
  ArchiveOptions o;
  o.out_dir = a.out;
  o.count = a.count;
  o.seed = a.seed;
  if (a.pose != "mixed") o.body.pose = parse_pose(a.pose);  // validated by CLI11
  o.body.cartoon = a.cartoon;
  o.body.trait_probability = a.traits;
  o.body.touch = *parse_touch(a.touch);  // validated by CLI11
  o.body.knees_together = a.knees_together;
  o.body.thigh_contact = a.thigh_contact;
  o.body.hair = *parse_hair(a.hair);  // validated by CLI11
  o.gen.target_triangles = a.tris;
  o.gen.artefacts = parse_artefacts(a.artefacts);
  o.artefact_probability = a.artefact_probability;
  o.gen.frame.up = a.up == "z" ? SignedAxis{Axis::Z, 1} : SignedAxis{Axis::Y, 1};
  o.gen.frame.yaw = a.yaw;
  o.gen.frame.units = *parse_units(a.units);
  o.random_frame = a.random_frame;
  o.format = a.format;
  return o;
}

void run_gen(const GenArgs& a) {
  const auto t0 = std::chrono::steady_clock::now();
  const ArchiveResult r = write_archive(archive_options(a));
  if (a.quiet) return;
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  fmt::print("wrote {} bod{} of ~{} triangles to {} in {:.2f} s; manifest {}\n", r.names.size(),
             r.names.size() == 1 ? "y" : "ies", a.tris, a.out, s, r.manifest);
}

}  // namespace

void add_gen_command(CLI::App& app) {
  auto args = std::make_shared<GenArgs>();
  CLI::App* cmd = app.add_subcommand(
      "gen",
      "Generate synthetic human bodies with exact ground-truth joints: one body or a whole archive.\n"
      "Writes OUT/<name>/mesh.<format> and OUT/<name>/joints_gt.json (the layout of shared/datasets/real,\n"
      "with the project's joint names) and OUT/manifest.txt (one relative mesh path per line, usable as a\n"
      "batch input list). The same seed gives the same bytes. score.py --set OUT PRED scores a set\n"
      "unchanged, but it reads <name>/mesh.obj: write sets meant for it with --format obj (the default).");
  cmd->add_option("--out", args->out, "output folder (created)")->required();
  cmd->add_option("--count", args->count, "number of bodies")->check(CLI::Range(1u, 1000000u))->capture_default_str();
  cmd->add_option("--tris", args->tris, "triangles of each clean body (1000 .. 100000000; met within 4 %)")
      ->check(CLI::Range(1000u, 100000000u))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "archive seed")->capture_default_str();
  cmd->add_option("--pose", args->pose, "t, a, down (arms hanging, hands below the crotch) or mixed")
      ->check(CLI::IsMember({"t", "a", "down", "mixed"}))
      ->capture_default_str();
  cmd->add_option("--artefacts", args->artefacts,
                  "scan artefacts: none, all, or a comma list of noise, holes, specks, duplicate_vertices, "
                  "uneven_density, shells, skirt")
      ->capture_default_str();
  cmd->add_option("--artefact-prob", args->artefact_probability, "probability of each listed artefact per body")
      ->check(CLI::Range(0.0f, 1.0f))
      ->capture_default_str();
  cmd->add_option("--format", args->format, "mesh format: ply (binary), obj, stl (binary), dae")
      ->check(CLI::IsMember({"ply", "obj", "stl", "dae"}))
      ->capture_default_str();
  cmd->add_option("--up", args->up, "up axis of the output: y or z")->check(CLI::IsMember({"y", "z"}))->capture_default_str();
  cmd->add_option("--yaw", args->yaw,
                  "facing direction in degrees about up: 0 faces +z (y up) or -y (z up), 90 faces +x")
      ->capture_default_str();
  cmd->add_option("--units", args->units, "m, cm or mm")->check(CLI::IsMember({"m", "cm", "mm"}))->capture_default_str();
  cmd->add_flag("--random-frame", args->random_frame, "per body: random up (y/z), yaw, units and offset");
  cmd->add_flag("--cartoon", args->cartoon, "allow cartoon proportions (head up to 1/3 of the height) for ~1/4 of the bodies");
  cmd->add_option("--traits", args->traits,
                  "probability of each optional trait (asymmetry, fingers, belly, breasts, bent elbows/knees, legs together)")
      ->check(CLI::Range(0.0f, 1.0f))
      ->capture_default_str();
  cmd->add_option("--touch", args->touch,
                  "where the arms of the down-pose bodies touch the body: none, hands_on_thighs, elbows_on_waist")
      ->check(CLI::IsMember({"none", "hands_on_thighs", "elbows_on_waist"}))
      ->capture_default_str();
  cmd->add_flag("--knees-together", args->knees_together, "every body's knees pressed together (a pad of flesh joins them)");
  cmd->add_option("--thigh-contact", args->thigh_contact,
                  "every body's inner thighs pressed together from the knees up over this fraction of the thigh "
                  "(0 apart, 1 into the crotch)")
      ->check(CLI::Range(0.0f, 1.0f))
      ->capture_default_str();
  cmd->add_option("--hair", args->hair, "hair hanging from the back of every head: none, ponytail, pigtails")
      ->check(CLI::IsMember({"none", "ponytail", "pigtails"}))
      ->capture_default_str();
  cmd->add_flag("-q,--quiet", args->quiet, "print nothing on success");
  cmd->callback([args] { run_gen(*args); });
}

}  // namespace bodyskel::cli
