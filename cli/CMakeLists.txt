# dof: the command-line tool, git-style subcommands (see cli/main.cpp's table).
add_executable(dof
  main.cpp
  args.cpp
  aperture_flags.cpp
  image_io.cpp
  layers.cpp
  apply.cpp
  kernel.cpp
  convert.cpp
  example.cpp
  render.cpp
  scene_view.cpp
  truth.cpp
  truth_cache.cpp
  eval.cpp
)
target_link_libraries(dof PRIVATE postfx engine eval example_scene OpenImageIO::OpenImageIO)
target_compile_definitions(dof PRIVATE "BOKEH_SCENE_DIR=\"${CMAKE_BINARY_DIR}/assets\"")
# The GL subcommands (gl-info, --path gl): without the GL path they report that it is not built.
target_sources(dof PRIVATE gl_commands.cpp)
if(BOKEH_HAVE_GL)
  target_link_libraries(dof PRIVATE postfx_gl engine_gl glpath)
  target_compile_definitions(dof PRIVATE BOKEH_HAVE_GL=1)
endif()
