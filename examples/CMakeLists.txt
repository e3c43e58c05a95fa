# Out-of-tree consumers of the installed package: configure against an install prefix,
#   cmake -S examples -B build/examples -DCMAKE_PREFIX_PATH=<prefix>
# (scripts/test.sh builds and runs them against build/install). docs/integration.md explains.
cmake_minimum_required(VERSION 3.22)
project(bokeh_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(bokeh 0.1 CONFIG REQUIRED)

# OpenImageIO by hand, for the reason the root CMakeLists.txt gives (Debian 12's package config
# needs the command-line tools and names OpenCV's headers).
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)

add_executable(postfx_exr postfx_exr.cpp)
target_link_libraries(postfx_exr PRIVATE bokeh::postfx)
add_executable(frame_loop frame_loop.cpp)
target_link_libraries(frame_loop PRIVATE bokeh::engine bokeh::postfx)
foreach(_exe postfx_exr frame_loop)
  target_include_directories(${_exe} PRIVATE ${OIIO_INCLUDE_DIR})
  target_link_libraries(${_exe} PRIVATE ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})
endforeach()
