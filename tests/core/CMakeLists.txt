add_executable(test_core
  shape_class_test.cpp
  units_test.cpp
  file_names_test.cpp
  json_file_test.cpp
  shape_library_test.cpp
  clump_template_test.cpp
  template_library_test.cpp
)
target_link_libraries(test_core PRIVATE gangue::core gangue_warnings GTest::gtest_main)
gtest_discover_tests(test_core DISCOVERY_TIMEOUT 60)
