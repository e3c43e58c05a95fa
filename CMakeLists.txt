cmake_minimum_required(VERSION 3.22)
project(bokeh VERSION 0.1 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(BOKEH_WERROR "Treat warnings as errors (CI)" OFF)
option(BOKEH_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(BOKEH_TSAN "Build with ThreadSanitizer" OFF)
option(BOKEH_BUILD_TESTS "Build the tests" ON)
option(BOKEH_BUILD_BENCH "Build the benchmarks" ON)
option(BOKEH_GL "Build the optional GL path (GLSL passes on EGL or a GLFW window)" ON)

add_compile_options(-Wall -Wextra -Wpedantic)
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

add_subdirectory(postfx)
add_subdirectory(engine)
add_subdirectory(assets)
add_subdirectory(eval)
add_subdirectory(cli)
# GL path begin (issue 5)
# The optional GL path: glpath (EGL headless or GLFW context, programs, GPU timers), postfx_gl
# (the post-FX passes as compute shaders from the shared GLSL), engine_gl (the renderer's
# G-buffer and light pass), and the dof subcommands that use them. Off, or without the
# packages, the CPU path builds and runs exactly as before.
set(BOKEH_HAVE_GL OFF)
if(BOKEH_GL)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(EPOXY IMPORTED_TARGET epoxy)
  endif()
  find_package(glfw3 CONFIG QUIET)
  find_program(GLSLANG_VALIDATOR glslangValidator)
  if(EPOXY_FOUND AND glfw3_FOUND AND GLSLANG_VALIDATOR)
    set(BOKEH_HAVE_GL ON)
    add_subdirectory(glpath)
    add_subdirectory(postfx/gl)
    add_subdirectory(engine/gl)
  else()
    message(WARNING "GL path not built: needs libepoxy-dev, libglfw3-dev and glslang-tools "
                    "(scripts/deps.sh); the CPU path is unaffected")
  endif()
endif()
target_sources(dof PRIVATE cli/gl_commands.cpp)
if(BOKEH_HAVE_GL)
  target_link_libraries(dof PRIVATE postfx_gl engine_gl glpath)
  target_compile_definitions(dof PRIVATE BOKEH_HAVE_GL=1)
  if(BOKEH_BUILD_BENCH)
    # CPU SIMD against GL, pass by pass, on the same frame in one run (README, "The GL path").
    add_executable(gl_bench bench/gl_bench.cpp)
    target_link_libraries(gl_bench PRIVATE postfx_gl engine_gl glpath postfx engine)
    target_compile_definitions(gl_bench PRIVATE "BOKEH_SCENE_DIR=\"${CMAKE_BINARY_DIR}/assets\"")
    add_dependencies(gl_bench scenes)
  endif()
endif()
# GL path end
# game sample begin (issue 6)
add_subdirectory(game)
# game sample end

if(BOKEH_BUILD_TESTS)
  find_package(GTest CONFIG REQUIRED)
  enable_testing()
  add_subdirectory(tests)
endif()
if(BOKEH_BUILD_BENCH)
  find_package(benchmark CONFIG REQUIRED)
  add_subdirectory(bench)
endif()
