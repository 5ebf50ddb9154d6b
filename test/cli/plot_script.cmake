# simulate -> replay --trace -> scripts/plot.py, then check that every figure exists and is a PNG.
set(python /usr/bin/python3)
execute_process(COMMAND ${python} -c "import matplotlib" RESULT_VARIABLE no_matplotlib
                OUTPUT_QUIET ERROR_QUIET)
if(NOT no_matplotlib EQUAL 0)
  # CMake 3.25 has no cmake_language(EXIT): the test skips on this text (SKIP_REGULAR_EXPRESSION).
  message(STATUS "matplotlib is not installed: skipped")
  return()
endif()

file(REMOVE_RECURSE "${WORK_DIR}")
file(MAKE_DIRECTORY "${WORK_DIR}")
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE result OUTPUT_VARIABLE out ERROR_VARIABLE out)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "failed (${result}): ${ARGN}\n${out}")
  endif()
endfunction()

run("${JAIA_AIE}" simulate --mission zigzag --seed 3 --duration 120 -o "${WORK_DIR}/log.csv")
run("${JAIA_AIE}" replay "${WORK_DIR}/log.csv" -o "${WORK_DIR}/out" --trace --quiet)
run(${python} "${SOURCE_DIR}/scripts/plot.py" "${WORK_DIR}/out")
foreach(figure surge_theta heading_theta surge_input heading_input surge_increments
               heading_increments heading track reconstruction)
  set(path "${WORK_DIR}/out/${figure}.png")
  if(NOT EXISTS "${path}")
    message(FATAL_ERROR "plot.py did not write ${path}")
  endif()
  file(READ "${path}" signature LIMIT 8 HEX)
  if(NOT signature STREQUAL "89504e470d0a1a0a")
    message(FATAL_ERROR "${path} is not a PNG (starts with ${signature})")
  endif()
endforeach()
