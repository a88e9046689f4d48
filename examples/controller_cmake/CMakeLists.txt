# A program of your own on the EvITE controller, built against the installed package:
#
#   cmake -S examples/controller_cmake -B build/act -Devite_DIR="$(evite cmake-dir)"
#   cmake --build build/act
#   build/act/act --table run00.evtab --seed 7 < readings.txt
#
# With the Cortex-M4 toolchain file (cpp/embedded/arm-none-eabi.cmake) the same find_package and targets build
# firmware_core, the controller compiled for the robot under the embedded build's flags.
cmake_minimum_required(VERSION 3.18)
project(evite_controller_example LANGUAGES CXX)

find_package(evite 0.1 CONFIG REQUIRED)

if(CMAKE_CROSSCOMPILING)
  add_library(firmware_core STATIC firmware_core.cpp)
  target_link_libraries(firmware_core PRIVATE evite::controller_strict)
else()
  add_executable(act act.cpp)
  target_link_libraries(act PRIVATE evite::controller)
endif()
