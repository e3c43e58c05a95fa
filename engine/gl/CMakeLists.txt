# engine_gl: the renderer's GL path: a rasterised G-buffer and the light pass as a compute
# shader from the same engine/shaders/light_*.glsl as the software renderer's reference.
add_library(engine_gl STATIC src/renderer_gl.cpp)
target_include_directories(engine_gl PUBLIC include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(engine_gl PUBLIC engine PRIVATE glpath glm::glm)
file(GLOB _light_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../shaders/*.glsl)
glpath_add_shaders(TARGET engine_gl VAR_PREFIX kEngineGlsl_
  SOURCES shaders/gbuffer.vert shaders/gbuffer.frag shaders/light.comp
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/../shaders
  DEPENDS ${_light_sources})
