# What the simulator's and the controller's generators share (the SplitMix64
# seed expander): header-only, <cstdint> only, so that either links it
# without linking the other.
add_library(evite_random INTERFACE)
add_library(evite::random ALIAS evite_random)
target_include_directories(evite_random INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_compile_features(evite_random INTERFACE cxx_std_17)
