# postfx_bench: Google Benchmark (Debian's libbenchmark-dev) over the postfx passes and chain.
add_executable(postfx_bench postfx_bench.cpp peak_fma.cpp chain_floor.cpp)
# peak_fma.cpp re-includes itself through hwy/foreach_target.h, which needs this folder.
target_include_directories(postfx_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(postfx_bench PRIVATE postfx hwy::hwy benchmark::benchmark Threads::Threads)
# The same Highway targets as postfx's SIMD passes, so peak/fma/<target> matches pass/.../<target>.
target_compile_definitions(postfx_bench PRIVATE
  "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)"
  BOKEH_BUILD_TYPE="${CMAKE_BUILD_TYPE}")

# sanitize_bench: the cost of sanitising non-finite colour against the downsample and the chain
# (README, "Reliability"). It uses postfx's own SanitizeColor (src/simd/common-inl.h).
add_executable(sanitize_bench sanitize_bench.cpp)
target_include_directories(sanitize_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}
                                                  ${CMAKE_SOURCE_DIR}/postfx/src)
target_link_libraries(sanitize_bench PRIVATE postfx hwy::hwy benchmark::benchmark)
target_compile_definitions(sanitize_bench PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)")

# engine_bench: the software renderer's frame stages on the project scenes.
add_executable(engine_bench engine_bench.cpp)
target_link_libraries(engine_bench PRIVATE engine benchmark::benchmark)
target_compile_definitions(engine_bench PRIVATE "BOKEH_SCENE_DIR=\"${CMAKE_BINARY_DIR}/assets\"")

# gl_bench: CPU SIMD against GL, pass by pass, on the same frame in one run (README, "The GL
# path").
if(BOKEH_HAVE_GL)
  add_executable(gl_bench gl_bench.cpp)
  target_link_libraries(gl_bench PRIVATE postfx_gl engine_gl glpath postfx engine)
  target_compile_definitions(gl_bench PRIVATE "BOKEH_SCENE_DIR=\"${CMAKE_BINARY_DIR}/assets\"")
  add_dependencies(gl_bench scenes)
endif()

# game_bench: the game's display tone map per SIMD target (README, "The game sample").
add_executable(game_bench game_bench.cpp)
target_link_libraries(game_bench PRIVATE game_core hwy::hwy benchmark::benchmark)
