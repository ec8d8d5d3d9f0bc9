#include "cli/batch.h"

#include "cli/backend.h"
#include "core/error.h"
#include "pipeline/batch.h"

#include <CLI/CLI.hpp>
#include <fmt/core.h>
#include <unistd.h>

#include <cstdio>
#include <memory>

namespace bodyskel::cli {

namespace {

struct BatchArgs {
  std::string input;
  std::string out;
  std::string backend = "opencl";
  std::string up, names = "bodyskel";
  unsigned jobs = 0;
  uint64_t memory_mib = 0;
  uint32_t planes = 100;
  uint32_t isolines = 60;
  bool resume = false;
  bool no_glb = false, no_dae = false, no_bvh = false, no_svg = false, debug = false, quiet = false;
  bool no_smoothing = false;
};

// "FAILED <message>", with the input named once (InputError messages start with it).
std::string failure_text(const BatchItemResult& r) {
  return "FAILED " + (r.error.rfind(r.input, 0) == 0 ? r.error : r.input + ": " + r.error);
}

std::string clock_text(double seconds) {
  const long s = static_cast<long>(seconds + 0.5);
  return s >= 3600 ? fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60) : fmt::format("{}:{:02}", s / 60, s % 60);
}

// One redrawn line on a terminal; one line per finished input otherwise (logs, CI).
class ProgressPrinter {
 public:
  explicit ProgressPrinter(bool quiet) : quiet_(quiet), tty_(isatty(fileno(stderr)) != 0) {}

  void operator()(const BatchProgress& p) {
    if (quiet_) {
      if (p.item && p.item->status == BatchStatus::Failed) fmt::print(stderr, "{}\n", failure_text(*p.item));
      return;
    }
    if (!tty_) {
      if (!p.item) return;
      const BatchItemResult& r = *p.item;
      if (r.status == BatchStatus::Failed)
        fmt::print(stderr, "[{}/{}] {}\n", p.done, p.total, failure_text(r));
      else if (r.status == BatchStatus::Skipped)
        fmt::print(stderr, "[{}/{}] skipped {} (complete from an earlier run)\n", p.done, p.total, r.input);
      else
        fmt::print(stderr, "[{}/{}] ok {} ({} triangles, {:.2f} s)\n", p.done, p.total, r.input, r.triangles, r.seconds);
      return;
    }
    // Failures are worth keeping on screen: print them above the bar.
    if (p.item && p.item->status == BatchStatus::Failed)
      fmt::print(stderr, "\r\033[K{}\n", failure_text(*p.item));
    constexpr int kWidth = 30;
    const int filled = p.total ? static_cast<int>(kWidth * p.done / p.total) : kWidth;
    fmt::print(stderr, "\r\033[K[{}{}] {}/{}  failed {}  {:.2f} scans/s  ETA {}", std::string(filled, '#'),
               std::string(kWidth - filled, '.'), p.done, p.total, p.failed, p.scans_per_second,
               p.eta_seconds > 0 ? clock_text(p.eta_seconds) : "--:--");
    if (p.done == p.total) fmt::print(stderr, "\n");
  }

 private:
  bool quiet_, tty_;
};

void run(const BatchArgs& a) {
  BatchOptions opt;
  opt.input = a.input;
  opt.out_dir = a.out;
  opt.jobs = a.jobs;
  opt.resume = a.resume;
  opt.memory_budget = a.memory_mib << 20;
  if (!a.up.empty()) {
    opt.extract.orientation.up = SignedAxis::parse(a.up);
    if (!opt.extract.orientation.up) throw CLI::ValidationError("--up", "'" + a.up + "' is not an axis (+y, z, -z, ...)");
  }
  opt.extract.segmentation.planes = a.planes;
  opt.extract.skeleton.isolines = a.isolines;
  if (a.no_smoothing) opt.extract.scan_noise.radius = 0;
  opt.outputs.glb = !a.no_glb;
  opt.outputs.dae = !a.no_dae;
  opt.outputs.bvh = !a.no_bvh;
  opt.outputs.svg = !a.no_svg;
  opt.outputs.debug = a.debug;
  opt.outputs.naming = a.names;

  const std::unique_ptr<LevelSetEngine> engine = make_engine(a.backend);
  ProgressPrinter printer(a.quiet);
  BatchSummary s;
  try {
    s = run_batch(opt, *engine, [&](const BatchProgress& p) { printer(p); });
  } catch (const InputError& e) {  // IN is missing, unreadable or empty: a usage error
    fmt::print(stderr, "bodyskel batch: {}\n", e.what());
    throw ExitCode{2};
  } catch (const OutputError& e) {  // DIR cannot be written
    fmt::print(stderr, "bodyskel batch: {}\n", e.what());
    throw ExitCode{2};
  }
  if (!a.quiet || s.failed > 0) {
    fmt::print(stderr, "{} inputs: {} ok, {} failed, {} skipped in {:.1f} s ({:.2f} scans/s); report: {}\n", s.total,
               s.ok, s.failed, s.skipped, s.wall_seconds, s.scans_per_second, s.report_path);
    if (!a.quiet && !s.slowest.empty()) {
      fmt::print(stderr, "slowest:\n");
      for (const BatchItemResult& r : s.slowest) fmt::print(stderr, "  {:8.2f} s  {}\n", r.seconds, r.input);
    }
  }
  throw ExitCode{s.exit_code()};
}

}  // namespace

void add_batch_command(CLI::App& app) {
  auto args = std::make_shared<BatchArgs>();
  CLI::App* cmd = app.add_subcommand(
      "batch",
      "Extract skeletons from every mesh of a folder (recursively) or manifest, in parallel; IN/a/b.ply -> DIR/a/b/. "
      "Exit code 0: all succeeded, 1: some failed (see DIR/report.jsonl), 2: usage error");
  cmd->add_option("input", args->input, "Folder of meshes, or a manifest file (one path per line, # comments)")
      ->required();
  cmd->add_option("-o,--out", args->out, "Output folder (one subfolder per input, and report.jsonl)")->required();
  cmd->add_option("-j,--jobs", args->jobs, "Worker threads (0 = all cores)")->capture_default_str();
  cmd->add_flag("--resume", args->resume, "Skip the inputs whose result is complete from an earlier run");
  cmd->add_option("--memory-budget", args->memory_mib,
                  "Estimated memory (MiB) of the files processed at once; larger files wait and run alone "
                  "(0 = half the physical memory)")
      ->capture_default_str();
  add_backend_option(*cmd, args->backend);
  // --forward and --hip-height are per-model assists; `extract` has them.
  cmd->add_option("--up", args->up, "Up axis of every input (+y, -z, ...); default: detected per file");
  cmd->add_option("--planes", args->planes, "Horizontal slicing planes")->check(CLI::Range(20u, 2000u))->capture_default_str();
  cmd->add_option("--isolines", args->isolines, "Geodesic isolines per body part")->check(CLI::Range(8u, 1000u))->capture_default_str();
  cmd->add_option("--names", args->names, "Joint names in the rigged files")->check(CLI::IsMember({"bodyskel", "mixamo", "smpl"}))->capture_default_str();
  cmd->add_flag("--no-smoothing", args->no_smoothing, "Do not smooth a dense scan's noise before measuring it");
  cmd->add_flag("--no-glb", args->no_glb, "Do not write the rigged glTF binaries");
  cmd->add_flag("--no-dae", args->no_dae, "Do not write the rigged Collada files");
  cmd->add_flag("--no-bvh", args->no_bvh, "Do not write the BVH skeletons");
  cmd->add_flag("--no-svg", args->no_svg, "Do not write the previews");
  cmd->add_flag("--debug", args->debug, "Also write labels.ply and slice_profile.json per input");
  cmd->add_flag("-q,--quiet", args->quiet, "Print failures and errors only");
  cmd->callback([args] { run(*args); });
}

}  // namespace bodyskel::cli
