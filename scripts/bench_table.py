#!/usr/bin/env python3
"""Turns a bodyskel_bench JSON result (scripts/bench.sh) into the markdown of bench/README.md:
the targets with their measured values, the pipeline per size, and every other benchmark.

    python3 scripts/bench_table.py bench/results/2025-01-01.json
"""
import json
import re
import sys


def load(path):
    with open(path) as f:
        j = json.load(f)
    runs = {}  # run name -> {"ms": median real ms, "counters": {...}}
    for b in j["benchmarks"]:
        agg = b.get("aggregate_name")
        if agg not in (None, "median"):
            continue
        if b.get("error_occurred"):
            runs[b["run_name"]] = {"ms": None, "error": b.get("error_message", "error"), "counters": {}}
            continue
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[b.get("time_unit", "ns")]
        skip = {"name", "run_name", "run_type", "aggregate_name", "aggregate_unit", "family_index",
                "per_family_instance_index", "repetitions", "repetition_index", "threads", "iterations",
                "real_time", "cpu_time", "time_unit", "label"}
        counters = {k: v for k, v in b.items() if k not in skip and isinstance(v, (int, float))}
        runs[b["run_name"]] = {"ms": b["real_time"] * scale, "counters": counters}
    return j["context"], runs


def split(run_name):
    """('BM_EndToEnd/opencl', 1000) for 'BM_EndToEnd/opencl/ktris:1000/real_time'; size None if unsized."""
    parts = [p for p in run_name.split("/") if p not in ("real_time", "manual_time")]
    size = None
    for p in list(parts):
        m = re.fullmatch(r"ktris:(\d+)", p)
        if m:
            size = int(m.group(1))
            parts.remove(p)
    return "/".join(parts), size


def fmt_ms(ms):
    if ms is None:
        return "error"
    if ms >= 1000:
        return f"{ms / 1000:.2f} s"
    return f"{ms:.1f} ms" if ms >= 0.1 else f"{ms * 1000:.1f} us"


def size_name(k):
    return f"{k // 1000}M" if k >= 1000 else f"{k}k"


def main(path):
    ctx, runs = load(path)
    sized, other = {}, []
    for name, r in runs.items():
        row, size = split(name)
        if size is None:
            other.append((name, r))
        else:
            sized.setdefault(row, {})[size] = r
    sizes = sorted({s for row in sized.values() for s in row})
    lines = []
    cpu = f'{ctx.get("num_cpus", "?")} x {ctx.get("mhz_per_cpu", "?")} MHz'
    reps = ctx.get("repetitions_of_targets")
    lines.append(f'Measured {ctx.get("date", "?")} on {ctx.get("host_name", "?")} ({cpu}) by `scripts/bench.sh`; '
                 + (f"median of {reps} runs for the targets' benchmarks, one run for the others." if reps else ""))
    loadavg = ctx.get("load_average_1min")
    if loadavg:
        lines.append(f'Load average (1 min) {loadavg["start"]:.1f} at the start, {loadavg["end"]:.1f} at the end: '
                     'above 0 means other processes shared the cores.')
    lines.append("")

    # Targets.
    def get(row, size, counter=None):
        r = sized.get(row, {}).get(size)
        if not r or r["ms"] is None:
            return None
        return r["ms"] if counter is None else r["counters"].get(counter)

    def verdict(value, limit, unit, fmt="{:.2f}"):
        if value is None:
            return "not measured", ""
        ok = value <= limit
        miss = "" if ok else f" (missed by {fmt.format(value - limit)} {unit}, x{value / limit:.2f})"
        return fmt.format(value) + f" {unit}", ("met" if ok else "MISSED") + miss

    lines.append("| Target | Limit | Measured | |")
    lines.append("|---|---|---|---|")
    e2e1 = get("BM_EndToEnd/opencl", 1000)
    load1 = get("BM_LoadOnly", 1000)
    v, s = verdict(e2e1 / 1000 if e2e1 else None, 1.0, "s")
    lines.append(f"| 1M binary PLY -> joints.json, median wall | 1.0 s | {v} | {s} |")
    ratio = e2e1 / load1 if e2e1 and load1 else None
    v, s = verdict(ratio, 3.0, "x load")
    lines.append(f"| same, over load only ({fmt_ms(load1) if load1 else '?'}) | 3 x | {v} | {s} |")
    e2e5 = get("BM_EndToEnd/opencl", 5000)
    v, s = verdict(e2e5 / 1000 if e2e5 else None, 5.0, "s")
    lines.append(f"| 5M binary PLY -> joints.json | 5.0 s | {v} | {s} |")
    proc = ctx.get("extract_1m_process")
    if proc:
        v, s = verdict(proc["peak_rss_mib"], 400, "MiB", "{:.0f}")
        lines.append(f"| peak memory at 1M (`bodyskel extract` process) | 400 MiB | {v} | {s} |")
    else:
        bound = get("BM_EndToEnd/opencl", 1000, "peak_rss_MiB")
        v, s = verdict(bound, 400, "MiB", "{:.0f}")
        lines.append(f"| peak memory at 1M (bench process, an upper bound) | 400 MiB | {v} | {s} |")
    for row in sorted(sized):
        if row.endswith("/opencl") and row[:-7] + "/tbb" in sized:
            for size in sizes:
                cl, tbb = get(row, size, "level_sets_ms"), get(row[:-7] + "/tbb", size, "level_sets_ms")
                if cl is not None and tbb is not None:
                    ok = cl <= tbb
                    lines.append(f"| {row[3:-7]} level sets at {size_name(size)}: OpenCL <= TBB | {tbb:.1f} ms (TBB) "
                                 f"| {cl:.1f} ms | {'met' if ok else 'MISSED (x%.2f)' % (cl / tbb)} |")
    for name, r in other:
        m = re.fullmatch(r"BM_LevelSets(\w+)/opencl/(.*)", name)
        if m and r["ms"] is not None:
            tbb = runs.get(name.replace("/opencl/", "/tbb/"))
            if tbb and tbb["ms"] is not None:
                ok = r["ms"] <= tbb["ms"]
                lines.append(f"| kernel {m.group(1)} {m.group(2).replace('/real_time', '')}: OpenCL <= TBB "
                             f"| {fmt_ms(tbb['ms'])} (TBB) | {fmt_ms(r['ms'])} | "
                             f"{'met' if ok else 'MISSED (x%.2f)' % (r['ms'] / tbb['ms'])} |")
    lines.append("")

    # Pipeline per size.
    lines.append("| Benchmark (median wall) | " + " | ".join(size_name(s) for s in sizes) + " |")
    lines.append("|---|" + "---|" * len(sizes))
    for row in sorted(sized):
        cells = []
        for size in sizes:
            r = sized[row].get(size)
            cells.append("" if r is None else fmt_ms(r["ms"]))
        lines.append(f"| {row} | " + " | ".join(cells) + " |")
    lines.append("")

    # Where the end-to-end time goes.
    stage_rows = ["BM_EndToEnd/opencl", "BM_EndToEnd/opencl_kernels", "BM_EndToEnd/tbb"]
    for row in stage_rows:
        if row not in sized:
            continue
        stages = []
        for r in sized[row].values():
            stages += [k for k in r["counters"] if k.endswith("_ms") and k not in stages]
        lines.append(f"| {row} stages | " + " | ".join(size_name(s) for s in sizes) + " |")
        lines.append("|---|" + "---|" * len(sizes))
        for st in stages:
            cells = []
            for size in sizes:
                v = get(row, size, st)
                cells.append("" if v is None else fmt_ms(v))
            lines.append(f"| {st[:-3]} | " + " | ".join(cells) + " |")
        lines.append("")

    if other:
        lines.append("| Other benchmarks | median wall | counters |")
        lines.append("|---|---|---|")
        for name, r in sorted(other):
            counters = ", ".join(f"{k} {v:.4g}" for k, v in sorted(r["counters"].items()))
            lines.append(f"| {name.replace('/real_time', '')} | {fmt_ms(r['ms'])} | {counters} |")
        lines.append("")
    print("\n".join(lines))


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: bench_table.py RESULT.json")
    main(sys.argv[1])
