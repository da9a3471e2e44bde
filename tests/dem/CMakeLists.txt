add_executable(test_dem
  material_test.cpp
  contact_hertz_mindlin_test.cpp
  inertia_test.cpp
  system_test.cpp
  clump_test.cpp
  checkpoint_test.cpp
  cell_list_test.cpp
  neighbour_list_test.cpp
  contact_model_test.cpp
  contact_forces_test.cpp
  integrate_test.cpp
  step_allocation_test.cpp
  walls_test.cpp
  time_step_test.cpp
  motion_test.cpp
  servo_test.cpp
  lifted_cylinder_test.cpp
  contact_batch_test.cpp
  clump_rotation_test.cpp
)
target_link_libraries(test_dem PRIVATE gangue::dem gangue_warnings GTest::gtest_main)
# Whole-run tests (names ending in Slow) get the `slow` label, as in tests/pipelines.
gtest_discover_tests(test_dem DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow")
gtest_discover_tests(test_dem DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow"
                     PROPERTIES LABELS slow TIMEOUT 900)
