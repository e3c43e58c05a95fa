#!/usr/bin/env bash
# The installed package as another project uses it (a step of scripts/test.sh, about 30 s):
# installs a build (default build/release) into build/install, builds examples/ against it
# through find_package(bokeh), runs both examples on a frame the project renders and checks
# what they wrote, and compiles and links a program through pkg-config's bokeh-postfx.
#   bash scripts/test_package.sh [BUILD_DIR [OUT_DIR]]   (default build/release, build)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/release}
out=${2:-build}
prefix=$(realpath -m "$out/install")
examples=$out/examples
work=$out/package-check
dof=$build/cli/dof
fail() {
  echo "test_package: $*" >&2
  exit 1
}

rm -rf "$prefix" "$examples" "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$prefix" >"$work/install.log"
cmake -S examples -B "$examples" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_CXX_FLAGS="-Wall -Wextra -Wpedantic -Werror" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log"; fail "examples/ does not configure against $prefix"; }
cmake --build "$examples" -j"$(nproc 2>/dev/null || echo 2)"

# A small frame with depth: the teapots at 320x180, linear RGB + Z in metres.
"$dof" render "$build/assets/teapots.glb" --out "$work/frame.exr" --width 320 --height 180 >/dev/null
"$examples/postfx_exr" "$work/frame.exr" "$work/blurred.exr" 2 2
# The same lens through dof apply: converted to PNG by the same command, the two must be the
# same bytes, and not those of the sharp frame.
"$dof" apply --color "$work/frame.exr" --depth "$work/frame.exr:Z" --out "$work/apply.exr" \
  --focal-length 50 --f-number 2 --focus 2 --sensor-width 36 >/dev/null
for name in frame blurred apply; do
  "$dof" convert --in "$work/$name.exr" --out "$work/$name.png" >/dev/null
done
cmp -s "$work/blurred.png" "$work/apply.png" ||
  fail "postfx_exr's output differs from dof apply's with the same lens"
if cmp -s "$work/blurred.png" "$work/frame.png"; then fail "postfx_exr's output is its input"; fi

"$examples/frame_loop" "$build/assets/teapots.glb" "$work/loop.exr" 4
"$dof" convert --in "$work/loop.exr" --out "$work/loop.png" >/dev/null ||
  fail "frame_loop wrote no readable image"

# pkg-config: the flags it gives compile and link a program against the installed library.
pc=$(find "$prefix" -name bokeh-postfx.pc)
[[ -n $pc ]] || fail "no bokeh-postfx.pc under $prefix"
PKG_CONFIG_PATH=$(dirname "$pc")
export PKG_CONFIG_PATH
flags=$(pkg-config --cflags --libs bokeh-postfx)
printf '%s\n' '#include "postfx/dof.h"' \
  'int main() { return postfx::validate(postfx::DofSettings{}).empty() ? 0 : 1; }' >"$work/pc.cpp"
# shellcheck disable=SC2086  # flags is a list
c++ -std=c++20 "$work/pc.cpp" -o "$work/pc" $flags || fail "pkg-config's flags do not build: $flags"
# A shared build's library is found at run time through its folder, as for any prefix off the
# loader's path.
LD_LIBRARY_PATH=$(pkg-config --variable=libdir bokeh-postfx) "$work/pc" ||
  fail "the pkg-config program failed"
# docs/integration.md quotes the examples: each of its cpp blocks must be a run of whole lines
# of one of them, so the guide cannot drift from the code that is built and run here.
awk -v doc=docs/integration.md '
  FILENAME != doc { if (FNR == 1) text = text "\001\n"; text = text $0 "\n"; next }
  /^```cpp$/ { inside = 1; block = ""; next }
  inside && /^```$/ { inside = 0; blocks++; if (!index(text, "\n" block)) { bad++; printf "%s", block } next }
  inside { block = block $0 "\n" }
  END { if (bad || !blocks) exit 1 }
' examples/*.cpp docs/integration.md >"$work/doc_check.txt" ||
  { cat "$work/doc_check.txt"; fail "a code block of docs/integration.md is not in examples/*.cpp"; }
echo "package: examples built against $prefix and checked; pkg-config: $flags"
