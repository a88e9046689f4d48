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
  endforeach()
endfunction()

add_subdirectory(random)
add_subdirectory(fields)
add_subdirectory(robot)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/controller/CMakeLists.txt)
  add_subdirectory(controller)
endif()
if(EVITE_BUILD_SIM)
  add_subdirectory(sim)
  add_subdirectory(evolution)
endif()
add_subdirectory(embedded)
