# Linear solvers of solver/linalg: the AMG-preconditioned CG against a direct solve.
include(GoogleTest)
add_executable(test_amg test_amg.cpp)
target_link_libraries(test_amg PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_amg DISCOVERY_TIMEOUT 60)

# The AMG set-up's sparse products and transposes on all threads, bitwise Eigen's serial ones.
add_executable(test_parallel_sparse test_parallel_sparse.cpp)
target_link_libraries(test_parallel_sparse PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_parallel_sparse DISCOVERY_TIMEOUT 60)
