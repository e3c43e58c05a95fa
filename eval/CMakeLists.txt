# eval: the evaluation behind dof eval. Every preset of every registered method on the project
# scenes, timed and scored against the thin-lens ground truth (metrics.cpp), with the charts,
# the gallery, the report and one field table for the CSV and the JSON. It gets the ground
# truth and writes images through the caller (eval/run.h's Services), so it needs nothing of
# cli/. Built with or without the benchmarks, since the tests and dof eval use it.
add_library(eval STATIC
  src/metrics.cpp
  src/chart.cpp
  src/scenes.cpp
  src/shots.cpp
  src/presets.cpp
  src/fields.cpp
  src/gallery.cpp
  src/report.cpp
  src/run.cpp
)
target_include_directories(eval PUBLIC include PRIVATE src)
target_link_libraries(eval PUBLIC postfx engine base PRIVATE OpenImageIO::OpenImageIO)
