#!/usr/bin/env bash
# Builds postfx_bench (Release) and runs it: JSON to out/bench/postfx.json, the console table
# to out/bench/postfx.txt, and bench/summarize.py's markdown to out/bench/postfx.md.
# About 5-7 minutes on 2 cores. Give the machine to the benchmark: other load skews it.
#
# Environment (all optional):
#   BUILD_DIR     build folder                          (build/bench-release)
#   OUT_DIR       output folder                         (out/bench)
#   JOBS          parallel build jobs                   (2)
#   FILTER        --benchmark_filter regex              (. = everything)
#   MIN_TIME      seconds per repetition                (0.2)
#   REPETITIONS   repetitions, median reported          (3)
# Extra arguments go to postfx_bench, e.g. bench/run.sh --benchmark_filter='chain/.*/1920x1080'.
# To redo rows a busy machine spoiled and merge them (later files win):
#   FILTER='^pass/' OUT_DIR=out/bench/rerun bench/run.sh
#   bench/summarize.py out/bench/postfx.json out/bench/rerun/postfx.json > out/bench/postfx.md
set -euo pipefail

root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
build=${BUILD_DIR:-$root/build/bench-release}
out=${OUT_DIR:-$root/out/bench}
jobs=${JOBS:-2}
filter=${FILTER:-.}
min_time=${MIN_TIME:-0.2}
repetitions=${REPETITIONS:-3}

mkdir -p "$(dirname "$build")"
cmake -S "$root" -B "$build" -DCMAKE_BUILD_TYPE=Release -DBOKEH_BUILD_BENCH=ON >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$jobs" --target postfx_bench

mkdir -p "$out"
load=$(cut -d' ' -f1 /proc/loadavg)
echo "load average before the run: $(cut -d' ' -f1-3 /proc/loadavg)"
if awk -v l="$load" 'BEGIN { exit !(l > 0.5) }'; then
  echo "warning: the machine is busy (load $load); the results, threads:2 above all, will be low"
fi
"$build/bench/postfx_bench" \
  --benchmark_filter="$filter" \
  --benchmark_min_time="$min_time" \
  --benchmark_repetitions="$repetitions" \
  --benchmark_report_aggregates_only="$([ "$repetitions" -gt 1 ] && echo true || echo false)" \
  --benchmark_out="$out/postfx.json" --benchmark_out_format=json \
  "$@" 2>&1 | tee "$out/postfx.txt"
python3 "$root/bench/summarize.py" "$out/postfx.json" >"$out/postfx.md"
echo "load average after the run: $(cut -d" " -f1-3 /proc/loadavg)"
echo "wrote $out/postfx.json, $out/postfx.txt and $out/postfx.md"
