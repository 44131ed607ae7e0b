# Dam break against Martin & Moyce (1952), coarse (CI); the full case is cases/dambreak-2d.
include(GoogleTest)
add_executable(test_dambreak_2d test_dambreak_2d.cpp)
target_link_libraries(test_dambreak_2d PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
target_compile_definitions(test_dambreak_2d PRIVATE SLIDEWAVE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
gtest_discover_tests(test_dambreak_2d DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)

# The 3D dam break (free-slip side walls) and Koshizuka & Oka's, coarse (CI); the full cases
# are cases/dambreak-3d and cases/dambreak-koshizuka-2d. Helpers: dambreak_tank.hpp.
foreach(name test_dambreak_3d test_dambreak_koshizuka_2d)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SLIDEWAVE_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endforeach()
