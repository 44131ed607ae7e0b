# scripts/validation_report.py (`make validate`) on a scratch repository of fake cases whose
# Makefiles only copy a prepared out/validation.json: what the report says of a passing, a
# failing, a broken, a declared-too-long and a never-run case, and that it is deterministic.
# Seconds: no simulation runs.
find_program(SLIDEWAVE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SLIDEWAVE_MAKE make)
if(NOT SLIDEWAVE_PYTHON3 OR NOT SLIDEWAVE_MAKE)
  message(STATUS "tests/regression/validation_report: /usr/bin/python3 or make not found, test skipped")
  return()
endif()
add_test(NAME regression.validation_report
         COMMAND ${SLIDEWAVE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_validation_report.py
                 --script ${PROJECT_SOURCE_DIR}/scripts/validation_report.py
                 --work ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(regression.validation_report PROPERTIES TIMEOUT 120)
