# Coverage-guided fuzzing with libFuzzer (clang) and ASan + UBSan: a project of its own, so the
# fuzz build compiles only the code under test. Built and run by scripts/fuzz.sh:
#   cmake -S fuzz -B build/fuzz -DCMAKE_CXX_COMPILER=clang++-14 && cmake --build build/fuzz
# Targets: fuzz_gltf (the glTF loader, .gltf and .glb with their images), fuzz_image (the
# colour and depth readers behind dof apply), fuzz_script (the game's script parser), fuzz_args
# (the dof command-line flag parser). Seeds: fuzz/seeds.sh.
cmake_minimum_required(VERSION 3.22)
project(bokeh_fuzz LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "the fuzz build needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
endif()

set(ROOT ${CMAKE_CURRENT_SOURCE_DIR}/..)
add_compile_options(-Wall -Wextra -Wpedantic -Werror -fno-omit-frame-pointer
                    -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined)
add_link_options(-fsanitize=address,undefined)

find_package(glm CONFIG REQUIRED)
find_package(TinyGLTF CONFIG REQUIRED)
find_library(BOKEH_STB_LIBRARY stb REQUIRED)
find_path(OIIO_INCLUDE_DIR OpenImageIO/imageio.h REQUIRED)
find_library(OIIO_LIBRARY OpenImageIO REQUIRED)
find_library(OIIO_UTIL_LIBRARY OpenImageIO_Util REQUIRED)
add_subdirectory(${ROOT}/base base)

function(fuzz_target name)
  add_executable(${name} ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
endfunction()

fuzz_target(fuzz_gltf fuzz_gltf.cpp ${ROOT}/engine/src/gltf/file.cpp
            ${ROOT}/engine/src/gltf/accessors.cpp ${ROOT}/engine/src/gltf/materials.cpp
            ${ROOT}/engine/src/gltf/meshes.cpp ${ROOT}/engine/src/gltf/nodes.cpp)
target_include_directories(fuzz_gltf PRIVATE ${ROOT}/engine/include ${ROOT}/engine/src)
target_link_libraries(fuzz_gltf PRIVATE base glm::glm TinyGLTF::TinyGLTF ${BOKEH_STB_LIBRARY})

fuzz_target(fuzz_image fuzz_image.cpp ${ROOT}/cli/image_io.cpp ${ROOT}/cli/layers.cpp
            ${ROOT}/cli/args.cpp)
target_include_directories(fuzz_image PRIVATE ${ROOT}/cli ${ROOT}/postfx/include
                                              ${OIIO_INCLUDE_DIR})
target_link_libraries(fuzz_image PRIVATE base ${OIIO_LIBRARY} ${OIIO_UTIL_LIBRARY})

fuzz_target(fuzz_script fuzz_script.cpp ${ROOT}/game/src/script.cpp ${ROOT}/game/src/input.cpp
            ${ROOT}/game/src/player.cpp ${ROOT}/game/src/collision.cpp)
target_include_directories(fuzz_script PRIVATE ${ROOT}/game/include ${ROOT}/engine/include
                                               ${ROOT}/postfx/include)
target_link_libraries(fuzz_script PRIVATE base glm::glm)

fuzz_target(fuzz_args fuzz_args.cpp ${ROOT}/cli/args.cpp)
target_include_directories(fuzz_args PRIVATE ${ROOT}/cli)
