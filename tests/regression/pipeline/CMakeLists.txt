# prep -> run -> post -> the case's validate.py, end to end on real terrain: the Big Tujunga
# case (SRTM DEM, EPSG:32611) coarsened to 60 m and 1 s of event, so it takes seconds.
find_program(SLIDEWAVE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
if(NOT SLIDEWAVE_PYTHON3)
  message(STATUS "tests/regression/pipeline: /usr/bin/python3 not found, pipeline test skipped")
  return()
endif()
add_test(NAME regression.pipeline.tujunga
         COMMAND ${SLIDEWAVE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_pipeline.py
                 --slidewave $<TARGET_FILE:slidewave> --repo ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/tujunga)
set_tests_properties(regression.pipeline.tujunga PROPERTIES TIMEOUT 600)


# The Vajont case at its demo mesh (60 m), the first 4 s of the event: the slide starts and
# the volumes hold (run_vajont.py). About 20 s of CPU.
add_test(NAME regression.pipeline.vajont
         COMMAND ${SLIDEWAVE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_vajont.py
                 --slidewave $<TARGET_FILE:slidewave> --repo ${PROJECT_SOURCE_DIR}
                 --work ${CMAKE_CURRENT_BINARY_DIR}/vajont)
set_tests_properties(regression.pipeline.vajont PROPERTIES TIMEOUT 600)
