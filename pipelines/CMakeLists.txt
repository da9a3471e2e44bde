# pipelines: command-line tools that join the libraries. Everything but main.cpp is in the
# gangue_pipelines library so that tests can call it.
add_library(gangue_pipelines
  config.cpp
  output.cpp
  scenario.cpp
  dem_output.cpp
  dem_main.cpp
  run_main.cpp
  shape_main.cpp
  clump_main.cpp
  grading.cpp
  grade_main.cpp
  shape_templates.cpp
  particle_factory.cpp
  compress_spec.cpp
  compression.cpp
  checkpoint.cpp
  analysis.cpp
  plots.cpp
  vtk_output.cpp
  compress_report.cpp
  compress_main.cpp
  sweep.cpp
  sweep_main.cpp
  exec/executor.cpp
  calibrate/calibration.cpp
  calibrate_main.cpp
)
# dlib: the derivative-free global optimizer of gangue calibrate (docs/calibration.md).
find_package(dlib REQUIRED)
target_include_directories(gangue_pipelines PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gangue_pipelines
  PUBLIC gangue::shape gangue::clump gangue::dem CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE gangue_warnings tomlplusplus::tomlplusplus dlib::dlib opencv_core opencv_imgproc opencv_imgcodecs)

add_executable(gangue main.cpp)
target_link_libraries(gangue PRIVATE gangue_pipelines gangue_warnings)
