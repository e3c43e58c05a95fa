# Cross-build for 64-bit Arm (aarch64 Linux) with Debian's cross compiler and multiarch
# packages, the tests running under qemu-user. scripts/test.sh's Arm step uses it with
# -DBOKEH_POSTFX_ONLY=ON; Debian packages it needs (as root):
#   dpkg --add-architecture arm64 && apt-get update
#   apt-get install g++-aarch64-linux-gnu qemu-user libhwy-dev:arm64 libgtest-dev:arm64 libglm-dev
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Multiarch: the arm64 packages' CMake configs and libraries are under /usr/lib/aarch64-linux-gnu
# (the headers and glm's config are shared with the host); searching there, not in the host's
# x86_64-linux-gnu folder, is what CMAKE_LIBRARY_ARCHITECTURE selects.
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)
# ctest and gtest_discover_tests run the aarch64 binaries through this. The arm64 libc and
# loader come from libc6:arm64 (a dependency of the :arm64 packages), at the paths the binary
# asks for, so qemu needs no -L. QEMU_CPU picks the emulated CPU (scripts/test.sh sets it to
# reach the SVE targets); qemu's default CPU has no SVE.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)
