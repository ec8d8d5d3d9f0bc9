#include "pipeline/batch.h"

#include "core/error.h"
#include "io/mesh_io.h"

#include <tbb/global_control.h>
#include <tbb/info.h>
#include <tbb/task_arena.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <new>
#include <set>

namespace bodyskel {

namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Where temporary results are written before they are renamed into place. Inside the
// output folder, so the rename stays on one file system.
constexpr const char* kTempFolder = ".bodyskel-tmp";

std::string strip_extension(const fs::path& p) {
  fs::path q = p;
  q.replace_extension();
  return q.generic_string();
}

// Turns the keys of the (sorted, unique) inputs into unique output folders that are not
// folders of other results either (see pipeline/batch.h).
void assign_keys(std::vector<BatchInput>& inputs) {
  std::map<std::string, int> count;
  std::set<std::string> folders;  // every parent folder of a key: "a" and "a/b" for "a/b/c"
  for (const BatchInput& in : inputs) {
    ++count[in.key];
    for (fs::path p = fs::path(in.key).parent_path(); !p.empty(); p = p.parent_path()) folders.insert(p.generic_string());
  }
  std::set<std::string> used;
  for (BatchInput& in : inputs) {
    std::string key = in.key;
    if (count[key] > 1 || folders.count(key)) key += fs::path(in.path).extension().string();
    const std::string base = key;
    for (int n = 2; used.count(key) || folders.count(key); ++n) key = base + "~" + std::to_string(n);
    used.insert(key);
    in.key = key;
  }
}

std::vector<BatchInput> walk_folder(const fs::path& root, const std::string& skip_dir) {
  std::vector<BatchInput> out;
  std::error_code ec;
  fs::recursive_directory_iterator it(root, fs::directory_options::skip_permission_denied, ec), end;
  if (ec) throw InputError(root.string(), "cannot read the folder: " + ec.message());
  for (; it != end; it.increment(ec)) {
    if (ec) break;
    std::error_code e2;
    if (it->is_directory(e2)) {
      if (!skip_dir.empty() && fs::equivalent(it->path(), skip_dir, e2)) it.disable_recursion_pending();
      continue;
    }
    if (!it->is_regular_file(e2) || !is_supported_mesh_path(it->path().string())) continue;
    out.push_back({it->path().string(), strip_extension(it->path().lexically_relative(root))});
  }
  if (ec) throw InputError(root.string(), "cannot read the folder: " + ec.message());
  return out;
}

std::vector<BatchInput> read_manifest(const fs::path& manifest) {
  std::ifstream file(manifest);
  if (!file) throw InputError(manifest.string(), "cannot open the manifest");
  const fs::path base = fs::absolute(manifest).parent_path().lexically_normal();
  std::vector<BatchInput> out;
  std::string line;
  while (std::getline(file, line)) {
    const size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    const size_t last = line.find_last_not_of(" \t\r");
    const fs::path entry = line.substr(first, last - first + 1);
    const fs::path path = (entry.is_absolute() ? entry : base / entry).lexically_normal();
    const fs::path rel = path.lexically_relative(base);
    const bool inside = !rel.empty() && *rel.begin() != "..";
    out.push_back({path.string(), strip_extension(inside ? rel : path.relative_path())});
  }
  if (file.bad()) throw InputError(manifest.string(), "cannot read the manifest");
  return out;
}

const char* error_kind(const std::exception& e) {
  if (dynamic_cast<const InputError*>(&e)) return "input";
  if (dynamic_cast<const NotHumanoidError*>(&e)) return "not_humanoid";
  if (dynamic_cast<const OutputError*>(&e)) return "output";
  if (dynamic_cast<const BackendError*>(&e)) return "backend";
  if (dynamic_cast<const std::bad_alloc*>(&e)) return "out_of_memory";
  return "internal";
}

bool result_complete(const fs::path& folder) {
  std::error_code ec;
  return fs::is_regular_file(folder / "joints.json", ec) && fs::file_size(folder / "joints.json", ec) > 0 && !ec;
}

// Replaces `final_dir` with the complete result in `temp_dir`. rename() cannot replace a
// non-empty folder, so an older result is removed first; a kill in between leaves no
// folder, which --resume redoes.
void publish(const fs::path& temp_dir, const fs::path& final_dir) {
  std::error_code ec;
  fs::create_directories(final_dir.parent_path(), ec);
  if (ec) throw OutputError(final_dir.parent_path().string(), "cannot create the folder: " + ec.message());
  fs::remove_all(final_dir, ec);
  if (ec) throw OutputError(final_dir.string(), "cannot replace the older result: " + ec.message());
  fs::rename(temp_dir, final_dir, ec);
  if (ec) throw OutputError(final_dir.string(), "cannot move the result into place: " + ec.message());
}

// Load, extract, write into temp_dir, publish. Never throws (but for bad_alloc while
// recording a failure, which nothing can help).
BatchItemResult process_input(const BatchInput& in, size_t index, const BatchOptions& opt,
                              const LevelSetEngine& engine, const fs::path& temp_dir, const fs::path& final_dir) {
  const Clock::time_point t0 = Clock::now();
  BatchItemResult r;
  r.index = index;
  r.input = in.path;
  std::error_code ec;
  r.file_bytes = fs::file_size(in.path, ec);
  if (ec) r.file_bytes = 0;
  try {
    ExtractResult ex;
    {
      const Mesh mesh = load_mesh(in.path, opt.load);
      r.triangles = mesh.triangle_count();
      r.input_triangles = mesh.meta.input_triangles;
      ex = extract_skeleton(mesh, engine, opt.extract);
      ex.timings.insert(ex.timings.begin(), {"load", mesh.meta.load_seconds});
      OutputOptions out = opt.outputs;
      out.stem = fs::path(in.path).stem().string();
      const Clock::time_point t_out = Clock::now();
      write_outputs(temp_dir.string(), mesh, ex, out);
      ex.timings.push_back({"outputs", seconds_since(t_out)});
    }
    publish(temp_dir, final_dir);
    r.output = final_dir.string();
    r.timings = std::move(ex.timings);
    r.warnings = std::move(ex.warnings);
    r.status = BatchStatus::Ok;
  } catch (const std::exception& e) {
    r.status = BatchStatus::Failed;
    r.error_kind = error_kind(e);
    r.error = e.what();
    r.timings.clear();
    r.warnings.clear();
    // A failed input leaves no folder: neither a partial one nor an older result that
    // would pass for this run's.
    fs::remove_all(temp_dir, ec);
    fs::remove_all(final_dir, ec);
  }
  r.seconds = seconds_since(t0);
  return r;
}

// nlohmann::ordered_json keeps the fields in the order written; paths and messages may
// hold bytes that are not UTF-8, which dump() replaces instead of throwing.
std::string item_line(const BatchItemResult& r) {
  nlohmann::ordered_json j;
  j["index"] = r.index;
  j["input"] = r.input;
  j["status"] = batch_status_name(r.status);
  if (r.status == BatchStatus::Failed) {
    j["error_kind"] = r.error_kind;
    j["error"] = r.error;
  } else {
    j["output"] = r.output;
  }
  if (r.status != BatchStatus::Skipped) {
    j["file_bytes"] = r.file_bytes;
    j["triangles"] = r.triangles;
    j["input_triangles"] = r.input_triangles;
    j["seconds"] = r.seconds;
    nlohmann::ordered_json timings = nlohmann::ordered_json::object();
    for (const StageTiming& t : r.timings) timings[t.stage] = t.seconds;
    j["timings"] = timings;
    j["warnings"] = r.warnings;
  }
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

std::string summary_line(const BatchSummary& s, unsigned jobs, const LevelSetEngine& engine) {
  nlohmann::ordered_json slowest = nlohmann::ordered_json::array();
  for (const BatchItemResult& r : s.slowest)
    slowest.push_back({{"input", r.input}, {"status", batch_status_name(r.status)}, {"seconds", r.seconds},
                       {"triangles", r.triangles}});
  nlohmann::ordered_json j;
  j["summary"] = {{"total", s.total},
                  {"ok", s.ok},
                  {"failed", s.failed},
                  {"skipped", s.skipped},
                  {"wall_seconds", s.wall_seconds},
                  {"scans_per_second", s.scans_per_second},
                  {"triangles", s.triangles},
                  {"triangles_per_second", s.wall_seconds > 0 ? double(s.triangles) / s.wall_seconds : 0.0},
                  {"jobs", jobs},
                  {"engine", engine.name()},
                  {"slowest", slowest}};
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

uint64_t default_memory_budget() {
  const long pages = sysconf(_SC_PHYS_PAGES), page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return uint64_t(4) << 30;  // unknown: assume 8 GiB of memory
  return uint64_t(pages) * uint64_t(page) / 2;
}

// The state shared between the scheduling thread and the file tasks.
struct InFlight {
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<BatchItemResult> finished;
  size_t count = 0;
  uint64_t bytes = 0;

  // Tasks reference the caller's data: never leave run_batch (even by an exception)
  // before the last one has finished.
  ~InFlight() {
    std::unique_lock lock(mutex);
    changed.wait(lock, [&] { return count == 0; });
  }
};

}  // namespace

const char* batch_status_name(BatchStatus s) {
  switch (s) {
    case BatchStatus::Ok: return "ok";
    case BatchStatus::Failed: return "failed";
    case BatchStatus::Skipped: return "skipped";
  }
  return "?";
}

std::vector<BatchInput> collect_inputs(const std::string& in, const std::string& skip_dir) {
  std::error_code ec;
  const fs::file_status st = fs::status(in, ec);
  std::vector<BatchInput> inputs;
  if (!fs::exists(st))
    throw InputError(in, "no such file or folder", "give a folder of meshes, a manifest listing them, or one mesh");
  if (fs::is_directory(st)) {
    inputs = walk_folder(in, skip_dir);
  } else if (!fs::is_regular_file(st)) {
    throw InputError(in, "neither a regular file nor a folder");
  } else if (is_supported_mesh_path(in)) {
    inputs.push_back({in, fs::path(in).stem().string()});
  } else {
    inputs = read_manifest(in);
  }
  if (inputs.empty())
    throw InputError(in, fs::is_directory(st) ? "no mesh files in this folder" : "the manifest lists no files",
                     "supported: .obj .ply .stl .off .dae .gltf .glb");
  std::sort(inputs.begin(), inputs.end(), [](const BatchInput& a, const BatchInput& b) { return a.path < b.path; });
  inputs.erase(std::unique(inputs.begin(), inputs.end(),
                           [](const BatchInput& a, const BatchInput& b) { return a.path == b.path; }),
               inputs.end());
  assign_keys(inputs);
  return inputs;
}

BatchSummary run_batch(const BatchOptions& opt, const LevelSetEngine& engine,
                       const std::function<void(const BatchProgress&)>& progress) {
  const Clock::time_point t0 = Clock::now();
  if (opt.out_dir.empty()) throw OutputError("(none)", "no output folder given");
  const fs::path out_root = opt.out_dir;
  std::error_code ec;
  fs::create_directories(out_root, ec);
  if (ec || !fs::is_directory(out_root)) throw OutputError(opt.out_dir, "cannot create the output folder: " + ec.message());
  const std::vector<BatchInput> inputs = collect_inputs(opt.input, opt.out_dir);

  // Temporaries of a killed run are dropped; nothing in there was published.
  const fs::path temp_root = out_root / kTempFolder;
  fs::remove_all(temp_root, ec);
  fs::create_directories(temp_root, ec);
  if (ec) throw OutputError(temp_root.string(), "cannot create the folder for temporary results: " + ec.message());

  BatchSummary summary;
  summary.total = inputs.size();
  summary.report_path = (out_root / "report.jsonl").string();
  std::ofstream report(summary.report_path, std::ios::trunc);
  if (!report) throw OutputError(summary.report_path, "cannot create the report");
  auto write_line = [&](const std::string& line) {
    report << line << '\n';
    report.flush();
    if (!report) throw OutputError(summary.report_path, "cannot write the report (disk full?)");
  };

  const unsigned jobs = opt.jobs ? opt.jobs : static_cast<unsigned>(tbb::info::default_concurrency());
  const uint64_t budget = opt.memory_budget ? opt.memory_budget : default_memory_budget();
  // The calling thread only schedules and waits, so the arena needs `jobs` workers of its
  // own (TBB's default pool has one thread fewer than the cores, counting the caller).
  tbb::global_control threads(tbb::global_control::max_allowed_parallelism, jobs + 1);
  tbb::task_arena arena(static_cast<int>(jobs), 0);

  size_t processed = 0;
  auto snapshot = [&] {
    BatchProgress p;
    p.total = summary.total;
    p.ok = summary.ok;
    p.failed = summary.failed;
    p.skipped = summary.skipped;
    p.done = p.ok + p.failed + p.skipped;
    p.elapsed_seconds = seconds_since(t0);
    p.scans_per_second = p.elapsed_seconds > 0 ? processed / p.elapsed_seconds : 0;
    p.eta_seconds = p.scans_per_second > 0 ? (p.total - p.done) / p.scans_per_second : 0;
    return p;
  };
  auto record = [&](BatchItemResult&& r) {
    switch (r.status) {
      case BatchStatus::Ok: ++summary.ok; summary.triangles += r.triangles; break;
      case BatchStatus::Failed: ++summary.failed; break;
      case BatchStatus::Skipped: ++summary.skipped; break;
    }
    if (r.status != BatchStatus::Skipped) ++processed;
    write_line(item_line(r));
    if (r.status != BatchStatus::Skipped && opt.slowest_kept > 0) {
      auto& s = summary.slowest;
      auto pos = std::find_if(s.begin(), s.end(), [&](const BatchItemResult& o) { return o.seconds < r.seconds; });
      if (s.size() < opt.slowest_kept || pos != s.end()) {
        BatchItemResult light = r;  // the summary needs no per-stage detail
        light.timings.clear();
        light.warnings.clear();
        s.insert(pos, std::move(light));
        if (s.size() > opt.slowest_kept) s.pop_back();
      }
    }
    if (progress) {
      BatchProgress p = snapshot();
      p.item = &r;
      progress(p);
    }
  };
  InFlight flight;  // declared after everything its tasks use, so it is destroyed first
  size_t next = 0;
  while (summary.ok + summary.failed + summary.skipped < summary.total) {
    // Admit inputs in order while threads and the memory budget allow.
    std::vector<BatchItemResult> skipped;
    while (next < inputs.size()) {
      const BatchInput& in = inputs[next];
      const fs::path final_dir = out_root / in.key;
      if (opt.resume && result_complete(final_dir)) {
        BatchItemResult r;
        r.index = next++;
        r.input = in.path;
        r.output = final_dir.string();
        r.status = BatchStatus::Skipped;
        skipped.push_back(std::move(r));
        continue;
      }
      const uint64_t size = fs::file_size(in.path, ec);
      const uint64_t estimate =
          std::min<uint64_t>(budget, ec ? 0 : static_cast<uint64_t>(double(size) * opt.memory_per_file_byte));
      {
        std::lock_guard lock(flight.mutex);
        if (flight.count >= jobs || (flight.count > 0 && flight.bytes + estimate > budget)) break;
        ++flight.count;
        flight.bytes += estimate;
      }
      const size_t index = next++;
      arena.enqueue([&, index, estimate, final_dir] {
        BatchItemResult r = tbb::this_task_arena::isolate([&] {
          return process_input(inputs[index], index, opt, engine, temp_root / std::to_string(index), final_dir);
        });
        std::lock_guard lock(flight.mutex);
        flight.finished.push_back(std::move(r));
        --flight.count;
        flight.bytes -= estimate;
        flight.changed.notify_all();
      });
    }
    for (BatchItemResult& r : skipped) record(std::move(r));
    if (summary.ok + summary.failed + summary.skipped == summary.total) break;

    std::deque<BatchItemResult> finished;
    {
      std::unique_lock lock(flight.mutex);
      flight.changed.wait_for(lock, std::chrono::milliseconds(250), [&] { return !flight.finished.empty(); });
      finished.swap(flight.finished);
    }
    if (finished.empty() && progress) progress(snapshot());
    for (BatchItemResult& r : finished) record(std::move(r));
  }

  summary.wall_seconds = seconds_since(t0);
  summary.scans_per_second = summary.wall_seconds > 0 ? processed / summary.wall_seconds : 0;
  write_line(summary_line(summary, jobs, engine));
  fs::remove_all(temp_root, ec);
  return summary;
}

}  // namespace bodyskel
