#!/usr/bin/env bash
# Builds Release and runs the benchmark suite (bodyskel_bench, Google Benchmark), writes
# bench/results/<date>.json and prints the markdown tables of bench/README.md.
#
#   scripts/bench.sh                              # the suite: under 10 min on 2 cores
#   scripts/bench.sh --benchmark_filter=EndToEnd  # only these, REPETITIONS times, into
#                                                 # bench/results/<date>-filtered.json
#
# The suite runs in two passes, to fit in 10 minutes on two cores: the benchmarks behind
# the targets (end to end, load only, the OpenCL and TBB level-set kernels) REPETITIONS
# times, reported as median and spread; every other benchmark once. Then a real
# `bodyskel extract` process on the 1M-triangle body gives the peak memory (the benchmark
# process holds other benchmarks' inputs, so its own peak overstates it).
#
# Environment: BUILD_DIR (default build-bench), BODYSKEL_BENCH_CACHE (generated bodies,
# default $TMPDIR/bodyskel-bench-cache, kept between runs: the first run generates them;
# delete it after changing datasets_gen), REPETITIONS (default 3).
set -euo pipefail
cd "$(dirname "$0")/.."

build=${BUILD_DIR:-build-bench}
reps=${REPETITIONS:-3}
export BODYSKEL_BENCH_CACHE=${BODYSKEL_BENCH_CACHE:-${TMPDIR:-/tmp}/bodyskel-bench-cache}
export POCL_CACHE_DIR=${POCL_CACHE_DIR:-$PWD/$build/pocl-cache}
mkdir -p "$BODYSKEL_BENCH_CACHE" bench/results

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$(nproc)" --target bodyskel_bench bodyskel

bench="$build/bench/bodyskel_bench"
load_start=$(cut -d' ' -f1 /proc/loadavg)  # other processes' load skews the timings: recorded
out=bench/results/$(date +%F).json
(($#)) && out=bench/results/$(date +%F)-filtered.json  # a partial run keeps the day's full result
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
common=(--benchmark_out_format=json --benchmark_counters_tabular=true)
if (($#)); then
  "$bench" "${common[@]}" --benchmark_out="$tmp/1.json" --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true "$@"
else
  targets='BM_(EndToEnd/opencl/|LoadOnly|LevelSets(Slices|Isolines)/(opencl|tbb))'
  "$bench" "${common[@]}" --benchmark_out="$tmp/1.json" --benchmark_filter="$targets" \
    --benchmark_repetitions="$reps" --benchmark_report_aggregates_only=true
  "$bench" "${common[@]}" --benchmark_out="$tmp/2.json" --benchmark_filter="-$targets"
fi

python3 - "$build/bodyskel" "$BODYSKEL_BENCH_CACHE/body_s1_1000000.ply" "$out" "$reps" "$load_start" "$tmp"/*.json <<'PY'
import json, os, resource, statistics, subprocess, sys, tempfile, time
exe, body, out, reps, load_start = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4]), float(sys.argv[5])
parts = sys.argv[6:]
merged = None
for p in parts:
    with open(p) as f:
        j = json.load(f)
    if merged is None:
        merged = j
    else:
        merged["benchmarks"] += j["benchmarks"]
merged["context"]["repetitions_of_targets"] = reps
merged["context"]["load_average_1min"] = {"start": load_start, "end": os.getloadavg()[0]}
if os.path.exists(body):
    walls = []
    with tempfile.TemporaryDirectory() as tmp:
        for _ in range(reps):
            t0 = time.monotonic()
            subprocess.run([exe, "extract", body, "-o", tmp, "--no-glb", "--no-dae", "--no-bvh", "--no-svg", "-q"],
                           check=True)
            walls.append(time.monotonic() - t0)
    merged["context"]["extract_1m_process"] = {
        "median_wall_s": statistics.median(walls),
        "peak_rss_mib": resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss / 1024}
with open(out, "w") as f:
    json.dump(merged, f, indent=1)
print(f"wrote {out}", file=sys.stderr)
PY

python3 scripts/bench_table.py "$out"
