# glpath: the GL context (headless EGL or a GLFW window), shader programs and GPU timers the
# GL path's libraries share. Built only with BOKEH_GL and the GL packages present.
add_library(glpath STATIC src/context.cpp src/gl.cpp)
target_include_directories(glpath PUBLIC include)
target_link_libraries(glpath PUBLIC PkgConfig::EPOXY PRIVATE glfw ${CMAKE_DL_LIBS})

# glpath_add_shaders(TARGET t VAR_PREFIX p SOURCES a.comp ... INCLUDE_DIRS d ...): each source
# is flattened (its #includes inlined), validated with glslangValidator at build time, and
# embedded as the constant <p><name>_<stage> in the header <name>.<stage>.h (coc.comp.h) of
# t's generated folder, so
# nothing is read from the source tree at run time.
set(GLPATH_EMBED_SCRIPT ${CMAKE_CURRENT_SOURCE_DIR}/cmake/embed_glsl.cmake CACHE INTERNAL "")
function(glpath_add_shaders)
  cmake_parse_arguments(A "" "TARGET;VAR_PREFIX" "SOURCES;INCLUDE_DIRS;DEPENDS" ${ARGN})
  set(gen ${CMAKE_CURRENT_BINARY_DIR}/generated_glsl)
  set(outputs "")
  foreach(src IN LISTS A_SOURCES)
    get_filename_component(abs ${src} ABSOLUTE)
    get_filename_component(name ${src} NAME_WE)
    get_filename_component(ext ${src} EXT)
    string(SUBSTRING ${ext} 1 -1 stage)
    string(MAKE_C_IDENTIFIER ${name}_${stage} ident)
    set(flat ${gen}/${name}${ext})
    set(header ${gen}/${name}${ext}.h)
    set(stamp ${gen}/${name}${ext}.validated)
    add_custom_command(
      OUTPUT ${header} ${flat} ${stamp}
      COMMAND ${CMAKE_COMMAND} -DIN=${abs} "-DINCLUDE_DIRS=${A_INCLUDE_DIRS}"
              -DOUT_GLSL=${flat} -DOUT_HEADER=${header} -DVAR=${A_VAR_PREFIX}${ident}
              -P ${GLPATH_EMBED_SCRIPT}
      COMMAND ${GLSLANG_VALIDATOR} -S ${stage} ${flat}
      COMMAND ${CMAKE_COMMAND} -E touch ${stamp}
      DEPENDS ${abs} ${A_DEPENDS} ${GLPATH_EMBED_SCRIPT}
      COMMENT "GLSL ${src}: flatten, validate (glslangValidator), embed"
      VERBATIM)
    list(APPEND outputs ${header} ${stamp})
  endforeach()
  target_sources(${A_TARGET} PRIVATE ${outputs})
  target_include_directories(${A_TARGET} PRIVATE ${gen})
endfunction()
