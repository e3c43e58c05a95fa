# eval: image metrics against the ground truth (the evaluation tool's scoring), and its charts.
# Built with or without the benchmarks, since the tests and dof eval use them.
add_library(eval_metrics STATIC metrics.cpp chart.cpp)
target_include_directories(eval_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(eval_metrics PUBLIC postfx PRIVATE OpenImageIO::OpenImageIO)
