# The firmware of the controller on a Cortex-M4, and the host build of the same example, as a project of its own:
#
#   cmake -S cpp/embedded -B build/embedded/arm -DCMAKE_TOOLCHAIN_FILE="$PWD/cpp/embedded/arm-none-eabi.cmake"
#   cmake --build build/embedded/arm
#   cmake -S cpp/embedded -B build/embedded/host
#   cmake --build build/embedded/host
#
# With the toolchain file it links firmware.elf (cpp/examples/firmware under semihosting, for QEMU), the
# processor-in-the-loop firmware pil-epuck2-SxAxLxM.elf for each configuration and pil-qemu-SxAxLxM.elf, and
# with_malloc.elf (a firmware that links malloc, for make embedded's no-heap check to refuse); without it, the
# host build firmware_host. make embedded (mk/embedded.mk) configures both and puts every program in build/embedded.
#
# Include paths and the strict flags (-ffp-contract=off, -fno-exceptions, -fno-rtti, EIGEN_NO_MALLOC, EIGEN_NO_IO)
# come from the controller's targets, evite_controller_strict; the Cortex-M4 flags from the toolchain file.
cmake_minimum_required(VERSION 3.18)
project(evite_embedded LANGUAGES CXX)

get_filename_component(EVITE_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
# Release, at -O2 and NDEBUG: the firmware's sizes in docs/controller.md are at -O2 (CMake's Release is -O3)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
add_subdirectory(${EVITE_ROOT}/cpp/random random)
add_subdirectory(${EVITE_ROOT}/cpp/fields fields)
add_subdirectory(${EVITE_ROOT}/cpp/robot robot)
add_subdirectory(${EVITE_ROOT}/cpp/controller controller)

# what every program here shares: the controller under the strict flags, the example's and the firmware's headers,
# the warnings, and __FILE__ (which the controller's asserts carry) relative to the repository, so that a program's
# bytes do not depend on where the repository is
add_library(evite_embedded_common INTERFACE)
target_link_libraries(evite_embedded_common INTERFACE evite_controller_strict)
target_include_directories(evite_embedded_common INTERFACE ${EVITE_ROOT}/cpp/examples/firmware
                           ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_options(evite_embedded_common INTERFACE -Wall -Wextra -fmacro-prefix-map=${EVITE_ROOT}/=)

# evite_program(NAME SOURCES...): a program of this project; Eigen's headers come by -I, as the others do (CMake gives
# an imported target's by -isystem, which hides their warnings)
function(evite_program name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE evite_embedded_common)
  set_target_properties(${name} PROPERTIES NO_SYSTEM_FROM_IMPORTED ON)
endfunction()

if(NOT CMAKE_CROSSCOMPILING)
  # the host build of the firmware example, whose output the firmware's under QEMU must equal byte for byte
  evite_program(firmware_host ${EVITE_ROOT}/cpp/examples/firmware/main_host.cpp)
  return()
endif()

# evite_firmware(NAME LINKER_SCRIPT SOURCES...): NAME.elf, linked with its linker script and no start files,
# unused sections dropped, its map NAME.map next to it
function(evite_firmware name script)
  evite_program(${name} ${CMAKE_CURRENT_SOURCE_DIR}/startup.cpp ${ARGN})
  set_target_properties(${name} PROPERTIES SUFFIX .elf LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${script})
  target_link_options(${name} PRIVATE --specs=nosys.specs -nostartfiles -T ${CMAKE_CURRENT_SOURCE_DIR}/${script}
                      -Wl,--gc-sections -Wl,-Map=$<TARGET_FILE_DIR:${name}>/${name}.map)
endfunction()

# the firmware example under semihosting; seed and steps are fixed at build time
set(EVITE_FIRMWARE_SEED 2014 CACHE STRING "the seed of firmware.elf (firmware_host SEED STEPS gives the same output)")
set(EVITE_FIRMWARE_STEPS 500 CACHE STRING "the steps of firmware.elf")
evite_firmware(firmware stm32f405.ld main_semihost.cpp)
target_compile_definitions(firmware PRIVATE EVITE_FIRMWARE_SEED=${EVITE_FIRMWARE_SEED}
                           EVITE_FIRMWARE_STEPS=${EVITE_FIRMWARE_STEPS})

# the e-puck2's capacities n_s x n_a x lambda x mu, read from the one file that holds them (its #define lines)
set(_capacities_file ${EVITE_ROOT}/cpp/controller/include/evite/controller/epuck2_capacities.hpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_capacities_file})
file(STRINGS ${_capacities_file} _capacities REGEX "^#define[ \t]+EVITE_EPUCK2_")
set(EVITE_EPUCK2_CONFIG "")
foreach(name MAX_S MAX_A LAMBDA MU)
  set(_value "")
  foreach(line IN LISTS _capacities)
    if(line MATCHES "^#define[ \t]+EVITE_EPUCK2_${name}[ \t]+([0-9]+)[ \t]*$")
      set(_value ${CMAKE_MATCH_1})
    endif()
  endforeach()
  if(_value STREQUAL "")
    message(FATAL_ERROR "${_capacities_file} has no line \"#define EVITE_EPUCK2_${name} VALUE\"")
  endif()
  string(APPEND EVITE_EPUCK2_CONFIG "x${_value}")
endforeach()
string(SUBSTRING ${EVITE_EPUCK2_CONFIG} 1 -1 EVITE_EPUCK2_CONFIG)

# the processor-in-the-loop firmware: the configurations of docs/controller.md that fit the e-puck2 (its own first),
# each linked for the robot's memory map, and the one linked for QEMU 7.2's; make passes its PIL_CONFIGS and
# PIL_QEMU_CONFIG, which have the same defaults (a list separated by spaces or semicolons)
if(NOT DEFINED EVITE_PIL_CONFIGS)
  set(EVITE_PIL_CONFIGS ${EVITE_EPUCK2_CONFIG} 18x16x500x60 32x9x500x60)
endif()
if(NOT DEFINED EVITE_PIL_QEMU_CONFIG)
  set(EVITE_PIL_QEMU_CONFIG ${EVITE_EPUCK2_CONFIG})
endif()
string(REPLACE " " ";" _configs "${EVITE_PIL_CONFIGS}")
foreach(target epuck2 qemu)
  if(target STREQUAL "qemu")
    set(_configs ${EVITE_PIL_QEMU_CONFIG})
    set(_script netduinoplus2.ld)
  else()
    set(_script epuck2.ld)
  endif()
  foreach(config IN LISTS _configs)
    if(NOT config MATCHES "^([0-9]+)x([0-9]+)x([0-9]+)x([0-9]+)$")
      message(FATAL_ERROR "a PIL configuration is n_s x n_a x lambda x mu, as 24x12x500x60: got \"${config}\"")
    endif()
    set(name pil-${target}-${config})
    evite_firmware(${name} ${_script} main_pil.cpp)
    target_compile_definitions(${name} PRIVATE EVITE_PIL_MAX_S=${CMAKE_MATCH_1} EVITE_PIL_MAX_A=${CMAKE_MATCH_2}
                               EVITE_PIL_LAMBDA=${CMAKE_MATCH_3} EVITE_PIL_MU=${CMAKE_MATCH_4})
    # the robot's and QEMU's linker scripts include the sections they share
    target_link_options(${name} PRIVATE -L${CMAKE_CURRENT_SOURCE_DIR})
    set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stm32f4_pil_sections.ld)
  endforeach()
endforeach()

# a firmware that does link malloc, for the no-heap check to fail on (end, where newlib's sbrk starts the heap, is
# the end of .bss); no map
evite_program(with_malloc ${CMAKE_CURRENT_SOURCE_DIR}/startup.cpp ${EVITE_ROOT}/tests/cpp/embedded/with_malloc.cpp)
set_target_properties(with_malloc PROPERTIES SUFFIX .elf LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/stm32f405.ld)
target_link_options(with_malloc PRIVATE --specs=nosys.specs -nostartfiles -T ${CMAKE_CURRENT_SOURCE_DIR}/stm32f405.ld
                    -Wl,--gc-sections -Wl,--defsym=end=_ebss)
