#!/usr/bin/env bash
# Coverage-guided fuzzing (libFuzzer, clang-14, ASan + UBSan) of what reads untrusted files:
# the glTF loader, the image readers behind dof apply, the game's script parser and the dof
# flag parser. Builds fuzz/ in build/fuzz, replays the checked-in regression inputs
# (tests/data/fuzz/<target>/, every past finding), then fuzzes each target for SECONDS
# (default 60) from its corpus (build/fuzz/corpus/<target>, kept between runs) seeded with the
# project's own files: fuzz/seeds/, a generated scene (build/*/assets/teapots.glb) and
# assets/game/*.txt. Prints per target the executions, the corpus size and any finding
# (saved under build/fuzz/findings/<target>/); exit status 1 when there is one.
#
#   bash scripts/fuzz.sh [SECONDS]
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=${1:-60}
case "$seconds" in '' | *[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number" >&2; exit 2 ;; esac
cxx=${FUZZ_CXX:-clang++-14}
command -v "$cxx" >/dev/null || { echo "fuzz.sh: $cxx not found (bash scripts/deps.sh)" >&2; exit 1; }

out=build/fuzz
cmake -S fuzz -B "$out" -DCMAKE_CXX_COMPILER="$cxx" >"$out.configure.log" 2>&1 ||
  { cat "$out.configure.log"; exit 1; }
cmake --build "$out" -j"$(nproc 2>/dev/null || echo 2)" >"$out.build.log" 2>&1 ||
  { tail -40 "$out.build.log"; exit 1; }

# libFuzzer takes folders: the generated scene is copied into one. The smallest (teapots,
# 320 KB; the others pass -max_len) brings real meshes, materials and images.
mkdir -p "$out/seeds_gltf"
scene=$(find build -maxdepth 3 -path '*/assets/teapots.glb' 2>/dev/null | head -1)
[ -n "$scene" ] && cp "$scene" "$out/seeds_gltf/"
seeds_for() {  # target: its seed folders that exist (git keeps no empty folder; libFuzzer
  # stops at a missing one)
  local d
  for d in "fuzz/seeds/$1" $(case "$1" in gltf) echo "$out/seeds_gltf" ;; script) echo assets/game ;; esac); do
    if [ -d "$d" ]; then echo "$d"; fi
  done
}

# Leaks are findings too, but OpenImageIO's plugin registry and libpng keep what they allocate
# once; the other sanitizers stay strict.
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=0:abort_on_error=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
status=0
summary=()
for t in gltf image script args; do
  bin="$out/fuzz_$t"
  corpus="$out/corpus/$t"
  findings="$out/findings/$t"
  mkdir -p "$corpus" "$findings"
  # Every past finding first: each must now be handled (runs every file once).
  if compgen -G "tests/data/fuzz/$t/*" >/dev/null; then
    if ! "$bin" -runs=1 tests/data/fuzz/"$t"/* >"$out/regress_$t.log" 2>&1; then
      tail -30 "$out/regress_$t.log"
      echo "fuzz.sh: a regression input of fuzz_$t fails again (log: $out/regress_$t.log)" >&2
      status=1
    fi
  fi
  # shellcheck disable=SC2046  # the seed list is one path a line, none with spaces
  "$bin" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=3072 -max_len=1048576 \
    -print_final_stats=1 -artifact_prefix="$findings/" "$corpus" $(seeds_for "$t") \
    >"$out/fuzz_$t.log" 2>&1 || status=1
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$out/fuzz_$t.log" | grep -o '[0-9]*$' || echo 0)
  files=$(find "$corpus" -type f | wc -l)
  bytes=$(du -sk "$corpus" | cut -f1)
  found=$(find "$findings" -type f | wc -l)
  summary+=("$(printf '%-12s %12s %10s %10s %9s' "fuzz_$t" "$execs" "$files" "${bytes} KiB" "$found")")
done
printf '\n%-12s %12s %10s %10s %9s\n' target executions corpus size findings
printf '%s\n' "${summary[@]}"
if [ "$status" -ne 0 ]; then
  echo "fuzz.sh: findings or failures; see $out/fuzz_<target>.log and $out/findings/" >&2
fi
exit "$status"
