add_executable(test_pipelines
  config_test.cpp
  grading_test.cpp
  shape_templates_test.cpp
  particle_factory_test.cpp
  analysis_test.cpp
  compress_spec_test.cpp
  compression_test.cpp
  vtk_output_test.cpp
  plots_test.cpp
  checkpoint_test.cpp
  run_test.cpp
  shape_cli_test.cpp
  bad_input_test.cpp
  executor_test.cpp
  calibration_test.cpp
)
target_link_libraries(test_pipelines PRIVATE gangue_pipelines gangue_warnings GTest::gtest_main opencv_core opencv_imgcodecs)
target_compile_definitions(test_pipelines PRIVATE GANGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           GANGUE_BIN="$<TARGET_FILE:gangue>")
add_dependencies(test_pipelines gangue)  # the CLI tests run the executable as a user would
# Whole-run tests (names ending in Slow) get the `slow` label and a longer timeout.
gtest_discover_tests(test_pipelines DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow")
gtest_discover_tests(test_pipelines DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow"
                     PROPERTIES LABELS slow TIMEOUT 900)
