# Whether the optional GL path can be built: BOKEH_HAVE_GL is ON when BOKEH_GL is and libepoxy,
# GLFW and glslangValidator are all found. Included by the root CMakeLists.txt before any
# folder, so each folder (glpath, postfx/gl, engine/gl, cli, game, tests, bench) adds its GL
# parts on the same answer. Off, or without the packages, the CPU path builds and runs exactly
# as before.
set(BOKEH_HAVE_GL OFF)
if(BOKEH_GL)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(EPOXY IMPORTED_TARGET epoxy)
  endif()
  find_package(glfw3 CONFIG QUIET)
  find_program(GLSLANG_VALIDATOR glslangValidator)
  if(EPOXY_FOUND AND glfw3_FOUND AND GLSLANG_VALIDATOR)
    set(BOKEH_HAVE_GL ON)
  else()
    message(WARNING "GL path not built: needs libepoxy-dev, libglfw3-dev and glslang-tools "
                    "(scripts/deps.sh); the CPU path is unaffected")
  endif()
endif()
