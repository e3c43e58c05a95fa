#!/usr/bin/env python3
"""Compares builds of one Google Benchmark binary on a shared, noisy machine.

Runs each binary in turn, several rounds, the order reversed every other round so that a
drift of the machine's speed falls on all of them alike; in each run every benchmark is
repeated and its fastest repetition kept (the one least disturbed by other load). Prints a
Markdown table: per benchmark and binary the fastest of all rounds and the spread of the
rounds' fastest, then each binary's ratio to the first. Counters (engine_bench's setup_ms,
say) are reported the same way with --counter.

  bench/ab.py --filter='^frame/atrium/1280x720/' --counter setup_ms \\
      build-before/bench/engine_bench build/bench/engine_bench > ab.md

In each cell the first figure is the fastest of all rounds, and the ratios divide those.
"""
import argparse
import json
import re
import subprocess
import sys


def run_once(binary, bench_filter, repetitions, counters):
    """One run: {benchmark: {"real_time": min ms, counter: min}} over its repetitions."""
    cmd = [binary, f"--benchmark_filter={bench_filter}",
           f"--benchmark_repetitions={repetitions}", "--benchmark_format=json"]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        sys.exit(f"ab.py: {binary} failed ({proc.returncode}):\n{proc.stderr[-2000:]}")
    best = {}
    for row in json.loads(proc.stdout)["benchmarks"]:
        if row.get("run_type") != "iteration":
            continue
        scale = {"ns": 1e-6, "us": 1e-3, "ms": 1.0, "s": 1e3}[row.get("time_unit", "ns")]
        values = {"real_time": row["real_time"] * scale}
        for c in counters:
            if c in row:
                values[c] = row[c]
        entry = best.setdefault(row["run_name"], {})
        for k, v in values.items():
            entry[k] = min(v, entry.get(k, v))
    return best


def main():
    parser = argparse.ArgumentParser(
        description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("binaries", nargs="+", help="benchmark binaries, the first the baseline")
    parser.add_argument("--filter", default=".", help="--benchmark_filter regex [.]")
    parser.add_argument("--rounds", type=int, default=3, help="runs of each binary [3]")
    parser.add_argument("--repetitions", type=int, default=5,
                        help="repetitions a run; its fastest is kept [5]")
    parser.add_argument("--counter", action="append", default=[],
                        help="a user counter to report as well (repeatable)")
    args = parser.parse_args()
    if args.rounds < 1 or args.repetitions < 1:
        parser.error("--rounds and --repetitions must be at least 1")

    # results[binary][benchmark][key] = [fastest of each round]
    results = {b: {} for b in args.binaries}
    for r in range(args.rounds):
        order = args.binaries if r % 2 == 0 else list(reversed(args.binaries))
        for b in order:
            print(f"ab.py: round {r + 1}/{args.rounds}: {b}", file=sys.stderr)
            for name, values in run_once(b, args.filter, args.repetitions, args.counter).items():
                for k, v in values.items():
                    results[b].setdefault(name, {}).setdefault(k, []).append(v)

    keys = ["real_time"] + args.counter
    names = sorted({n for b in args.binaries for n in results[b]})
    header = ["benchmark", "measure"] + [f"`{b}`" for b in args.binaries]
    header += [f"ratio {i + 1}/1" for i in range(1, len(args.binaries))]
    print("| " + " | ".join(header) + " |")
    print("|" + "---|" * len(header))
    for name in names:
        for k in keys:
            cells, mins = [], []
            for b in args.binaries:
                v = results[b].get(name, {}).get(k)
                if not v:
                    cells.append("-")
                    mins.append(None)
                    continue
                mins.append(min(v))
                cells.append(f"{min(v):.3f} (rounds: {', '.join(f'{x:.3f}' for x in v)})")
            ratios = [f"{m / mins[0]:.3f}" if m and mins[0] else "-" for m in mins[1:]]
            label = "ms" if k == "real_time" else k
            short = re.sub(r"/(min_time:[0-9.]+|real_time|repeats:[0-9]+)", "", name)
            print("| " + " | ".join([short, label] + cells + ratios) + " |")


if __name__ == "__main__":
    main()
