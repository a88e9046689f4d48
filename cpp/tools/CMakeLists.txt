# the standalone controller binary: a table file in the simulator, a firmware-like loop, or the firmware in the loop
add_executable(evite-controller evite_controller.cpp pil.cpp)
target_link_libraries(evite-controller PRIVATE evite_sim evite_controller)
# the wire format and flash slots shared with the processor-in-the-loop firmware
target_include_directories(evite-controller PRIVATE ${PROJECT_SOURCE_DIR}/cpp/embedded)
target_compile_options(evite-controller PRIVATE -Wall -Wextra)
if(DEFINED SKBUILD)
  install(TARGETS evite-controller DESTINATION ${SKBUILD_SCRIPTS_DIR})
else()
  install(TARGETS evite-controller DESTINATION bin)
endif()
