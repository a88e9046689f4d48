# The EvITE controller: header-only, Eigen, the robot's IR facts (cpp/robot),
# the SplitMix64 seed expander (cpp/random), the field tables (cpp/fields) and the C++ standard library's
# freestanding headers only, so that it builds for a Cortex-M4 as it is.
add_library(evite_controller INTERFACE)
add_library(evite::controller ALIAS evite_controller)
target_include_directories(evite_controller INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(evite_controller INTERFACE Eigen3::Eigen evite_robot evite_random evite_fields)
target_compile_features(evite_controller INTERFACE cxx_std_17)
# host and microcontroller must round every float operation alike: no fused multiply-add
target_compile_options(evite_controller INTERFACE
  $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-ffp-contract=off>)

# the strict flags of the embedded build (no heap for Eigen, no exceptions,
# no RTTI, no iostream); tests and examples link this to prove the headers
# compile under them
add_library(evite_controller_strict INTERFACE)
target_link_libraries(evite_controller_strict INTERFACE evite_controller)
target_compile_definitions(evite_controller_strict INTERFACE EIGEN_NO_MALLOC EIGEN_NO_IO)
target_compile_options(evite_controller_strict INTERFACE
  $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-fno-exceptions -fno-rtti>)
