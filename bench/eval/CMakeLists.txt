# eval: image metrics against the ground truth (the evaluation tool's scoring). Built with
# or without the benchmarks, since the tests use it.
add_library(eval_metrics STATIC metrics.cpp)
target_include_directories(eval_metrics PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(eval_metrics PUBLIC postfx)
