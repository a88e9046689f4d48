# the EvITE controller as a robot controller of the simulator: the one place the two meet
add_library(evite_driver INTERFACE)
target_include_directories(evite_driver INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(evite_driver INTERFACE evite_sim evite_controller)
