#!/usr/bin/env bash
# The README's test command: installs what is missing (as root), then builds and runs the
# whole test suite three ways: Release with warnings as errors, Debug with ASan+UBSan, and
# ThreadSanitizer for the threaded code (post-FX passes, renderer); a short fuzzing run
# (scripts/fuzz.sh); postfx cross-built for aarch64, its tests run under qemu-user
# (scripts/test_arm.sh). Also checks formatting, and builds examples/ against the installed
# package.
set -euo pipefail
cd "$(dirname "$0")/.."
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/deps.sh

step() { printf '\n== %s\n' "$*"; }

build_and_test() {  # name, then extra CMake flags
  local name=$1
  shift
  step "build ($name)"
  cmake -S . -B "build/$name" -DBOKEH_WERROR=ON "$@" >"build/$name.configure.log" 2>&1 ||
    { cat "build/$name.configure.log"; return 1; }
  # shellcheck disable=SC2086  # BUILD_TARGETS is a list of target names
  cmake --build "build/$name" -j"$jobs" ${BUILD_TARGETS:+--target $BUILD_TARGETS}
  step "test ($name)"
  ctest --test-dir "build/$name" --output-on-failure -j"$jobs" ${CTEST_FILTER:+-R "$CTEST_FILTER"} \
    ${CTEST_EXCLUDE:+-E "$CTEST_EXCLUDE"}
}

mkdir -p build
if command -v clang-format >/dev/null; then
  step "format (clang-format --dry-run against .clang-format)"
  git ls-files '*.cpp' '*.h' | xargs clang-format --dry-run --Werror
fi

build_and_test release -DCMAKE_BUILD_TYPE=Release
# The package as another project takes it: installed, examples/ built against it and run, and
# pkg-config's flags (scripts/test_package.sh, well under a minute).
step "package (cmake --install, examples/ against it, pkg-config)"
bash scripts/test_package.sh build/release
# LSan: Mesa's GL driver (the GL path's tests) keeps allocations it never frees; suppressed by
# library name only (scripts/lsan_mesa.supp). GameWindowAbuse runs in the Release build only:
# under ASan, when it still started its own Xvfb, that server named a display and then took no
# client in two runs of three; it now runs under xvfb-run, not yet tried under ASan.
ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
  LSAN_OPTIONS="suppressions=$PWD/scripts/lsan_mesa.supp" CTEST_EXCLUDE='GameWindowAbuse' \
  build_and_test asan-ubsan -DCMAKE_BUILD_TYPE=Debug -DBOKEH_SANITIZE=ON -DBOKEH_BUILD_BENCH=OFF
# TSan: the threaded code: the post-FX suite (its pool at 1, 2 and 7 threads), the renderer, and
# the game's frame path: the tone map's helper thread on the CPU path and on the GL stage (Mesa's
# driver threads suppressed by library name: scripts/tsan_mesa.supp).
TSAN_OPTIONS="halt_on_error=1 suppressions=$PWD/scripts/tsan_mesa.supp" \
  CTEST_FILTER='^(Dof|Simd|Coc|Downsample|Bokeh|Layered|Raster|game\.FramePath)\.|^game\.GameGl\.DisplayPixels' \
  BUILD_TARGETS="postfx_tests engine_tests game_tests game_gl_tests" \
  build_and_test tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DBOKEH_TSAN=ON -DBOKEH_BUILD_BENCH=OFF
# Fuzzing: every past finding replayed, then each target fuzzed 12 s from the seeds (about a
# minute in all, plus the fuzz build); scripts/fuzz.sh SECONDS for a longer run.
if command -v clang++-14 >/dev/null; then
  step "fuzz (libFuzzer + ASan + UBSan, 12 s a target)"
  bash scripts/fuzz.sh 12
fi
# Arm: postfx and its tests cross-built for aarch64 and run under qemu-user, every Arm SIMD
# target (NEON, SVE, SVE2, SVE-256, SVE2-128) against the scalar reference (scripts/test_arm.sh).
step "arm (aarch64 cross-build, postfx tests under qemu-user)"
bash scripts/test_arm.sh build/arm
step "all test builds passed"
