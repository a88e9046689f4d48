# The harness itself: a file that registers no case, and a case whose check fails, must each fail the run (a pass
# there would be a pass that checked nothing). Each runs through expect.cmake, which requires its exit status and
# the line that says why.
function(evite_harness_expect name status line)
  add_executable(harness_${name} ${name}.cpp)
  target_include_directories(harness_${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  add_test(NAME harness_${name}
           COMMAND ${CMAKE_COMMAND} -DCOMMAND=$<TARGET_FILE:harness_${name}> -DSTATUS=${status} "-DLINE=${line}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/expect.cmake)
  set_tests_properties(harness_${name} PROPERTIES TIMEOUT ${EVITE_TEST_TIMEOUT})
endfunction()

evite_harness_expect(no_case 1 "no case registered")
evite_harness_expect(failed_check 1 "0 passed, 1 failed")
