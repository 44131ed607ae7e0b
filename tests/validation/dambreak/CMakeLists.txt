# Dam break against Martin & Moyce (1952), coarse (CI); the full case is cases/dambreak-2d.
include(GoogleTest)
add_executable(test_dambreak_2d test_dambreak_2d.cpp)
target_link_libraries(test_dambreak_2d PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
target_compile_definitions(test_dambreak_2d PRIVATE SLIDEWAVE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(test_dambreak_2d DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
