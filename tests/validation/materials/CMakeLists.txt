# The materials lab cases of issue 4 at their coarse resolution (RES=ci of each case's Makefile):
# prep -> run -> validate.py through cases/lab.mk, every quantity asserted with the RES=ci
# tolerances its validate.py states. The full cases: `make -C cases/NAME validate RES=full`.
find_program(SLIDEWAVE_PYTHON3 NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(SLIDEWAVE_MAKE NAMES make gmake)
if(NOT SLIDEWAVE_PYTHON3 OR NOT SLIDEWAVE_MAKE)
  message(STATUS "tests/validation/materials: /usr/bin/python3 or make not found, lab case tests skipped")
  return()
endif()

# Known failing, reported by each case's validate.py but not asserted (run_lab_case.py checks
# they still fail, so a fix shows up): the volume of each material within 2%. Since the
# remesher conserves each material's volume and hands element materials on (solver/remesh),
# the first steps pass and what is left drifts in the scheme's steps or where a material
# has no free surface to restore it on (the sand under water: elements handed on by their
# centroid change a coarse slide's volume by 1-5% per remesh). The flowing incline layer
# drifts 1.5-3% (in the scheme's steps). The slump, which gained 37%
# of volume with the earlier remesher and then reached the lubrication runout, now stops
# short of it (0.30 m against 0.381 +- 10% at RES=ci, with 7-10% of volume drift left), and
# with the converging scheme it is still moving at the end of the CI run (0.009 m/s).
set(volume_drift "volume drift over the run")

function(lab_case name timeout)
  add_test(NAME validation.materials.${name}
           COMMAND ${SLIDEWAVE_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/run_lab_case.py
                   --case ${name} --slidewave $<TARGET_FILE:slidewave> --repo ${PROJECT_SOURCE_DIR}
                   --work ${CMAKE_CURRENT_BINARY_DIR}/${name} ${ARGN})
  set_tests_properties(validation.materials.${name} PROPERTIES TIMEOUT ${timeout})
endfunction()

lab_case(bingham-incline 300 --known-failing "flowing: mud ${volume_drift}")
lab_case(bingham-slump 300 --known-failing "${volume_drift}" "final runout" "front speed over the last 20%")
lab_case(sliding-block 300 --known-failing "basal20: gravel ${volume_drift}")
lab_case(rzadkiewicz-2d 600 --known-failing "sand ${volume_drift}")

# Fritz at h = 4 cm (2.5 min under load: the longest of these). Known failing besides the
# volumes (gravel +70-90%, water +23% at this size): what depends on the slide's shape under
# water (runout and duration against Eq. 12, the P3 crest) and on its thickness on the ramp
# (the Fr 2.8 slide arrives at P1/P2 thicker than it started: it gained volume), and the Fr 1.7
# impact Froude number (0.92: our release point, 0.61 m up the ramp, is lower than Fritz's).
# With the volume-conserving remesher (solver/remesh) the water keeps its volume (fr28: 1.6%)
# and the Fr 2.8 slide's height at P1/P2 passes (0.96, 0.95 of the initial thickness); the
# gravel does not (+42..61%: a slide under water has no free surface to restore it on, and
# elements handed on by their centroid change it at every remesh), nor the waves at P3 and P4
# since the scheme converges (0.179 m, 0.176 m against 0.095 +- 0.067 m).
lab_case(fritz-2d 900 --known-failing "gravel ${volume_drift}" "fr17: slide Froude number"
         "fr28: subaqueous runout" "fr28: subaqueous slide duration" "fr28: largest wave amplitude at P3"
         "fr28: largest wave amplitude at P4")
