# The controller library as a CMake package: a user's program or firmware does find_package(evite CONFIG) and links
# evite::controller (or evite::controller_strict, with the embedded build's flags). Header-only: the targets carry
# the headers, Eigen and the compile options the controller needs (docs/plugins.md, "The controller from your own
# CMake project").
#
# pip installs the package inside the Python package, as pybind11 does (site-packages/evite/include and
# site-packages/evite/share/cmake/evite; `evite cmake-dir` prints the latter); `cmake --install` installs it under
# the prefix (include/, share/cmake/evite/). Every path is relative to the config file, so either moves as a whole.
include(CMakePackageConfigHelpers)

if(DEFINED SKBUILD)
  set(_evite_root evite/)
else()
  set(_evite_root "")
endif()
set(EVITE_INSTALL_INCLUDEDIR ${_evite_root}include)
set(EVITE_INSTALL_CMAKEDIR ${_evite_root}share/cmake/evite)

# the exported names: evite::controller, evite::controller_strict and what they link
set_target_properties(evite_controller PROPERTIES EXPORT_NAME controller)
set_target_properties(evite_controller_strict PROPERTIES EXPORT_NAME controller_strict)
set_target_properties(evite_robot PROPERTIES EXPORT_NAME robot)
set_target_properties(evite_random PROPERTIES EXPORT_NAME random)
set_target_properties(evite_fields PROPERTIES EXPORT_NAME fields)
install(TARGETS evite_controller evite_controller_strict evite_robot evite_random evite_fields EXPORT eviteTargets
        INCLUDES DESTINATION ${EVITE_INSTALL_INCLUDEDIR})
foreach(part controller robot random fields)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/cpp/${part}/include/ DESTINATION ${EVITE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(EXPORT eviteTargets NAMESPACE evite:: DESTINATION ${EVITE_INSTALL_CMAKEDIR})

configure_package_config_file(eviteConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/eviteConfig.cmake
                              INSTALL_DESTINATION ${EVITE_INSTALL_CMAKEDIR})
# one table file format and one controller per minor version
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/eviteConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/eviteConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/eviteConfigVersion.cmake
        DESTINATION ${EVITE_INSTALL_CMAKEDIR})
