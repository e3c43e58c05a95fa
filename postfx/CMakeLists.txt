# postfx: depth of field on any colour + depth pair. Depends on nothing else of ours but base.

# The kernel coefficients live once, in data/circular_kernels.csv; compile them in.
file(STRINGS ${CMAKE_CURRENT_SOURCE_DIR}/data/circular_kernels.csv _csv_lines)
set(_rows "")
foreach(_line IN LISTS _csv_lines)
  if(_line MATCHES "^[0-9]")
    string(REPLACE "," "f, " _row "${_line}")
    string(REGEX REPLACE "^([0-9]+)f, ([0-9]+)f, " "\\1, \\2, " _row "${_row}")
    string(APPEND _rows "    {${_row}f},\n")
  endif()
endforeach()
file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/circular_kernels_data.inc
     CONTENT "// Generated from postfx/data/circular_kernels.csv; do not edit.\n${_rows}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS data/circular_kernels.csv)

# Each method is a folder under methods/: its GLSL, its compute-shader wrappers, its C++ module
# (registry entry, tables, reference rows, CPU chain) and its SIMD rows; src/registry.cpp lists
# them. The GL wrappers and *_gl.cpp files are built by gl/.
file(GLOB _method_sources CONFIGURE_DEPENDS methods/*/*.cpp)
list(FILTER _method_sources EXCLUDE REGEX "_gl\\.cpp$")
add_library(postfx
  src/kernels.cpp
  src/thread_pool.cpp
  src/passes_reference.cpp
  src/shared_passes_simd.cpp
  src/registry.cpp
  src/dof.cpp
  ${_method_sources}
)
target_include_directories(postfx
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bokeh>
  PRIVATE src ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(postfx PUBLIC base glm::glm PRIVATE hwy::hwy Threads::Threads)
# Compile the SIMD passes for Highway's portable fallback, SSE4, AVX2 and AVX-512 on x86, and for
# NEON, SVE, SVE2 and Highway's 256- and 128-bit SVE versions on aarch64 (src/simd/targets.h).
target_compile_definitions(postfx PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)")

# One source per shader: shaders/common.glsl is compiled above as C++ (src/glsl.h) and here
# validated as GLSL 4.50, so the GL path can include the very same file.
find_program(GLSLANG_VALIDATOR glslangValidator)
if(GLSLANG_VALIDATOR)
  set(_stamp ${CMAKE_CURRENT_BINARY_DIR}/generated/common_glsl.validated)
  add_custom_command(
    OUTPUT ${_stamp}
    COMMAND ${GLSLANG_VALIDATOR} -G -S frag -o ${CMAKE_CURRENT_BINARY_DIR}/generated/common_check.spv
            ${CMAKE_CURRENT_SOURCE_DIR}/shaders/common_check.frag
    COMMAND ${CMAKE_COMMAND} -E touch ${_stamp}
    DEPENDS shaders/common.glsl shaders/common_check.frag
    COMMENT "Validating postfx/shaders/common.glsl as GLSL 4.50")
  add_custom_target(postfx_glsl_check ALL DEPENDS ${_stamp})
else()
  message(WARNING "glslangValidator (Debian: glslang-tools) not found: "
                  "postfx/shaders/common.glsl is not validated as GLSL")
endif()
