add_executable(test_dem
  material_test.cpp
  contact_hertz_mindlin_test.cpp
  inertia_test.cpp
  system_test.cpp
  clump_test.cpp
  checkpoint_test.cpp
)
target_link_libraries(test_dem PRIVATE gangue::dem gangue_warnings GTest::gtest_main)
gtest_discover_tests(test_dem DISCOVERY_TIMEOUT 60)
