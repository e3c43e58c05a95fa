cmake_minimum_required(VERSION 3.22)
project(bokeh VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
include(GNUInstallDirs)  # install paths: cmake/package.cmake and the libraries' include dirs
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BOKEH_WERROR "Treat warnings as errors (CI)" OFF)
option(BOKEH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BOKEH_TSAN "Build with ThreadSanitizer" OFF)
option(BOKEH_BUILD_TESTS "Build the tests" ON)
option(BOKEH_BUILD_BENCH "Build the benchmarks" ON)
option(BOKEH_GL "Build the optional GL path (GLSL passes on EGL or a GLFW window)" ON)
# postfx and postfx_tests alone: needs only glm, Highway and GoogleTest, so it cross-builds for
# another architecture from Debian's multiarch packages (cmake/toolchain-aarch64.cmake).
option(BOKEH_POSTFX_ONLY "Build only postfx and its tests (no OpenImageIO, GL, renderer, game)" OFF)

add_compile_options(-Wall -Wextra -Wpedantic)
# Floating point exactly as written: GCC otherwise fuses a * b + c into FMAs where it likes
# (in C++ even in ISO mode), differently at -O0 and -O2, so a Debug or sanitizer build would
# give other bits than Release. Fused multiply-adds stay wherever the code asks for them
# (Highway's MulAdd).
add_compile_options(-ffp-contract=off)
if(BOKEH_WERROR)
  add_compile_options(-Werror)
endif()
if(BOKEH_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(BOKEH_TSAN)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Everything comes from Debian packages; nothing is downloaded or vendored.
find_package(glm CONFIG REQUIRED)
find_package(hwy CONFIG REQUIRED)
find_package(Threads REQUIRED)

if(BOKEH_POSTFX_ONLY)
  add_subdirectory(base)
  add_subdirectory(postfx)
  if(BOKEH_BUILD_TESTS)
    find_package(GTest CONFIG REQUIRED)
    enable_testing()
    add_subdirectory(tests)  # stops after postfx_tests
  endif()
  return()
endif()

# OpenImageIO is found by hand rather than through its CMake package: Debian 12's
# OpenImageIOConfig.cmake fails unless the command-line tools (openimageio-tools, which pulls
# in Qt) are installed, and it lists /usr/include/opencv4 as an include directory although
# the library does not need OpenCV. The headers and the two libraries are all we use.
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_library(OpenImageIO::OpenImageIO INTERFACE IMPORTED)
target_include_directories(OpenImageIO::OpenImageIO INTERFACE "${OIIO_INCLUDE_DIR}")
target_link_libraries(OpenImageIO::OpenImageIO INTERFACE "${OIIO_LIBRARY}" "${OIIO_UTIL_LIBRARY}")

# Sets BOKEH_HAVE_GL, which every folder below reads.
include(glpath/cmake/find_gl.cmake)
# postfx_gl and engine_gl use internals of postfx and engine, which shared libraries do not export.
if(BUILD_SHARED_LIBS AND BOKEH_HAVE_GL)
  message(WARNING "GL path not built with BUILD_SHARED_LIBS: it uses postfx's and engine's "
                  "internals, which the shared libraries do not export")
  set(BOKEH_HAVE_GL OFF)
endif()

add_subdirectory(base)
add_subdirectory(postfx)
add_subdirectory(engine)
add_subdirectory(assets)
add_subdirectory(eval)
add_subdirectory(cli)
# The optional GL path: glpath (EGL headless or GLFW context, programs, GPU timers), postfx_gl
# (the post-FX passes as compute shaders from the shared GLSL), engine_gl (the renderer's
# G-buffer and light pass); cli, game, tests and bench add their GL parts when it is found.
if(BOKEH_HAVE_GL)
  add_subdirectory(glpath)
  add_subdirectory(postfx/gl)
  add_subdirectory(engine/gl)
endif()
add_subdirectory(game)

if(BOKEH_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BOKEH_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()

include(cmake/package.cmake)  # cmake --install: headers, libraries, CMake package, pkg-config
