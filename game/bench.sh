#!/usr/bin/env bash
# The game sample's fps benchmark (README, "The game sample"): every scene at 1280x720 and
# 1920x1080, headless, the scripted walk and aim of assets/game/bench.txt (8 s at 30 fps,
# 240 frames, simulated time, so every run draws the same frames), dofgame's default
# method at medium quality (dofgame --help lists the methods).
# Prints a Markdown table: medians per frame of the whole frame path (render + depth of field
# + tone map) and its parts, the fps that median allows, and the process's peak memory.
#
#   bash game/bench.sh [BUILD_DIR] [extra dofgame flags, e.g. --path gl --method NAME --quality low]
#   SCENES="atrium fence" bash game/bench.sh build    (a subset)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${1:-build}
shift || true
game=$build/game/dofgame
[ -x "$game" ] || { echo "bench.sh: no $game; build the dofgame target first" >&2; exit 1; }
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

median() {  # column name, csv: the median of that column
  awk -F, -v col="$1" 'NR == 1 { for (i = 1; i <= NF; i++) if ($i == col) c = i; next }
                       { print $c }' "$2" | sort -g |
    awk '{ v[NR] = $1 } END { m = (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2;
                              printf "%.1f", m }'
}

echo "| scene | resolution | fps (median frame) | frame ms | render ms | DoF ms | tone map ms | peak memory |"
echo "|---|---|---|---|---|---|---|---|"
for scene in ${SCENES:-teapots atrium bokeh fence}; do
  for size in 1280x720 1920x1080; do
    w=${size%x*} h=${size#*x}
    log=$out/$scene-$size.log
    "$game" --headless --scene "$scene" --script assets/game/bench.txt --width "$w" --height "$h" \
      --out "$out/$scene-$size" --frame-every 0 "$@" >"$log" 2>&1 ||
      { cat "$log" >&2; exit 1; }
    csv=$out/$scene-$size/timing.csv
    frame=$(median frame_ms "$csv")
    peak=$(sed -n 's/.*peak memory \([0-9]*\) MiB.*/\1/p' "$log")
    fps=$(awk -v f="$frame" 'BEGIN { printf "%.1f", 1000 / f }')
    echo "| $scene | $size | $fps | $frame | $(median render_ms "$csv") | $(median dof_ms "$csv") |" \
         "$(median display_ms "$csv") | $peak MiB |"
  done
done
