#!/usr/bin/env bash
# The Debian 12 packages this project builds and tests with: installs the missing ones when run
# as root, otherwise prints the apt-get line to run. Used by scripts/run.sh and scripts/test.sh.
#
#   bash scripts/deps.sh           install what is missing (root), or explain (not root)
#   bash scripts/deps.sh --check   only report; never installs
#   bash scripts/deps.sh --list    print the package names, one a line
#   bash scripts/deps.sh --arm [--check|--list]   the same for the Arm run's packages instead
#                                  (scripts/test_arm.sh): the aarch64 cross compiler, qemu-user
#                                  and arm64 multiarch libraries; installing them as root first
#                                  adds the arm64 architecture to dpkg
#
# Exit status: 0 when everything is present (or was just installed), 1 when something is
# missing and was not installed, 2 on a bad argument.
set -euo pipefail

packages=(
  cmake make g++               # toolchain (CMake >= 3.22, C++20)
  pkg-config                   # the GL and game packages' flags; the package's bokeh-postfx.pc
  libglm-dev libhwy-dev        # postfx: vector maths, Highway SIMD
  libopenimageio-dev           # dof: reading and writing EXR, PNG, JPEG, TIFF
  libtinygltf-dev              # engine: glTF 2.0 scenes (load, and write for the generator)
  libstb-dev                   # engine: stb_image's header read, to check image sizes first
  libgtest-dev libbenchmark-dev
  glslang-tools                # glslangValidator: the shared shader source must be valid GLSL
  fonts-dejavu-core            # dof eval: the labels of its PNG charts (OpenImageIO draws text)
  libepoxy-dev libegl-dev libgl-dev   # the GL path: GL loader, EGL (headless) and GL headers
  libgl1-mesa-dri libegl-mesa0        # Mesa llvmpipe: GL with no GPU and no display
  libglfw3-dev libimgui-dev           # the game sample: window and input, in-game UI
  xvfb xauth                          # xvfb-run: the windowed sample's smoke test in CI
  clang-14 libclang-rt-14-dev         # scripts/fuzz.sh: libFuzzer with ASan + UBSan
)

# scripts/test_arm.sh: postfx and its tests cross-built for aarch64 and run under qemu-user.
arm_packages=(
  g++-aarch64-linux-gnu qemu-user      # cross compiler (its own aarch64 libc and libstdc++), emulator
  libglm-dev                           # headers only, shared by every architecture
  libhwy-dev:arm64 libgtest-dev:arm64  # arm64 builds, which bring the arm64 loader (libc6:arm64)
)
arm=0
if [ "${1:-}" = --arm ]; then
  arm=1
  packages=("${arm_packages[@]}")
  shift
fi

mode=install
case "${1:-}" in
  "") ;;
  --check) mode=check ;;
  --list) printf '%s\n' "${packages[@]}"; exit 0 ;;
  -h|--help) awk 'NR > 1 && /^#/ { sub(/^# ?/, ""); print; next } NR > 1 { exit }' "$0"; exit 0 ;;
  *) echo "deps.sh: unknown argument '$1' (use --check, --list or nothing)" >&2; exit 2 ;;
esac

if ! command -v dpkg >/dev/null 2>&1; then
  echo "deps.sh: no dpkg here, so the packages cannot be checked; this project expects" \
       "Debian 12 with: ${packages[*]}" >&2
  exit 0  # not a Debian system: let CMake report whatever is really missing
fi

# A name without :ARCH means the native or the architecture-independent build: once arm64
# builds are installed beside them, dpkg -s refuses such a name as ambiguous.
native=$(dpkg --print-architecture)
installed() {
  local name=${1%%:*} arch=${1#*:}
  [ "$arch" != "$1" ] || arch=$native
  dpkg-query -W -f='${db:Status-Abbrev} ${Architecture}\n' "$name" 2>/dev/null |
    grep -qE "^ii +($arch|all)\$"
}
missing=()
for p in "${packages[@]}"; do
  installed "$p" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

echo "deps.sh: missing Debian packages: ${missing[*]}" >&2
install_cmd="apt-get install -y --no-install-recommends ${missing[*]}"
add_arch=""
if [ "$arm" = 1 ] && ! dpkg --print-foreign-architectures | grep -qx arm64; then
  add_arch="sudo dpkg --add-architecture arm64 && "
fi
if [ "$mode" = check ]; then
  echo "deps.sh: install them with: ${add_arch}sudo apt-get update && sudo $install_cmd" >&2
  exit 1
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "deps.sh: not root, so not installing; run:" >&2
  echo "  ${add_arch}sudo apt-get update && sudo $install_cmd" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
[ -z "$add_arch" ] || dpkg --add-architecture arm64
apt-get update
apt-get install -y --no-install-recommends "${missing[@]}"
