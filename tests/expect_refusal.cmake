# ctest helper: a bad command must exit non-zero with a one-line reason on stderr that
# contains EXPECT, and must not create or touch the output folder.
# Usage: cmake -DROCKDEM=… -DARGS="run;…" -DEXPECT=… -DOUT=… -P expect_refusal.cmake
file(REMOVE_RECURSE "${OUT}")
execute_process(COMMAND "${ROCKDEM}" ${ARGS} RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(status EQUAL 0)
  message(FATAL_ERROR "expected a refusal, got exit 0: ${stdout}")
endif()
string(FIND "${stderr}" "${EXPECT}" at)
if(at EQUAL -1)
  message(FATAL_ERROR "stderr lacks '${EXPECT}': ${stderr}")
endif()
if(EXISTS "${OUT}")
  message(FATAL_ERROR "a refused run created ${OUT}")
endif()
