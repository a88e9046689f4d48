# cmake -DCOMMAND=EXE -DSTATUS=N -DLINE=TEXT -P expect.cmake: passes when EXE exits with status N and prints a line
# holding TEXT; fails otherwise, showing what it printed.
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status STREQUAL STATUS)
  message(FATAL_ERROR "${COMMAND} exited with ${status}, ${STATUS} expected; it printed:\n${out}${err}")
endif()
string(FIND "${out}" "${LINE}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "${COMMAND} did not print '${LINE}'; it printed:\n${out}${err}")
endif()
