# Time per PFEM step split into remesh / assembly / solves, and the linear-solver choice
# measured against a direct solve (see bench_solver.cpp). Not run by ctest.
add_executable(bench_solver bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE slidewave_solver slidewave_warnings)
target_include_directories(bench_solver PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/solver)
