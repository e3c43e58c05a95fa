# The project-made example frame, ray-cast analytically; `dof example` writes it to disk.
# Nothing generated is committed.
add_library(example_scene STATIC example_scene.cpp)
target_include_directories(example_scene PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(example_scene PUBLIC postfx PRIVATE glm::glm Threads::Threads)
