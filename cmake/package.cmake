# The installable package: `cmake --install` puts the public headers (include/bokeh/), the
# libraries base, postfx and engine (static, or shared with -DBUILD_SHARED_LIBS=ON), the CMake
# package (find_package(bokeh CONFIG) gives bokeh::postfx, bokeh::engine, bokeh::base) and
# pkg-config's bokeh-postfx.pc in place. The version is the root project()'s.
include(CMakePackageConfigHelpers)

set(_bokeh_libraries base postfx engine)
foreach(_lib IN LISTS _bokeh_libraries)
  # Hidden by default: a shared library exports only what its headers mark BOKEH_API
  # (base/export.h). libbokeh_* rather than libpostfx.a and so on, which could clash once in
  # /usr/lib.
  set_target_properties(${_lib} PROPERTIES
    OUTPUT_NAME bokeh_${_lib}
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
endforeach()

install(TARGETS ${_bokeh_libraries} EXPORT bokehTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Under include/bokeh/ so that base/ and engine/ do not land in the include root.
foreach(_lib IN LISTS _bokeh_libraries)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${_lib}/include/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bokeh)
endforeach()

set(_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/bokeh)
install(EXPORT bokehTargets NAMESPACE bokeh:: DESTINATION ${_cmake_dir})
configure_package_config_file(${CMAKE_CURRENT_LIST_DIR}/bokehConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/bokehConfig.cmake INSTALL_DESTINATION ${_cmake_dir})
# 0.x: a new minor version may break the API.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/bokehConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bokehConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/bokehConfigVersion.cmake
        DESTINATION ${_cmake_dir})

# pkg-config: a static library's dependencies go in Libs and Requires (pkg-config --libs
# without --static reads only those); a shared one's are private.
if(BUILD_SHARED_LIBS)
  set(BOKEH_PC_REQUIRES "glm")
  set(BOKEH_PC_REQUIRES_PRIVATE "libhwy")
  set(BOKEH_PC_LIBS_PRIVATE "-pthread")
  set(BOKEH_PC_LIBS "")
else()
  set(BOKEH_PC_REQUIRES "glm libhwy")
  set(BOKEH_PC_REQUIRES_PRIVATE "")
  set(BOKEH_PC_LIBS_PRIVATE "")
  set(BOKEH_PC_LIBS "-pthread")
endif()
# The prefix relative to the .pc file's folder, so the package works wherever --prefix puts it.
file(RELATIVE_PATH BOKEH_PC_PREFIX_FROM_PCFILEDIR /p/${CMAKE_INSTALL_LIBDIR}/pkgconfig /p)
configure_file(${CMAKE_CURRENT_LIST_DIR}/bokeh-postfx.pc.in
               ${CMAKE_CURRENT_BINARY_DIR}/bokeh-postfx.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/bokeh-postfx.pc
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
