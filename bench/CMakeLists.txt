# Benchmarks (Google Benchmark): one folder per area, each with its CMakeLists.txt.
slidewave_add_subdirectories()
