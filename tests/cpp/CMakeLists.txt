# C++ tests, one executable per source concept, run by ctest
add_subdirectory(robot)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/controller/CMakeLists.txt)
  add_subdirectory(controller)
endif()
if(EVITE_BUILD_SIM)
  add_subdirectory(sim)
endif()
add_subdirectory(embedded)
