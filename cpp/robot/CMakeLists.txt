# Facts of the e-puck that the simulator and the controller share (IR tables,
# their inverse, the sensor spaces, and the sensor model's fields, a field
# list of evite::fields): header-only, <cstdint> and <cstring> only.
add_library(evite_robot INTERFACE)
add_library(evite::robot ALIAS evite_robot)
target_link_libraries(evite_robot INTERFACE evite_fields)
target_include_directories(evite_robot INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(evite_robot INTERFACE cxx_std_17)
