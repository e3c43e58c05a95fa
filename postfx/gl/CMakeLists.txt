# postfx_gl: the post-FX passes as GL 4.5 compute shaders, each built from the same GLSL as the
# scalar reference: the shared passes' wrappers in shaders/, each method's wrappers and its GL
# chain (<name>_gl.cpp) in postfx/methods/<name>/, listed once in src/gl_methods.cpp.
set(_postfx ${CMAKE_CURRENT_SOURCE_DIR}/..)
file(GLOB _method_gl_sources CONFIGURE_DEPENDS ${_postfx}/methods/*/*_gl.cpp)
file(GLOB _method_comp CONFIGURE_DEPENDS ${_postfx}/methods/*/*.comp)
file(GLOB _glsl_sources CONFIGURE_DEPENDS ${_postfx}/shaders/*.glsl ${_postfx}/methods/*/*.glsl)
add_library(postfx_gl STATIC src/dof_gl.cpp src/gl_methods.cpp ${_method_gl_sources})
target_include_directories(postfx_gl PUBLIC include PRIVATE src ${_postfx}/src ${_postfx})
target_link_libraries(postfx_gl PUBLIC postfx PRIVATE glpath glm::glm)
glpath_add_shaders(TARGET postfx_gl VAR_PREFIX kPostfxGlsl_
  SOURCES shaders/coc.comp shaders/downsample.comp shaders/composite.comp ${_method_comp}
  INCLUDE_DIRS ${_postfx}/shaders
  DEPENDS ${_glsl_sources})
