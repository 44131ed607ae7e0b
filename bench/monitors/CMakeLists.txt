# Cost of the run monitors per step, against the PFEM step and the solver's time target.
add_executable(bench_monitors bench_monitors.cpp)
target_link_libraries(bench_monitors PRIVATE slidewave_solver benchmark::benchmark slidewave_warnings)
