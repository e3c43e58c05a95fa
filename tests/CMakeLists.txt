# Correctness tests (GoogleTest, run by ctest). No test asserts on elapsed time.
include(GoogleTest)

add_executable(postfx_tests test_postfx.cpp test_kernels.cpp test_simd.cpp test_nonfinite.cpp
                            test_layered.cpp test_aperture.cpp)
target_link_libraries(postfx_tests PRIVATE postfx GTest::gtest_main)
gtest_discover_tests(postfx_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
if(BOKEH_POSTFX_ONLY)  # the cross-build: nothing else of ours is built
  return()
endif()

# The dof command: runs the built executable on small generated inputs (ctest -R cli).
add_executable(test_cli test_cli.cpp test_cli_render.cpp test_cli_faults.cpp test_cli_exr.cpp
                        cli_test_helpers.cpp)
target_link_libraries(test_cli PRIVATE postfx GTest::gtest_main OpenImageIO::OpenImageIO)
target_compile_definitions(test_cli PRIVATE "DOF_EXE=\"$<TARGET_FILE:dof>\""
                                           "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\"")
add_dependencies(test_cli dof scenes)
gtest_discover_tests(test_cli TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

# engine: glTF loading and the software renderer.
add_executable(engine_tests test_gltf.cpp test_raster.cpp test_culling.cpp test_thin_lens.cpp)
target_link_libraries(engine_tests PRIVATE engine hwy::hwy GTest::gtest_main)
# The texel format's test reads engine/src/texture.h, a private header.
target_include_directories(engine_tests PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
gtest_discover_tests(engine_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The evaluation metrics, on known cases and against the ground truth.
add_executable(eval_tests test_eval.cpp)
target_link_libraries(eval_tests PRIVATE eval engine postfx GTest::gtest_main)
gtest_discover_tests(eval_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The evaluation's shots: the two from the game's scripts against the game's own simulation.
add_executable(shots_tests test_shots.cpp)
target_link_libraries(shots_tests PRIVATE eval game_core GTest::gtest_main)
target_compile_definitions(shots_tests PRIVATE "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\""
                                              "BOKEH_GAME_ASSETS=\"${CMAKE_SOURCE_DIR}/assets/game\"")
add_dependencies(shots_tests scenes)
gtest_discover_tests(shots_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The game sample: everything but the window, on simulated time.
add_executable(game_tests test_game.cpp test_game_abuse.cpp)
target_link_libraries(game_tests PRIVATE game_core hwy::hwy GTest::gtest_main)
target_compile_definitions(game_tests PRIVATE "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\""
                                             "BOKEH_GAME_ASSETS=\"${CMAKE_SOURCE_DIR}/assets/game\"")
add_dependencies(game_tests scenes)
gtest_discover_tests(game_tests TEST_PREFIX "game." DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
# The windowed sample under xvfb-run (skipped when xvfb-run is missing). Not under TSan, whose
# reports would be about Mesa's own threads; under ASan see test_game_window.cpp.
if(BOKEH_GAME_WINDOW AND NOT BOKEH_TSAN)
  add_executable(game_window_tests test_game_window.cpp)
  target_link_libraries(game_window_tests PRIVATE OpenImageIO::OpenImageIO GTest::gtest_main)
  target_compile_definitions(game_window_tests PRIVATE "DOFGAME_EXE=\"$<TARGET_FILE:dofgame>\""
                             "BOKEH_GAME_ASSETS=\"${CMAKE_SOURCE_DIR}/assets/game\""
                             "GAME_SANITIZED=$<BOOL:${BOKEH_SANITIZE}>"
                             "DOFGAME_HAS_GL=$<BOOL:${BOKEH_HAVE_GL}>")
  add_dependencies(game_window_tests dofgame scenes)
  # RESOURCE_LOCK: two xvfb-run -a started at once can pick the same display.
  gtest_discover_tests(game_window_tests TEST_PREFIX "game." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 RESOURCE_LOCK xvfb_run)
  # The window under abuse (resize storm, focus, unmapping) on its own Xvfb, as an X client.
  find_package(X11)
  if(X11_FOUND)
    add_executable(game_window_abuse_tests test_game_window_abuse.cpp)
    target_link_libraries(game_window_abuse_tests PRIVATE X11::X11 OpenImageIO::OpenImageIO
                                                          GTest::gtest_main)
    target_compile_definitions(game_window_abuse_tests PRIVATE
                               "DOFGAME_EXE=\"$<TARGET_FILE:dofgame>\""
                               "GAME_SANITIZED=$<BOOL:${BOKEH_SANITIZE}>")
    add_dependencies(game_window_abuse_tests dofgame scenes)
    # Under xvfb-run, as the other windowed tests (see the test's comment on why not its own).
    find_program(XVFB_RUN xvfb-run)
    if(XVFB_RUN)
      add_test(NAME game.GameWindowAbuse.ResizeStormFocusChangesAndUnmapping
               COMMAND ${XVFB_RUN} -a -s "-screen 0 1024x768x24 -nolisten tcp"
                       $<TARGET_FILE:game_window_abuse_tests>)
      set_tests_properties(game.GameWindowAbuse.ResizeStormFocusChangesAndUnmapping PROPERTIES
                           TIMEOUT 300 RESOURCE_LOCK xvfb_run)
    endif()
  endif()
endif()

# GL path tests. The light pass's shared-source reference needs no GL, but it calls engine's
# internals, which a shared engine does not export.
if(NOT BUILD_SHARED_LIBS)
  add_executable(light_reference_tests test_gl_light_reference.cpp)
  target_include_directories(light_reference_tests PRIVATE ${CMAKE_SOURCE_DIR}/engine/src)
  target_link_libraries(light_reference_tests PRIVATE engine GTest::gtest_main)
  gtest_discover_tests(light_reference_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endif()
# The GL path against the CPU paths on headless EGL (llvmpipe in CI).
if(BOKEH_HAVE_GL)
  add_executable(gl_tests test_gl_postfx.cpp test_gl_renderer.cpp test_gl_nonfinite.cpp)
  target_link_libraries(gl_tests PRIVATE postfx_gl engine_gl glpath engine postfx GTest::gtest_main)
  target_compile_definitions(gl_tests PRIVATE "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\"")
  add_dependencies(gl_tests scenes)
  # Mesa's own leaks are suppressed by library name in the ASan build (scripts/lsan_mesa.supp).
  set(_gl_lsan "LSAN_OPTIONS=suppressions=${CMAKE_SOURCE_DIR}/scripts/lsan_mesa.supp")
  gtest_discover_tests(gl_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900 ENVIRONMENT "${_gl_lsan}")
  # The game's frame path on dofgame's GL stage; also under TSan (scripts/test.sh).
  add_executable(game_gl_tests test_game_gl.cpp ${CMAKE_SOURCE_DIR}/game/app/gl_stage.cpp)
  target_include_directories(game_gl_tests PRIVATE ${CMAKE_SOURCE_DIR}/game/app)
  target_link_libraries(game_gl_tests PRIVATE game_core postfx_gl engine_gl glpath
                                              GTest::gtest_main)
  target_compile_definitions(game_gl_tests PRIVATE "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\"")
  add_dependencies(game_gl_tests scenes)
  gtest_discover_tests(game_gl_tests TEST_PREFIX "game." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 600 ENVIRONMENT "${_gl_lsan}")
  # dof gl-info, apply --path gl and render --path gl, run as the built command.
  add_executable(gl_cli_tests test_gl_cli.cpp cli_test_helpers.cpp)
  target_link_libraries(gl_cli_tests PRIVATE glpath GTest::gtest_main OpenImageIO::OpenImageIO)
  target_compile_definitions(gl_cli_tests PRIVATE "DOF_EXE=\"$<TARGET_FILE:dof>\""
                                                 "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\"")
  add_dependencies(gl_cli_tests dof scenes)
  gtest_discover_tests(gl_cli_tests TEST_PREFIX "cli." DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 ENVIRONMENT "${_gl_lsan}")
  # The GLFW window context, on a virtual X server where xvfb-run is installed (CI has it).
  find_program(XVFB_RUN xvfb-run)
  if(XVFB_RUN)
    add_test(NAME cli.GlCli.WindowContextUnderXvfb
             COMMAND ${XVFB_RUN} -a $<TARGET_FILE:dof> gl-info --window)
    set_tests_properties(cli.GlCli.WindowContextUnderXvfb PROPERTIES
                         PASS_REGULAR_EXPRESSION "platform +GLFW.*GL_VERSION +4\\.[5-9]" TIMEOUT 120
                         ENVIRONMENT "${_gl_lsan}" RESOURCE_LOCK xvfb_run)
  endif()
endif()

# Bit-exact output of every method, preset, target and thread count against stored hashes.
add_executable(golden_tests test_golden.cpp)
target_link_libraries(golden_tests PRIVATE engine postfx GTest::gtest_main)
target_compile_definitions(golden_tests PRIVATE "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\""
                           "BOKEH_GOLDEN_FILE=\"${CMAKE_CURRENT_SOURCE_DIR}/data/golden_dof_hashes.txt\"")
add_dependencies(golden_tests scenes)
gtest_discover_tests(golden_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The chain-floor model behind postfx_bench's floor_ratio (bench/chain_floor.cpp), by hand count.
add_executable(chain_floor_tests test_chain_floor.cpp ${CMAKE_SOURCE_DIR}/bench/chain_floor.cpp)
target_include_directories(chain_floor_tests PRIVATE ${CMAKE_SOURCE_DIR}/bench)
target_link_libraries(chain_floor_tests PRIVATE postfx GTest::gtest_main)
gtest_discover_tests(chain_floor_tests DISCOVERY_TIMEOUT 60)
