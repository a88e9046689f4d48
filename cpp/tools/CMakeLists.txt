# the standalone controller binary: a table file in the simulator, a firmware-like loop, or the firmware in the loop
add_executable(evite-controller evite_controller.cpp pil.cpp)
target_link_libraries(evite-controller PRIVATE evite_driver)
# the wire format and flash slots shared with the processor-in-the-loop firmware
target_include_directories(evite-controller PRIVATE ${PROJECT_SOURCE_DIR}/cpp/embedded)
target_compile_options(evite-controller PRIVATE -Wall -Wextra)
# arena names: the source tree's arenas/ is the last place looked in
target_compile_definitions(evite-controller PRIVATE EVITE_SOURCE_ARENAS="${PROJECT_SOURCE_DIR}/arenas")
# the shipped arenas beside the binary (PREFIX/bin/../share/evite/arenas), for names
if(DEFINED SKBUILD)
  install(TARGETS evite-controller DESTINATION ${SKBUILD_SCRIPTS_DIR})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/arenas/ DESTINATION ${SKBUILD_DATA_DIR}/share/evite/arenas FILES_MATCHING PATTERN "*.arena")
else()
  install(TARGETS evite-controller DESTINATION bin)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/arenas/ DESTINATION share/evite/arenas FILES_MATCHING PATTERN "*.arena")
endif()
