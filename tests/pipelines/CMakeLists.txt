add_executable(test_pipelines
  common/config_test.cpp
  common/body_template_test.cpp
  common/scenario_test.cpp
  compress/grading_test.cpp
  compress/particle_factory_test.cpp
  compress/analysis_test.cpp
  compress/compress_spec_test.cpp
  compress/stress_program_test.cpp
  compress/compress_summary_test.cpp
  compress/deposition_test.cpp
  compress/compression_test.cpp
  compress/vtk_output_test.cpp
  compress/plots_test.cpp
  compress/render_script_test.cpp
  compress/checkpoint_test.cpp
  compress/saved_bed_test.cpp
  compress/levelling_test.cpp
  cli/run_test.cpp
  cli/shape_cli_test.cpp
  cli/bad_input_test.cpp
  exec/executor_test.cpp
  calibrate/calibration_test.cpp
  repose/heap_profile_test.cpp
  repose/repose_test.cpp
  cli/liggghts_export_test.cpp
  cli/exit_codes_test.cpp
  cli/repose_cli_test.cpp
  cli/dem_vtk_test.cpp
  cli/help_examples_test.cpp
  cli/dem_restart_test.cpp
)
target_link_libraries(test_pipelines PRIVATE gangue_cli gangue_warnings GTest::gtest_main opencv_core opencv_imgproc opencv_imgcodecs)
target_compile_definitions(test_pipelines PRIVATE GANGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           GANGUE_BIN="$<TARGET_FILE:gangue>")
add_dependencies(test_pipelines gangue)  # the CLI tests run the executable as a user would
# Whole-run tests (names ending in Slow) get the `slow` label and a longer timeout.
gtest_discover_tests(test_pipelines DISCOVERY_TIMEOUT 60 TEST_FILTER "-*Slow")
gtest_discover_tests(test_pipelines DISCOVERY_TIMEOUT 60 TEST_FILTER "*Slow"
                     PROPERTIES LABELS slow TIMEOUT 900)
