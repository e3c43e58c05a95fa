# Correctness tests (GoogleTest, run by ctest). No test asserts on elapsed time.
include(GoogleTest)

add_executable(postfx_tests test_postfx.cpp test_kernels.cpp test_simd.cpp)
target_link_libraries(postfx_tests PRIVATE postfx GTest::gtest_main)
gtest_discover_tests(postfx_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

if(EXISTS ${CMAKE_SOURCE_DIR}/cli/tests.cmake)
  include(${CMAKE_SOURCE_DIR}/cli/tests.cmake)
endif()
