# Time per PFEM step split into remesh / assembly / solves, and the linear-solver choice
# measured against a direct solve (see bench_solver.cpp). Not run by ctest.
add_executable(bench_solver bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE slidewave_solver slidewave_warnings)
target_include_directories(bench_solver PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/solver)

# The AMG-CG solve alone (set-up and solve, per thread count): bench_amg.cpp.
add_executable(bench_amg bench_amg.cpp)
target_link_libraries(bench_amg PRIVATE slidewave_solver slidewave_warnings)
