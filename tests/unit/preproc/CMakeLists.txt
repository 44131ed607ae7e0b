add_executable(preproc_tests lab_mesh_test.cpp prep_manifest_test.cpp terrain_prep_test.cpp)
target_link_libraries(preproc_tests PRIVATE slidewave_preproc slidewave_solver GTest::gtest_main slidewave_warnings)
target_compile_definitions(preproc_tests PRIVATE PREPROC_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
                                                 SLIDEWAVE_EXECUTABLE="$<TARGET_FILE:slidewave>")
add_dependencies(preproc_tests slidewave)
include(GoogleTest)
gtest_discover_tests(preproc_tests WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} DISCOVERY_TIMEOUT 60)
