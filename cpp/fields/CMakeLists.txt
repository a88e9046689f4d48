# Field tables: how a parameter struct is described once (cpp/fields/include/evite/fields/field.hpp), for the
# controller, the simulator and phase 1 alike: header-only, <cstdint> and <cstring> only
add_library(evite_fields INTERFACE)
add_library(evite::fields ALIAS evite_fields)
target_include_directories(evite_fields INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(evite_fields INTERFACE cxx_std_17)
