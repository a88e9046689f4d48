# the simulator alone: Box2D world, e-puck, IR sensors, arenas, coverage, batch runner
# (it links nothing of the EvITE controller; cpp/driver adapts the controller to it)
add_library(evite_sim STATIC
  arena.cpp
  bench.cpp
  box2d_clock.cpp
  coverage.cpp
  rays.cpp
  robot_controller.cpp
  runner.cpp
  world.cpp
)
target_include_directories(evite_sim PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/..)
find_package(Threads REQUIRED)
target_link_libraries(evite_sim PUBLIC box2d::box2d evite_robot evite_random evite_fields Threads::Threads)
# no fused multiply-adds: the rays compute what Box2D's library computes, rounding for rounding (cpp/sim/rays.hpp)
target_compile_options(evite_sim PRIVATE -Wall -Wextra
  $<$<OR:$<CXX_COMPILER_ID:GNU>,$<CXX_COMPILER_ID:Clang>>:-ffp-contract=off>)
# Box2D's own profiling clock (gettimeofday several times a step) is replaced by
# a null one unless this is ON (cpp/sim/box2d_clock.cpp)
option(EVITE_BOX2D_PROFILE "Keep Box2D's profiling clock (b2World::GetProfile)" OFF)
if(EVITE_BOX2D_PROFILE)
  target_compile_definitions(evite_sim PRIVATE EVITE_BOX2D_PROFILE)
endif()
