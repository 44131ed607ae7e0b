# The gmsh MSH 4.1 reader (formats/msh_file) and the initial point cloud built from it.
include(GoogleTest)
add_executable(test_mesh test_msh_file.cpp test_mesh_from_msh.cpp)
target_link_libraries(test_mesh PRIVATE slidewave_solver slidewave_formats slidewave_warnings GTest::gtest_main)
gtest_discover_tests(test_mesh)
