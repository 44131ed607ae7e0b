# Long runs that survive (issue 8) at library level: a run stopped at random steps and
# continued from its checkpoint ends bit for bit where the uninterrupted run ends; a run with
# a far too large dt stops with DivergenceError naming time, place and material; a dam break
# whose water leaves the domain finishes with the escaped volume counted.
include(GoogleTest)
add_executable(test_restart_library test_restart_library.cpp)
target_include_directories(test_restart_library PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/solver)
target_link_libraries(test_restart_library PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_restart_library DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

add_executable(test_interrupt test_interrupt.cpp)
target_link_libraries(test_interrupt PRIVATE slidewave_cli slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_interrupt DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)
