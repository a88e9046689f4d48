# the EvITE controller: Eigen only (filled in by the controller library)
add_library(evite_controller INTERFACE)
target_include_directories(evite_controller INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(evite_controller INTERFACE Eigen3::Eigen)
