#!/usr/bin/env bash
# Builds Release and runs the benchmark suite (bodyskel_bench, Google Benchmark), writes
# bench/results/<date>.json and prints the markdown table of bench/README.md.
#
#   scripts/bench.sh                                  # the whole suite, ~10 min on 2 cores
#   scripts/bench.sh --benchmark_filter=EndToEnd      # extra arguments go to bodyskel_bench
#
# Environment: BUILD_DIR (default build-bench), BODYSKEL_BENCH_CACHE (generated bodies,
# default $TMPDIR/bodyskel-bench-cache, kept between runs: the first run generates them),
# REPETITIONS (default 3).
set -euo pipefail
cd "$(dirname "$0")/.."

build=${BUILD_DIR:-build-bench}
export BODYSKEL_BENCH_CACHE=${BODYSKEL_BENCH_CACHE:-${TMPDIR:-/tmp}/bodyskel-bench-cache}
export POCL_CACHE_DIR=${POCL_CACHE_DIR:-$PWD/$build/pocl-cache}
mkdir -p "$BODYSKEL_BENCH_CACHE" bench/results

cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release -DBODYSKEL_BUILD_TESTS=OFF >/dev/null
cmake --build "$build" -j"$(nproc)" --target bodyskel_bench bodyskel

out=bench/results/$(date +%F).json
"$build/bench/bodyskel_bench" \
  --benchmark_out="$out" --benchmark_out_format=json \
  --benchmark_repetitions="${REPETITIONS:-3}" --benchmark_report_aggregates_only=true \
  --benchmark_counters_tabular=true "$@"

# Peak memory of a real `bodyskel extract` process on the 1M-triangle body (the benchmark
# process holds other benchmarks' inputs, so its own peak overstates it).
body="$BODYSKEL_BENCH_CACHE/body_s1_1000000.ply"
if [[ -f "$body" ]]; then
  python3 - "$build/bodyskel" "$body" "$out" <<'PY'
import json, resource, statistics, subprocess, sys, tempfile, time
exe, body, out = sys.argv[1:4]
walls = []
with tempfile.TemporaryDirectory() as tmp:
    for _ in range(3):
        t0 = time.monotonic()
        subprocess.run([exe, "extract", body, "-o", tmp, "--no-glb", "--no-dae", "--no-bvh", "--no-svg", "-q"], check=True)
        walls.append(time.monotonic() - t0)
peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
with open(out) as f:
    j = json.load(f)
j["context"]["extract_1m_process"] = {"median_wall_s": statistics.median(walls), "peak_rss_mib": peak_kib / 1024}
with open(out, "w") as f:
    json.dump(j, f, indent=1)
PY
fi

python3 scripts/bench_table.py "$out"
