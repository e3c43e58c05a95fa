#!/usr/bin/env bash
# The test command's Arm run: postfx and postfx_tests cross-built for aarch64 with Debian's cross
# compiler and arm64 multiarch packages (cmake/toolchain-aarch64.cmake, -DBOKEH_POSTFX_ONLY=ON),
# then run under qemu-user on emulated CPUs chosen so that every Arm SIMD target Highway compiles
# runs, each against the scalar reference (the whole postfx suite on each of the first three):
#
#   QEMU_CPU=max (SVE2, 512-bit vectors)   scalar neon sve sve2
#   max with 256-bit SVE vectors           scalar neon sve sve2 sve-256
#   max with 128-bit SVE vectors           scalar neon sve sve2 sve2-128
#   cortex-a72 (NEON, no SVE)              scalar neon   (Simd.* and Dof.* only)
#
# Each run checks that its CPU gives exactly the targets listed (BOKEH_EXPECT_TARGETS, read by
# Simd.TheTargetsTheTestCommandExpectsAreAvailable), so a target lost by the build or by
# Highway's dispatch fails the run instead of being skipped.
#
#   bash scripts/test_arm.sh [BUILD_DIR]   (default build/arm; installs its packages as root,
#                                          see scripts/deps.sh --arm)
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build/arm}
jobs=$(nproc 2>/dev/null || echo 2)

bash scripts/deps.sh --arm

mkdir -p "$(dirname "$build")"
cmake -S . -B "$build" -DCMAKE_TOOLCHAIN_FILE=cmake/toolchain-aarch64.cmake \
  -DBOKEH_POSTFX_ONLY=ON -DCMAKE_BUILD_TYPE=Release -DBOKEH_WERROR=ON >"$build.configure.log" 2>&1 ||
  { cat "$build.configure.log"; exit 1; }
cmake --build "$build" -j"$jobs" --target postfx_tests

run() {  # QEMU_CPU, the targets it must give, ctest's options
  local cpu=$1 targets=$2
  shift 2
  printf '\n== arm: QEMU_CPU=%s, targets: %s\n' "$cpu" "$targets"
  QEMU_CPU=$cpu BOKEH_EXPECT_TARGETS=$targets \
    ctest --test-dir "$build" --output-on-failure -j"$jobs" "$@"
}
run max "scalar neon sve sve2"
run max,sve-default-vector-length=32 "scalar neon sve sve2 sve-256"
run max,sve-default-vector-length=16 "scalar neon sve sve2 sve2-128"
# A CPU with NEON only (no SVE): what Best resolves to there, and NEON against the reference.
run cortex-a72 "scalar neon" -R '^(Simd|Dof)\.'
