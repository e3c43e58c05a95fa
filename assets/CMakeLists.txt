# The project-made example frame, ray-cast analytically; `dof example` writes it to disk.
# Nothing generated is committed.
add_library(example_scene STATIC example_scene.cpp)
target_include_directories(example_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(example_scene PUBLIC postfx PRIVATE glm::glm Threads::Threads)

# The scene generator: writes the project's glTF 2.0 scenes (.glb) at build time, so nothing
# generated is committed. `make_scenes --help` lists them; `make_scenes --verify FILE...`
# reloads and checks any .glb.
find_package(TinyGLTF CONFIG REQUIRED)
add_executable(make_scenes
  scenes/make_scenes.cpp
  scenes/scenes.cpp
  scenes/scene_teapots.cpp
  scenes/scene_atrium.cpp
  scenes/scene_bokeh.cpp
  scenes/scene_fence.cpp
  scenes/props.cpp
  scenes/teapot.cpp
  scenes/mesh.cpp
  scenes/textures.cpp
  scenes/gltf_builder.cpp
  scenes/verify.cpp
)
target_link_libraries(make_scenes PRIVATE TinyGLTF::TinyGLTF glm::glm)

# Where the scenes land; tests and tools find them through this variable.
set(BOKEH_SCENE_DIR "${CMAKE_BINARY_DIR}/assets" CACHE INTERNAL "Directory of the generated .glb scenes")
set(BOKEH_SCENES teapots atrium bokeh fence)
set(BOKEH_SCENE_FILES "")
foreach(scene IN LISTS BOKEH_SCENES)
  list(APPEND BOKEH_SCENE_FILES "${BOKEH_SCENE_DIR}/${scene}.glb")
endforeach()
set(BOKEH_SCENE_FILES "${BOKEH_SCENE_FILES}" CACHE INTERNAL "The generated .glb scenes")
add_custom_command(
  OUTPUT ${BOKEH_SCENE_FILES}
  COMMAND make_scenes --out "${BOKEH_SCENE_DIR}" ${BOKEH_SCENES}
  DEPENDS make_scenes
  COMMENT "Generating glTF scenes in ${BOKEH_SCENE_DIR}"
  VERBATIM)
add_custom_target(scenes ALL DEPENDS ${BOKEH_SCENE_FILES})
