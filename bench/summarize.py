#!/usr/bin/env python3
"""Turn postfx_bench's JSON (--benchmark_out=...json) into markdown tables for the README.

Usage: bench/summarize.py out/bench/postfx.json [rerun.json ...] [--all] > out/bench/postfx.md

Several files merge: a benchmark in a later file replaces the same benchmark in an earlier
one (e.g. a filtered rerun of rows a busy machine spoiled); the context is the first file's.

Python 3 standard library only. With repetitions, the median aggregate of each benchmark is
used (or the median of its repetitions when only those were written); the coefficient of
variation is shown where it was reported so noisy rows stand out.
"""

import argparse
import json
import statistics
import sys

TIME_SCALE_TO_MS = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}
# Presets in the registry's order: postfx_bench writes it to the context (preset_order); this
# list fills in for files from before it did. Methods' own passes sort between the shared ones.
METHOD_ORDER = []
TARGET_ORDER = ["scalar", "hwy-scalar", "sse4", "avx2", "avx512"]
PASS_ORDER = ["coc", "downsample", "*", "composite"]


def order(seq, value):
    """Position of value in seq; unknown values sort after the known ones (before a trailing
    '*' placeholder's successors when seq has one), by name."""
    if value in seq:
        return (seq.index(value), "")
    return (seq.index("*") if "*" in seq else len(seq), value)


def pixels(res):
    w, h = res.split("x")
    return int(w) * int(h)


def parse_name(name):
    """Fields of one benchmark name, or None for names this script does not know."""
    parts = [p for p in name.split("/") if p != "real_time"]
    threads = None
    if parts and parts[-1].startswith("threads:"):
        threads = int(parts[-1].split(":")[1])
        parts = parts[:-1]
    kind = parts[0] if parts else ""
    if kind == "chain" and len(parts) == 4:
        return {"kind": kind, "method": parts[1], "target": parts[2], "res": parts[3], "threads": threads}
    if kind == "pass" and len(parts) == 5:
        return {"kind": kind, "pass": parts[1], "method": parts[2], "target": parts[3], "res": parts[4],
                "threads": threads}
    if kind == "linear" and len(parts) == 5:
        return {"kind": kind, "series": parts[1], "method": parts[2], "target": parts[3], "res": parts[4],
                "threads": threads}
    if kind == "peak" and len(parts) == 3:
        return {"kind": kind, "target": parts[2], "threads": threads}
    if kind == "mem" and len(parts) == 2:
        return {"kind": kind, "op": parts[1], "threads": threads}
    return None


def load(path):
    with open(path) as f:
        doc = json.load(f)
    groups = {}  # run_name -> {"median": row, "cv": row, "runs": [rows]}
    for b in doc.get("benchmarks", []):
        b["source"] = path
        if b.get("error_occurred"):
            continue
        run = b.get("run_name", b["name"])
        g = groups.setdefault(run, {"runs": []})
        if b.get("run_type") == "aggregate":
            g[b.get("aggregate_name", "")] = b
        else:
            g["runs"].append(b)
    rows = []
    for run, g in groups.items():
        fields = parse_name(run)
        if fields is None:
            continue
        if "median" in g:
            src = dict(g["median"])
        elif g["runs"]:
            runs = g["runs"]
            src = dict(runs[0])
            if len(runs) > 1:  # repetitions without aggregates: take medians ourselves
                for key, value in runs[0].items():
                    if isinstance(value, (int, float)) and not isinstance(value, bool):
                        src[key] = statistics.median(r[key] for r in runs if key in r)
        else:
            continue
        row = dict(fields)
        row["ms"] = src["real_time"] * TIME_SCALE_TO_MS.get(src.get("time_unit", "ns"), 1e-6)
        for key in ("MP/s", "GFLOP/s", "fraction_of_peak", "fraction_of_target_peak", "working_MB", "GB/s",
                    "ns_per_px", "floor_ms", "floor_ratio"):
            if key in src:
                row[key] = src[key]
        cv = g.get("cv")
        if cv is not None:
            row["cv"] = cv["real_time"]  # Google Benchmark reports cv as a fraction
        row["run_name"] = run
        row["source"] = src["source"]
        rows.append(row)
    return doc.get("context", {}), rows


def load_all(paths):
    ctx, merged = {}, {}
    for i, path in enumerate(paths):
        c, rows = load(path)
        if i == 0:
            ctx = c
        for r in rows:
            merged[r["run_name"]] = r  # later files win
    return ctx, list(merged.values())


def fmt(value, digits=2):
    if value is None:
        return "–"
    if isinstance(value, float) and abs(value) >= 1000:
        return f"{value:,.0f}"
    return f"{value:.{digits}f}"


def pct(value):
    return "–" if value is None else f"{100.0 * value:.1f} %"


def table(header, rows):
    out = ["| " + " | ".join(header) + " |", "|" + "|".join("---" for _ in header) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def chain_key(r):
    return (pixels(r["res"]), order(METHOD_ORDER, r["method"]), order(TARGET_ORDER, r["target"]), r["threads"])


def chain_table(rows, show_cv):
    header = ["method", "target", "resolution", "threads", "ms / frame", "MP/s", "GFLOP/s", "fraction of peak",
              "floor ms", "floor ratio", "working MB"]
    if show_cv:
        header.append("cv")
    body = []
    for r in sorted(rows, key=chain_key):
        line = [r["method"], r["target"], r["res"], r["threads"], fmt(r["ms"]), fmt(r.get("MP/s"), 1),
                fmt(r.get("GFLOP/s"), 1), pct(r.get("fraction_of_peak")), fmt(r.get("floor_ms")),
                fmt(r.get("floor_ratio"), 1), fmt(r.get("working_MB"), 1)]
        if show_cv:
            line.append(pct(r.get("cv")))
        body.append(line)
    return table(header, body)


def fit_line(xs, ys):
    """Least squares y = a + b x; returns a, b, r^2."""
    n = len(xs)
    mx, my = sum(xs) / n, sum(ys) / n
    sxx = sum((x - mx) ** 2 for x in xs)
    if sxx == 0:
        return my, 0.0, 1.0
    b = sum((x - mx) * (y - my) for x, y in zip(xs, ys)) / sxx
    a = my - b * mx
    ss_tot = sum((y - my) ** 2 for y in ys)
    ss_res = sum((y - (a + b * x)) ** 2 for x, y in zip(xs, ys))
    return a, b, 1.0 - ss_res / ss_tot if ss_tot > 0 else 1.0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("json", nargs="+", help="postfx_bench --benchmark_out file(s); later ones win")
    ap.add_argument("--all", action="store_true", help="every chain row, not only 1920x1080 and the best two targets")
    args = ap.parse_args()
    ctx, rows = load_all(args.json)
    METHOD_ORDER[:] = [m for m in ctx.get("preset_order", "").split(",") if m]
    if not rows:
        sys.exit(f"{', '.join(args.json)}: no postfx_bench results")
    show_cv = any("cv" in r for r in rows)
    best = ctx.get("best_target", "")
    out = []

    out.append("## postfx benchmark\n")
    out.append(f"- CPU: {ctx.get('cpu_model', '?')}, {ctx.get('hardware_threads', ctx.get('num_cpus', '?'))} "
               f"hardware threads, {ctx.get('mhz_per_cpu', '?')} MHz nominal")
    if ctx.get("caches_cpuid"):
        out.append(f"- Caches per core (CPUID): {ctx['caches_cpuid']}")
    out.append(f"- Date: {ctx.get('date_utc', ctx.get('date', '?'))}; postfx built {ctx.get('postfx_build_type', '?')} "
               f"with GCC {ctx.get('compiler', '?')}")
    out.append(f"- Targets: {ctx.get('available_targets', '?')} (best: {best or '?'})")
    load_avg = ctx.get("load_avg")
    if load_avg:
        out.append(f"- Load average at start: {', '.join(f'{x:.2f}' for x in load_avg)}")
    if len(args.json) > 1:
        counts = {p: sum(1 for r in rows if r["source"] == p) for p in args.json}
        out.append("- Sources (later replace earlier): " + ", ".join(f"{p} ({n} rows)" for p, n in counts.items()))
    out.append("- Times are wall clock, median of the repetitions where there were several. GFLOP/s counts the "
               "blur and gather passes' useful FMAs only (2 flops each, bench/chain_floor.cpp); fraction of peak "
               "divides by the measured peak FMA rate of the best target at the same thread count. Floor: those "
               "FMAs and the composite's at the row's own target's peak plus 28 bytes a pixel at the triad "
               "bandwidth, both measured at start-up; floor ratio = ms / floor.\n")

    peaks = [r for r in rows if r["kind"] == "peak"]
    mems = [r for r in rows if r["kind"] == "mem"]
    if peaks or mems:
        out.append("### Machine\n")
        body = []
        for r in sorted(peaks, key=lambda r: (order(TARGET_ORDER, r["target"]), r["threads"])):
            start = ctx.get(f"peak_gflops_{r['target']}_threads{r['threads']}")
            body.append([f"peak FMA, {r['target']}", r["threads"], f"{fmt(r.get('GFLOP/s'), 1)} GFLOP/s",
                         f"{start} GFLOP/s" if start else "–"])
        for r in sorted(mems, key=lambda r: (r["op"], r["threads"])):
            body.append([f"memory {r['op']} (64 MiB arrays)", r["threads"], f"{fmt(r.get('GB/s'), 1)} GB/s", "–"])
        out.append(table(["measure", "threads", "benchmark", "start-up (feeds fraction of peak)"], body))
        out.append("")

    chains = [r for r in rows if r["kind"] == "chain"]
    if chains:
        key_targets = {best, "avx2"}
        key = [r for r in chains if r["res"] == "1920x1080" and r["target"] in key_targets]
        out.append("### Whole chain, 1920x1080\n" if not args.all else "### Whole chain\n")
        out.append(chain_table(chains if args.all else key, show_cv))
        out.append("")
        if not args.all:
            rest = [r for r in chains if r not in key]
            if rest:
                out.append("<details><summary>All chain rows</summary>\n")
                out.append(chain_table(chains, show_cv))
                out.append("\n</details>\n")

    passes = [r for r in rows if r["kind"] == "pass"]
    conv = [r for r in passes if r.get("GFLOP/s") is not None]
    if conv:
        out.append("### Convolution passes\n")
        body = []
        for r in sorted(conv, key=lambda r: (pixels(r["res"]), order(METHOD_ORDER, r["method"]),
                                             order(PASS_ORDER, r["pass"]), order(TARGET_ORDER, r["target"]),
                                             r["threads"])):
            body.append([r["pass"], r["method"], r["target"], r["res"], r["threads"], fmt(r["ms"], 3),
                         fmt(r.get("GFLOP/s"), 1), pct(r.get("fraction_of_peak")),
                         pct(r.get("fraction_of_target_peak"))])
        out.append(table(["pass", "method", "target", "resolution", "threads", "ms", "GFLOP/s", "fraction of peak",
                          "fraction of target's peak"], body))
        out.append("")
    other = [r for r in passes if r not in conv]
    if other:
        out.append("### Other passes\n")
        body = []
        for r in sorted(other, key=lambda r: (pixels(r["res"]), order(PASS_ORDER, r["pass"]),
                                              order(METHOD_ORDER, r["method"]), order(TARGET_ORDER, r["target"]),
                                              r["threads"])):
            body.append([r["pass"], r["method"], r["target"], r["res"], r["threads"], fmt(r["ms"], 3),
                         fmt(r.get("MP/s"), 0), fmt(r.get("GB/s"), 1)])
        out.append(table(["pass", "method", "target", "resolution", "threads", "ms", "MP/s",
                          "GB/s (least traffic)"], body))
        out.append("")

    lin = [r for r in rows if r["kind"] == "linear"]
    by_pixels = [r for r in lin if r["series"] == "pixels"]
    if by_pixels:
        out.append("### Cost against pixels (one thread)\n")
        body = []
        for method in sorted({r["method"] for r in by_pixels}, key=lambda m: order(METHOD_ORDER, m)):
            series = sorted((r for r in by_pixels if r["method"] == method), key=lambda r: pixels(r["res"]))
            xs = [pixels(r["res"]) / 1e6 for r in series]
            a, b, r2 = fit_line(xs, [r["ms"] for r in series])
            for r in series:
                body.append([method, r["target"], r["res"], fmt(r["ms"]), fmt(r["ms"] * 1e6 / pixels(r["res"]), 2)])
            body.append([method, "fit", "ms = a + b MP", f"a = {a:.2f} ms", f"b = {b:.2f} ms/MP, r² = {r2:.4f}"])
        out.append(table(["method", "target", "resolution", "ms / frame", "ns / pixel"], body))
        out.append("")
    for param in sorted({r["series"] for r in lin if r["series"] != "pixels"}):
        series_rows = [r for r in lin if r["series"] == param]
        for method in sorted({r["method"].rsplit("-" + param, 1)[0] for r in series_rows}):
            series = sorted((r for r in series_rows if r["method"].startswith(method + "-" + param)),
                            key=lambda r: int(r["method"].rsplit(param, 1)[1]))
            if len(series) < 2:
                continue
            xs = [int(r["method"].rsplit(param, 1)[1]) for r in series]
            a, b, r2 = fit_line(xs, [r["ms"] for r in series])
            out.append(f"### Cost against {method}'s {param} ({series[0]['res']}, one thread)\n")
            body = [[r["method"], r["target"], x, fmt(r["ms"]), fmt(r["ms"] / x, 3), fmt(a + b * x)]
                    for r, x in zip(series, xs)]
            out.append(table(["method", "target", param, "ms / frame", f"ms / {param}", "fit"], body))
            out.append(f"\nFit: ms = {a:.2f} + {b:.3f} x {param} (r² = {r2:.4f}). The slope is what one more "
                       f"unit of {param} costs; the constant is everything else (the CoC, downsample and "
                       "composite passes and the method's per-pixel work).\n")

    print("\n".join(out))


if __name__ == "__main__":
    main()
