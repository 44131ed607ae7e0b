include(GoogleTest)
# Snapshots, the XDMF index and monitors.h5: content, determinism, atomicity, restart.
add_executable(test_output test_output.cpp)
target_link_libraries(test_output PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_output)

# ParaView itself must open run.xdmf as a time series (python3-paraview, scripts/setup).
add_executable(write_sample_run write_sample_run.cpp)
target_link_libraries(write_sample_run PRIVATE slidewave_solver slidewave_warnings)
find_program(PVPYTHON pvpython)
if(PVPYTHON)
  set(sample_dir ${CMAKE_CURRENT_BINARY_DIR}/paraview_sample)
  add_test(NAME output.paraview_opens_run_xdmf
           COMMAND sh -c "\"$1\" \"$2\" > \"$2.expected\" && \"$3\" \"$4\" \"$2\" \"$2.expected\""
                   sh $<TARGET_FILE:write_sample_run> ${sample_dir} ${PVPYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/paraview_opens_run.py)
else()
  message(WARNING "pvpython not found: the test that ParaView opens run.xdmf is skipped (scripts/setup installs python3-paraview)")
endif()
