# Runs COMMAND with the list ARGS and checks its exit status (EXPECT_STATUS)
# and that its output (stdout and stderr) matches the regex EXPECT_OUTPUT.
execute_process(COMMAND ${COMMAND} ${ARGS} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT status EQUAL EXPECT_STATUS)
  message(FATAL_ERROR "${COMMAND} ${ARGS}: exit status ${status}, expected ${EXPECT_STATUS}\n${out}${err}")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "${COMMAND} ${ARGS}: output does not match '${EXPECT_OUTPUT}':\n${out}${err}")
endif()
