#!/usr/bin/env bash
# The README's main command: installs what is missing (as root; otherwise says what to
# install), builds (Release, in build/), makes the stills, then plays the game sample:
#
#   a window (dofgame) when a display works: walk the atrium, aim down sights on the right
#   mouse button (controls in the README); or, with no display, the same game headless on
#   a scripted walk (assets/game/walk_atrium.txt), writing to out/game/:
#     frame_NNNNN.png, timing.csv        every 10th frame, and each frame's pass times and lens
#
# The stills, in out/ (made once; kept while newer than the tool):
#   out/example_color.exr, out/example_depth.exr   the example frame: linear HDR colour, depth in metres
#   out/example_sharp.png                          the frame, tone-mapped (exposure 0, clamp, sRGB)
#   out/example_<method>.exr / .png                depth of field: circular, gaussian, poisson, layered
#   out/<scene>.exr, out/<scene>_sharp.png         the project scenes (teapots, bokeh, atrium,
#   out/<scene>_circular.png                       fence) rendered by `dof render` at 1280x720,
#                                                  then circular and layered depth of field on each
#
# Extra arguments go to dofgame, e.g. scripts/run.sh --scene bokeh --f-number 2.8 --headless
# BUILD_DIR and OUT_DIR override build/ and out/.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
build=${BUILD_DIR:-build}
out=${OUT_DIR:-out}
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/deps.sh

mkdir -p "$build" "$out"
echo "== configure and build (Release) in $build/"
if ! cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >"$build/run.configure.log" 2>&1; then
  cat "$build/run.configure.log"
  exit 1
fi
cmake --build "$build" -j"$jobs" --target dof dofgame scenes
dof=$build/cli/dof

color=$out/example_color.exr depth=$out/example_depth.exr
if [ "$color" -nt "$dof" ] && [ "$depth" -nt "$dof" ]; then
  echo "== example frame: $color and $depth are up to date"
else
  echo "== example frame (1920x1080)"
  "$dof" example --out-color "$color" --out-depth "$depth" --width 1920 --height 1080
fi
"$dof" convert --in "$color" --out "$out/example_sharp.png"

# A 50 mm lens at f/1.4 focused on the 5 m subject: the lights at 40 m blur to ~17 px discs.
lens=(--focal-length 50 --f-number 1.4 --focus 5)
declare -A method_flags=(
  [circular]="--method circular --components 2"
  [gaussian]="--method gaussian"
  [poisson]="--method poisson"
  [layered]="--method layered"
)
for m in circular gaussian poisson layered; do
  echo "== dof apply: $m"
  # shellcheck disable=SC2086  # method_flags entries are word lists
  "$dof" apply --color "$color" --depth "$depth" --out "$out/example_$m.exr" \
    "${lens[@]}" ${method_flags[$m]}
  "$dof" convert --in "$out/example_$m.exr" --out "$out/example_$m.png"
done

# The project scenes through the software renderer, then the circular blur. Each scene's
# lens focuses on its subject: scene=focal-length:f-number:focus (m).
declare -A scene_lens=(
  [teapots]="35:1.4:4" [bokeh]="80:1.8:2.35" [atrium]="24:1.4:3" [fence]="35:1.4:5"
)
for scene in teapots bokeh atrium fence; do
  IFS=: read -r f n focus <<<"${scene_lens[$scene]}"
  echo "== dof render: $scene (1280x720), then circular depth of field at ${f} mm f/$n, focus $focus m"
  "$dof" render "$build/assets/$scene.glb" --out "$out/$scene.exr" --width 1280 --height 720 \
    --focal-length "$f"
  "$dof" convert --in "$out/$scene.exr" --out "$out/${scene}_sharp.png"
  "$dof" apply --color "$out/$scene.exr" --depth "$out/$scene.exr" --out "$out/${scene}_circular.png" \
    --focal-length "$f" --f-number "$n" --focus "$focus" --method circular --components 2
  "$dof" apply --color "$out/$scene.exr" --depth "$out/$scene.exr" --out "$out/${scene}_layered.png" \
    --focal-length "$f" --f-number "$n" --focus "$focus" --method layered
done

echo
echo "Stills in $(cd "$out" && pwd)/:"
for f in example_color.exr example_depth.exr example_sharp.png \
         example_circular.{exr,png} example_gaussian.{exr,png} example_poisson.{exr,png} \
         example_layered.{exr,png} \
         {teapots,bokeh,atrium,fence}.exr {teapots,bokeh,atrium,fence}_{sharp,circular,layered}.png; do
  echo "  $f"
done

# The game: a window when the display works (dofgame itself falls back to the headless run
# when it cannot open one), else the scripted walk written to out/game/.
echo
echo "== dofgame (the game sample)"
"$build/game/dofgame" --scene atrium --out "$out/game" --frame-every 10 "$@"
