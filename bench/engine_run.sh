#!/usr/bin/env bash
# Builds engine_bench and the scenes (Release) and runs it: JSON to out/bench/engine.json,
# the console table to out/bench/engine.txt, a markdown table to out/bench/engine.md.
# About 2-3 minutes on 2 cores. Give the machine to the benchmark: other load skews it.
# Environment: BUILD_DIR (build/bench-release), OUT_DIR (out/bench), REPETITIONS (3).
# Extra arguments go to engine_bench, e.g. bench/engine_run.sh --benchmark_filter=atrium.
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build/bench-release}
out=${OUT_DIR:-$root/out/bench}
repetitions=${REPETITIONS:-3}

mkdir -p "$(dirname "$build")" "$out"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBOKEH_BUILD_BENCH=ON >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j2 --target engine_bench scenes
echo "load average before the run: $(cut -d' ' -f1-3 /proc/loadavg)"
"$build/bench/engine_bench" --benchmark_repetitions="$repetitions" \
  --benchmark_report_aggregates_only="$([ "$repetitions" -gt 1 ] && echo true || echo false)" \
  --benchmark_out="$out/engine.json" --benchmark_out_format=json "$@" 2>&1 | tee "$out/engine.txt"
python3 - "$out/engine.json" >"$out/engine.md" <<'PY'
import json, sys
rows = {}
for b in json.load(open(sys.argv[1]))["benchmarks"]:
    if b.get("aggregate_name", "median") != "median":
        continue
    parts = b["run_name"].split("/")  # frame/<scene>/<W>x<H>/threads:<n>/...
    rows[(parts[1], parts[2], parts[3])] = b
print("| scene | resolution | threads | ms / frame | set-up + binning | raster + G-buffer | light | triangles/s | pixels/s |")
print("|---|---|---|---|---|---|---|---|---|")
for (scene, res, threads), b in rows.items():
    print(f"| {scene} | {res} | {threads.split(':')[1]} | {b['real_time']:.1f} | {b['setup_ms']:.1f} | "
          f"{b['raster_ms']:.1f} | {b['light_ms']:.1f} | {b['Mtriangles/s']:.2f} M | {b['MP/s']:.1f} M |")
PY
echo "wrote $out/engine.json, $out/engine.txt and $out/engine.md"
