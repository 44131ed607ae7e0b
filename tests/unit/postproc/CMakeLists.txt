# Unit tests of postproc/ and `slidewave post`: maps, NetCDF, runup line, bad input.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_postproc ${sources})
target_link_libraries(test_postproc PRIVATE slidewave_postproc slidewave_preproc slidewave_cli GTest::gtest_main slidewave_warnings)
include(GoogleTest)
gtest_discover_tests(test_postproc DISCOVERY_TIMEOUT 60)
