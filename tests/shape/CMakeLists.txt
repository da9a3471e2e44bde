add_executable(test_shape
  image_test.cpp
  contour_test.cpp
  segment_test.cpp
  scale_test.cpp
  ruler_test.cpp
  fourier_descriptors_test.cpp
  indices_test.cpp
  measure_test.cpp
  classify_test.cpp
  library_test.cpp
  overlay_test.cpp
  synthetic_test.cpp
  reference_photos_test.cpp
  bed_test.cpp
  grain_classifier_test.cpp
  segment_packed_test.cpp
  segmentation_score_test.cpp
  photo_pipeline_test.cpp
)
target_link_libraries(test_shape PRIVATE gangue::shape gangue_warnings GTest::gtest_main)
# Real photographs live in ../shared beside the clone (CI), or two levels up for a git
# worktree under wt/; tests skip when neither exists.
target_compile_definitions(test_shape PRIVATE
  GANGUE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  GANGUE_SHARED_DIR_WORKTREE="${PROJECT_SOURCE_DIR}/../../shared"
  GANGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_shape DISCOVERY_TIMEOUT 60)
