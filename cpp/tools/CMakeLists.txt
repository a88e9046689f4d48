# the standalone controller binary: a table file in the simulator or a firmware-like loop
add_executable(evite-controller evite_controller.cpp)
target_link_libraries(evite-controller PRIVATE evite_sim evite_controller)
target_compile_options(evite-controller PRIVATE -Wall -Wextra)
if(DEFINED SKBUILD)
  install(TARGETS evite-controller DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS evite-controller DESTINATION bin)
endif()
