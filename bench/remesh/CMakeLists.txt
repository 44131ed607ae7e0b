# Remesh against bare CGAL Delaunay (time), and peak memory per node. See README.md.
add_executable(bench_remesh bench_remesh.cpp)
target_link_libraries(bench_remesh PRIVATE slidewave_solver benchmark::benchmark slidewave_warnings)
add_executable(remesh_memory remesh_memory.cpp)
target_link_libraries(remesh_memory PRIVATE slidewave_solver slidewave_warnings)
add_executable(parallel_delaunay parallel_delaunay.cpp)
target_compile_definitions(parallel_delaunay PRIVATE CGAL_LINKED_WITH_TBB)
target_link_libraries(parallel_delaunay PRIVATE slidewave_solver TBB::tbb TBB::tbbmalloc slidewave_warnings)
# Volume change of each remesh against the scheme's change within a step (2D dam break).
add_executable(remesh_volume_audit remesh_volume_audit.cpp)
target_link_libraries(remesh_volume_audit PRIVATE slidewave_solver slidewave_warnings)
