# base: what engine and postfx share, so a rendered frame reaches postfx as views without a
# copy: the planar float image types, the sRGB transfer, timing, and the thin lens (lens.h) that
# postfx, the ground truth and the evaluation share. Depends on nothing of ours.
add_library(base STATIC src/image.cpp)
target_include_directories(base PUBLIC include)
