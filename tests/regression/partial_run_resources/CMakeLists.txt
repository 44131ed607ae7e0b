# scripts/validation_tools.py's run figures of a partial run (cases/vajont's run-partial: one
# /usr/bin/time -v log a piece), on time logs written by the test. Seconds: nothing runs.
find_program(SLIDEWAVE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SLIDEWAVE_PYTHON3)
  message(STATUS "tests/regression/partial_run_resources: /usr/bin/python3 not found, test skipped")
  return()
endif()
add_test(NAME regression.partial_run_resources
         COMMAND ${SLIDEWAVE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_partial_run_resources.py
                 --scripts ${PROJECT_SOURCE_DIR}/scripts --work ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(regression.partial_run_resources PROPERTIES TIMEOUT 60)
