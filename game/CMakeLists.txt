# game: the sample. game_core is everything testable without a window (clock, input mapping,
# movement and collision, aim down sights and focus, scripts, the CPU frame path with the iron
# sights, the headless runner); dofgame adds the GLFW window (keyboard, mouse, gamepad), the
# Dear ImGui UI and the hip crosshair.
add_library(game_core STATIC
  src/clock.cpp
  src/input.cpp
  src/collision.cpp
  src/player.cpp
  src/focus.cpp
  src/script.cpp
  src/simulation.cpp
  src/frame_path.cpp
  src/display_encode.cpp
  src/sights.cpp
  src/headless.cpp
  src/window_input.cpp
)
target_include_directories(game_core PUBLIC include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(game_core PUBLIC engine postfx glm::glm PRIVATE OpenImageIO::OpenImageIO hwy::hwy)

# dofgame. The window needs GLFW, Dear ImGui and epoxy (Debian packages); Debian ships ImGui's
# GLFW and OpenGL 3 backends only as source, so they are compiled from the package's path.
find_package(PkgConfig)
find_package(glfw3 CONFIG QUIET)
if(PkgConfig_FOUND)
  pkg_check_modules(GAME_IMGUI IMPORTED_TARGET imgui)
  pkg_check_modules(GAME_EPOXY IMPORTED_TARGET epoxy)
endif()
set(IMGUI_BACKEND_SRC /usr/share/doc/libimgui-dev/examples/backends CACHE PATH
    "Dear ImGui backend sources (Debian: libimgui-dev)")
find_path(IMGUI_BACKEND_INCLUDE imgui_impl_glfw.h PATHS /usr/include/imgui/backends)
if(glfw3_FOUND AND GAME_IMGUI_FOUND AND GAME_EPOXY_FOUND AND IMGUI_BACKEND_INCLUDE
   AND EXISTS ${IMGUI_BACKEND_SRC}/imgui_impl_glfw.cpp)
  add_library(imgui_backends STATIC ${IMGUI_BACKEND_SRC}/imgui_impl_glfw.cpp
                                    ${IMGUI_BACKEND_SRC}/imgui_impl_opengl3.cpp)
  # Their own GL loader header is not packaged; epoxy declares the GL functions instead.
  target_compile_definitions(imgui_backends PRIVATE IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
  target_compile_options(imgui_backends PRIVATE -w -include epoxy/gl.h)
  target_include_directories(imgui_backends PUBLIC ${IMGUI_BACKEND_INCLUDE})
  target_link_libraries(imgui_backends PUBLIC PkgConfig::GAME_IMGUI PkgConfig::GAME_EPOXY glfw)
  add_executable(dofgame app/main.cpp app/window.cpp)
  target_link_libraries(dofgame PRIVATE game_core imgui_backends)
  set(BOKEH_GAME_WINDOW ON PARENT_SCOPE)
else()
  message(WARNING "dofgame without a window (needs libglfw3-dev, libimgui-dev, libepoxy-dev): "
                  "it runs headless only")
  add_executable(dofgame app/main.cpp app/no_window.cpp)
  target_link_libraries(dofgame PRIVATE game_core)
  set(BOKEH_GAME_WINDOW OFF PARENT_SCOPE)
endif()
# The frame path switch offers the GL path when it is built (issue 5's engine_gl, postfx_gl).
if(BOKEH_HAVE_GL)
  target_sources(dofgame PRIVATE app/gl_stage.cpp)
  target_link_libraries(dofgame PRIVATE postfx_gl engine_gl glpath)
else()
  target_sources(dofgame PRIVATE app/no_gl_stage.cpp)
endif()
target_compile_definitions(dofgame PRIVATE "BOKEH_SCENE_DIR=\"${BOKEH_SCENE_DIR}\""
                                           "BOKEH_GAME_ASSETS=\"${CMAKE_SOURCE_DIR}/assets/game\"")
add_dependencies(dofgame scenes)
