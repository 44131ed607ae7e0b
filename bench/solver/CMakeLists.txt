# Time per PFEM step split into remesh / assembly / solves, and the linear-solver choice
# measured against a direct solve (see bench_solver.cpp). Not run by ctest.
add_executable(bench_solver bench_solver.cpp)
target_link_libraries(bench_solver PRIVATE slidewave_solver slidewave_warnings)
target_include_directories(bench_solver PRIVATE ${PROJECT_SOURCE_DIR}/tests/unit/solver)

# The AMG-CG solve alone (set-up and solve, per thread count): bench_amg.cpp.
add_executable(bench_amg bench_amg.cpp)
target_link_libraries(bench_amg PRIVATE slidewave_solver slidewave_warnings)

# LD_PRELOAD library timing every OpenMP region by each thread's CPU (omp_regions.cpp): the
# 2-thread critical path on a loaded machine.
add_library(omp_regions MODULE omp_regions.cpp)
target_link_libraries(omp_regions PRIVATE OpenMP::OpenMP_CXX slidewave_warnings ${CMAKE_DL_LIBS})
