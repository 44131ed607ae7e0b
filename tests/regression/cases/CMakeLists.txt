# The shipped terrain cases are valid case files with inputs that pass every check of
# `slidewave validate` (CRS, AOI coverage, nodata, seed, dam footprint, sections and probes
# inside the domain), so `make -C cases/NAME` does not stop at its first stage.
foreach(case vajont tujunga)
  add_test(NAME regression.cases.${case}_case_is_valid
           COMMAND $<TARGET_FILE:slidewave> validate ${PROJECT_SOURCE_DIR}/cases/${case}/case.toml)
  set_tests_properties(regression.cases.${case}_case_is_valid PROPERTIES PASS_REGULAR_EXPRESSION "case.toml: valid")
endforeach()

# The lab cases of issue 3 (hydrostatic columns, dam breaks) are valid case files.
foreach(case hydrostatic-2d hydrostatic-3d dambreak-2d dambreak-3d dambreak-koshizuka-2d)
  add_test(NAME regression.cases.${case}_case_is_valid
           COMMAND $<TARGET_FILE:slidewave> validate ${PROJECT_SOURCE_DIR}/cases/${case}/case.toml)
  set_tests_properties(regression.cases.${case}_case_is_valid PROPERTIES PASS_REGULAR_EXPRESSION "case.toml: valid")
endforeach()
