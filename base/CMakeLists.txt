# base: what engine and postfx share, so a rendered frame reaches postfx as views without a
# copy: the planar float image types, the sRGB transfer, timing, and the thin lens (lens.h) that
# postfx, the ground truth and the evaluation share. Depends on nothing of ours.
# Static by default, shared with -DBUILD_SHARED_LIBS=ON (as postfx and engine): installed with them
# (cmake/package.cmake).
add_library(base src/image.cpp)
target_include_directories(base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                       $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bokeh>)
