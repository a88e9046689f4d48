# C++ tests, one executable per source concept, run by ctest

# a hung test fails after this many seconds, named by ctest, instead of holding the suite (each takes under 2 s
# here under the sanitizers)
set(EVITE_TEST_TIMEOUT 120 CACHE STRING "seconds after which ctest fails a C++ test as hung")

# test_NAME.cpp of a room, for each NAME after LIBS: the executable test_ROOM_NAME linked to LIBS (a list),
# run as ROOM_NAME, with the one harness (tests/cpp/check.hpp), knowing where the shipped arenas are
function(evite_room_tests room libs)
  foreach(name IN LISTS ARGN)
    add_executable(test_${room}_${name} test_${name}.cpp)
    target_link_libraries(test_${room}_${name} PRIVATE ${libs})
    target_include_directories(test_${room}_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
    target_compile_options(test_${room}_${name} PRIVATE -Wall -Wextra)
    target_compile_definitions(test_${room}_${name} PRIVATE EVITE_ARENAS_DIR="${PROJECT_SOURCE_DIR}/arenas")
    add_test(NAME ${room}_${name} COMMAND test_${room}_${name})
    set_tests_properties(${room}_${name} PROPERTIES TIMEOUT ${EVITE_TEST_TIMEOUT})
    set_property(GLOBAL APPEND PROPERTY EVITE_ROOM_TESTS ${room}/test_${name}.cpp)
  endforeach()
endfunction()

add_subdirectory(random)
add_subdirectory(fields)
add_subdirectory(robot)
add_subdirectory(controller)
if(EVITE_BUILD_SIM)
  add_subdirectory(sim)
  add_subdirectory(evolution)
endif()
add_subdirectory(embedded)
add_subdirectory(harness)

# every test file of a room is built and run: one that no evite_room_tests call names would pass unseen, so the
# configuration stops, naming it (the simulator's rooms only when the simulator is built)
file(GLOB evite_test_files RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/*/test_*.cpp)
get_property(evite_registered GLOBAL PROPERTY EVITE_ROOM_TESTS)
foreach(f IN LISTS evite_test_files)
  if(NOT f IN_LIST evite_registered AND (EVITE_BUILD_SIM OR NOT f MATCHES "^(sim|evolution)/"))
    message(FATAL_ERROR "tests/cpp/${f} is not built: name it in its room's evite_room_tests call")
  endif()
endforeach()
