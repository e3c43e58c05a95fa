# postfx: depth of field on any colour + depth pair. Depends on nothing else of ours.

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

add_library(postfx
  src/image.cpp
  src/kernels.cpp
  src/thread_pool.cpp
  src/passes_reference.cpp
  src/passes_simd.cpp
  src/dof.cpp
)
target_include_directories(postfx
  PUBLIC include
  PRIVATE src ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(postfx PUBLIC glm::glm PRIVATE hwy::hwy Threads::Threads)
# Compile the SIMD passes for Highway's portable fallback, SSE4, AVX2 and AVX-512 only.
target_compile_definitions(postfx PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)")
