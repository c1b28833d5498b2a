# ctest helper: runs `rockdem run` with solver.compare (the implicit solver beside the explicit
# one on the same specimen) and checks result.json's comparison: the implicit over the explicit
# Young's modulus and peak within E_TOL and PEAK_TOL (fractions).
# Usage: cmake -DROCKDEM=… -DPRESET=… -DOUT=… [-DSET=path=value;…] -DE_TOL=… -DPEAK_TOL=… -P check_solvers_agree.cmake
file(REMOVE_RECURSE "${OUT}")
set(overrides --set solver.kind=implicit --set solver.compare=true --set output.frames=0)
foreach(override IN LISTS SET)
  list(APPEND overrides --set "${override}")
endforeach()
execute_process(COMMAND "${ROCKDEM}" run "${PRESET}" --out "${OUT}" --quiet ${overrides}
                RESULT_VARIABLE status OUTPUT_VARIABLE stdout ERROR_VARIABLE stderr)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "rockdem run failed (${status}): ${stderr}")
endif()
file(READ "${OUT}/result.json" result)
foreach(pair "young_modulus_ratio;${E_TOL}" "peak_stress_ratio;${PEAK_TOL}")
  list(GET pair 0 key)
  list(GET pair 1 tolerance)
  string(JSON ratio GET "${result}" comparison ${key})
  # CMake has no floating-point arithmetic: awk tells whether |ratio − 1| ≤ tolerance.
  execute_process(COMMAND awk "BEGIN { r = ${ratio}; t = ${tolerance}; d = r - 1; if (d < 0) d = -d; exit !(d <= t) }"
                  RESULT_VARIABLE outside)
  message(STATUS "${key}: implicit/explicit ${ratio} (tolerance ${tolerance})")
  if(NOT outside EQUAL 0)
    message(FATAL_ERROR "the solvers disagree: ${key} ${ratio}, expected within ${tolerance} of 1")
  endif()
endforeach()
