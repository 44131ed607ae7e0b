# The gmsh MSH 4.1 reader (formats/msh_file) and the initial point cloud built from it.
include(GoogleTest)
add_executable(test_mesh test_msh_file.cpp test_mesh_from_msh.cpp)
target_link_libraries(test_mesh PRIVATE slidewave_solver slidewave_formats slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_mesh)
# data/*.msh were written by gmsh 4.11 from the data/*.geo next to them (gmsh -2|-3 -format msh41).
target_compile_definitions(test_mesh PRIVATE SLIDEWAVE_MESH_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_sources(test_mesh PRIVATE test_gmsh_files.cpp test_rigid_surface.cpp test_escaped_share.cpp)
