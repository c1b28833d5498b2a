# ctest: runs COMMAND (a list) and checks both its exit status (EXIT, default 0) and that its
# stdout and stderr together match the regular expression MATCH. PASS_REGULAR_EXPRESSION alone
# ignores the status: a crash after the matching line would pass.
if(NOT DEFINED EXIT)
  set(EXIT 0)
endif()
execute_process(COMMAND ${COMMAND} RESULT_VARIABLE status OUTPUT_VARIABLE output ERROR_VARIABLE output)
if(NOT "${status}" STREQUAL "${EXIT}")
  message(FATAL_ERROR "exit status ${status}, expected ${EXIT}; its output:\n${output}")
endif()
if(NOT output MATCHES "${MATCH}")
  message(FATAL_ERROR "the output does not match '${MATCH}':\n${output}")
endif()
