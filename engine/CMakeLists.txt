# engine: glTF scenes and the tile-based software deferred renderer. Knows nothing of postfx.
find_package(TinyGLTF CONFIG REQUIRED)
# stb_image (Debian's libstb, which tinygltf decodes with): image sizes read from the header.
# As an imported target so the installed package's config can make the same one
# (cmake/bokehConfig.cmake.in) instead of carrying this machine's path.
find_library(BOKEH_STB_LIBRARY stb REQUIRED)
add_library(stb::stb INTERFACE IMPORTED)
target_link_libraries(stb::stb INTERFACE "${BOKEH_STB_LIBRARY}")

# Static by default, shared with -DBUILD_SHARED_LIBS=ON; installed (cmake/package.cmake).
add_library(engine
  src/gltf/file.cpp
  src/gltf/accessors.cpp
  src/gltf/materials.cpp
  src/gltf/meshes.cpp
  src/gltf/nodes.cpp
  src/renderer.cpp
  src/raster_simd.cpp
  src/vertex_simd.cpp
  src/texture.cpp
  src/tile_pool.cpp
  src/thin_lens.cpp
  src/light_reference.cpp
)
target_include_directories(engine
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
         $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/bokeh>
  PRIVATE src)
target_link_libraries(engine PUBLIC base glm::glm
  PRIVATE TinyGLTF::TinyGLTF stb::stb hwy::hwy Threads::Threads)
# The same Highway targets as postfx: portable fallback, SSE4, AVX2, AVX-512.
target_compile_definitions(engine PRIVATE "HWY_DISABLED_TARGETS=(HWY_SSSE3|HWY_AVX3_DL)")
# __builtin_prefetch(p, 1) is PREFETCHW only with -mprfchw; every x86-64 CPU this runs on has
# it (CPUs without it decode it as a NOP hint). The set-up's stores need it (renderer.cpp).
if(CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64|amd64)$" AND
   CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  set_source_files_properties(src/renderer.cpp PROPERTIES COMPILE_OPTIONS -mprfchw)
endif()
