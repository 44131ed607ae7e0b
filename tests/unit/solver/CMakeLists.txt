# The PFEM scheme: materials, element kernels, linear solvers, hydrostatic columns, a lake at rest,
# wall contact, free-slip wall nodes at a free surface, the momentum of a slide through a remesh (and through the volume it gives back),
# water over an opening at a wall, water stopped at a wall within the step.
include(GoogleTest)
foreach(name test_materials test_linalg test_elements test_hydrostatic test_lake_at_rest test_wall_contact test_slip_wall test_remesh_momentum test_remesh_volume_momentum test_wall_gap test_adaptive_tolerance test_wall_stop)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE slidewave_solver slidewave_warnings GTest::gtest_main)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endforeach()
