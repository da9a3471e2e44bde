add_executable(test_clump
  mesh_test.cpp
  mesh_io_test.cpp
  mass_properties_test.cpp
  voxel_grid_test.cpp
  sphere_fill_test.cpp
  metrics_test.cpp
  parametric_test.cpp
  clump_template_test.cpp
  template_io_test.cpp
  library_test.cpp
)
target_link_libraries(test_clump PRIVATE gangue::clump gangue_warnings GTest::gtest_main)
# Real meshes are read from ../shared when present (tests skip otherwise).
target_compile_definitions(test_clump PRIVATE
  GANGUE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  GANGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(test_clump DISCOVERY_TIMEOUT 60)
