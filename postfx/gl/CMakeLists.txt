# postfx_gl: the post-FX passes as GL 4.5 compute shaders, each built from the same
# postfx/shaders/<pass>.glsl as the scalar reference (a thin wrapper per pass in shaders/).
add_library(postfx_gl STATIC src/dof_gl.cpp)
target_include_directories(postfx_gl PUBLIC include PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(postfx_gl PUBLIC postfx PRIVATE glpath glm::glm)
file(GLOB _pass_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/../shaders/*.glsl)
glpath_add_shaders(TARGET postfx_gl VAR_PREFIX kPostfxGlsl_
  SOURCES shaders/coc.comp shaders/downsample.comp shaders/poisson.comp shaders/gaussian.comp
          shaders/circular_x.comp shaders/circular_y.comp shaders/composite.comp
  INCLUDE_DIRS ${CMAKE_CURRENT_SOURCE_DIR}/../shaders
  DEPENDS ${_pass_sources})
