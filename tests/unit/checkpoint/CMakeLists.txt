# run/checkpoint.h5: exact round trip, determinism, refusal of damaged files, failed writes.
include(GoogleTest)
add_executable(test_checkpoint test_checkpoint.cpp)
target_include_directories(test_checkpoint PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/solver)
target_link_libraries(test_checkpoint PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_checkpoint DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
