// Batch mode: every mesh of a folder (recursively) or of a manifest, through load,
// extract_skeleton and write_outputs, in parallel, one report line per input.
//
// Layout: input IN/a/b.ply gets the folder OUT/a/b/ with the files `bodyskel extract`
// writes (the rigged files are named after the input's stem). Two inputs that would
// share a folder (IN/a/b.ply and IN/a/b.obj) both keep their extension instead:
// OUT/a/b.ply/ and OUT/a/b.obj/. OUT/report.jsonl gets one JSON line per input, in
// completion order, and a last line {"summary": ...}.
//
// Results are published atomically: a result is written into OUT/.bodyskel-tmp/<n>/ and
// that folder is renamed onto OUT/a/b/ once write_outputs returned (joints.json, the last
// file, included). So OUT/a/b/ exists only as a whole result, a killed run leaves at most
// a temporary folder (removed by the next run) and --resume can take "OUT/a/b/joints.json
// exists" to mean "complete". A failed input leaves no folder (an older result of it is
// removed). report.jsonl is streamed and flushed line by line, so a killed run's report
// shows what was done; the next run starts a new one. One run per OUT at a time.
//
// Scheduling: one tbb::task_arena of `jobs` threads; every file is one task, run under
// tbb::this_task_arena::isolate so that a thread waiting inside one file's parallel loops
// never starts another file (which would delay the first and add a second file's memory).
// Threads left idle by the files in flight steal from those files' own parallel loops
// (the stages use TBB inside), so both cores stay busy on small files (several in flight)
// and on a huge one (alone, all threads inside it). Memory stays bounded: a file is
// admitted only while the estimated peak memory of the files in flight plus its own fits
// memory_budget (a file over the whole budget runs alone), inputs are admitted in order
// and only `jobs` at a time, and the summary keeps only the slowest few items; each
// file's mesh and results are freed as soon as its line is written.
//
// The level-set engine is shared by every file (LevelSetEngine::compute is thread-safe),
// so there is one OpenCL context and one built program per process.
#pragma once

#include "io/load_options.h"
#include "pipeline/extract.h"
#include "pipeline/outputs.h"

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace bodyskel {

struct BatchOptions {
  // A folder (searched recursively for every format load_mesh reads), a manifest file
  // (one path per line, relative to the manifest's folder; blank lines and lines starting
  // with '#' ignored), or a single mesh file. See collect_inputs().
  std::string input;
  // Output folder (created if missing).
  std::string out_dir;
  // Worker threads; 0 = all cores (tbb::info::default_concurrency()). Default 0.
  unsigned jobs = 0;
  // Skip the inputs whose result folder is complete (has joints.json) from an earlier
  // run. Default off: every input is redone and its folder replaced.
  bool resume = false;
  // Files to write per input; `stem` is replaced by each input's file stem.
  OutputOptions outputs;
  ExtractOptions extract;
  LoadOptions load;
  // Estimated peak memory of the files processed at once, in bytes; 0 = half the
  // physical memory. Default 0.
  uint64_t memory_budget = 0;
  // Estimated peak memory of processing a file, per byte of the file. Binary PLY and GLB
  // are the densest formats (~19 bytes a triangle; OBJ and STL take 2-3 times more bytes
  // for the same mesh, so they are overestimated). Measured: the peak of `bodyskel
  // extract` with every output on generated bodies in binary PLY grows from 281 MiB at
  // 1M triangles (19 MB) to 868 MiB at 5M (95 MB), 8 bytes per file byte; 12 leaves
  // room for denser meshes. Default 12.
  double memory_per_file_byte = 12.0;
  // Slowest items kept in BatchSummary::slowest. Default 5.
  unsigned slowest_kept = 5;
};

// One input and where its result goes.
struct BatchInput {
  std::string path;     // as found (folder walk) or as resolved (manifest)
  std::string key;      // output folder relative to out_dir, '/'-separated: "a/b"
};

enum class BatchStatus { Ok, Failed, Skipped };
const char* batch_status_name(BatchStatus s);  // "ok", "failed", "skipped"

struct BatchItemResult {
  size_t index = 0;  // position in the sorted input list
  std::string input;
  std::string output;  // result folder (out_dir/key); empty when failed
  BatchStatus status = BatchStatus::Ok;
  // Failed only: "input", "not_humanoid", "output", "backend", "out_of_memory",
  // "internal" (by exception type), and its message.
  std::string error_kind;
  std::string error;
  uint64_t file_bytes = 0;
  uint32_t triangles = 0;        // after load cleanup; 0 when loading failed
  uint32_t input_triangles = 0;  // as in the file
  std::vector<StageTiming> timings;  // load, the extract stages, outputs
  std::vector<std::string> warnings;
  double seconds = 0;  // wall time of this input, start to published result
};

// Passed to the progress callback, always from the thread that called run_batch: once
// per finished (or skipped) input with `item` set, and a few times a second with
// `item` null while inputs are running.
struct BatchProgress {
  size_t total = 0;
  size_t done = 0;  // ok + failed + skipped
  size_t ok = 0, failed = 0, skipped = 0;
  double elapsed_seconds = 0;
  double scans_per_second = 0;  // inputs processed (ok or failed, not skipped) per second
  double eta_seconds = 0;       // remaining inputs / scans_per_second; 0 when unknown
  const BatchItemResult* item = nullptr;
};

struct BatchSummary {
  size_t total = 0, ok = 0, failed = 0, skipped = 0;
  double wall_seconds = 0;
  double scans_per_second = 0;  // (ok + failed) / wall_seconds
  uint64_t triangles = 0;       // over the ok inputs
  std::vector<BatchItemResult> slowest;  // slowest processed items, slowest first
  std::string report_path;
  // 0 when every input succeeded (or was skipped as complete), 1 when some failed.
  int exit_code() const { return failed == 0 ? 0 : 1; }
};

// The inputs of `in`, sorted by path, with their output keys.
//  - a folder: every file under it (recursively, following file but not folder links)
//    whose extension load_mesh reads; `skip_dir` (the output folder, when it lies inside
//    `in`) is not searched. Keys are the paths relative to `in` without the extension.
//  - a file with a mesh extension: that file alone (key: its stem).
//  - any other file: a manifest. Keys are the entries' paths relative to the manifest's
//    folder without extension; an entry outside that folder keeps its whole normalized
//    path below the output folder (/data/x/a.ply -> data/x/a). Entries are not checked
//    here: a missing one fails on its own in run_batch.
// Keys that collide keep their extension (see the top of this file).
// Throws InputError when `in` does not exist or cannot be read, or yields no input.
std::vector<BatchInput> collect_inputs(const std::string& in, const std::string& skip_dir = {});

// Runs the batch. Throws InputError (bad input, as collect_inputs) and OutputError (the
// output folder or report cannot be created) before any input is processed; failures of
// single inputs are recorded, never thrown.
BatchSummary run_batch(const BatchOptions& options, const LevelSetEngine& engine,
                       const std::function<void(const BatchProgress&)>& progress = {});

}  // namespace bodyskel
