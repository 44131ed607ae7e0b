# Unit tests of solver/monitors: sections, probes, envelopes, the monitor files.
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
add_executable(test_monitors ${sources})
target_link_libraries(test_monitors PRIVATE slidewave_solver GTest::gtest_main slidewave_warnings)
include(GoogleTest)
gtest_discover_tests(test_monitors DISCOVERY_TIMEOUT 60)
