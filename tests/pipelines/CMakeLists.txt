add_executable(test_pipelines
  config_test.cpp
  grading_test.cpp
  shape_templates_test.cpp
  particle_factory_test.cpp
  analysis_test.cpp
)
target_link_libraries(test_pipelines PRIVATE gangue_pipelines gangue_warnings GTest::gtest_main)
target_compile_definitions(test_pipelines PRIVATE GANGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_pipelines DISCOVERY_TIMEOUT 60)
