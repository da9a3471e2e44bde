# pipelines: two floors (pipelines/README.md).
#   gangue_compress  common/ (TOML config, scenarios, output folders) + compress/ (the
#                    compression-experiment library); never includes cli/.
#   gangue_cli       cli/ subcommands over gangue_compress, a library so tests can call them.
#   gangue           cli/main.cpp: lists the subcommands and turns errors into exit codes.
add_library(gangue_compress
  common/config.cpp
  common/output.cpp
  common/scenario.cpp
  common/body_template.cpp
  common/dem_output.cpp
  common/vtk_polydata.cpp
  common/binary_file.cpp
  common/dem_state.cpp
  compress/grading.cpp
  compress/particle_factory.cpp
  compress/sample_spec.cpp
  compress/compress_spec.cpp
  compress/stress_program.cpp
  compress/deposition.cpp
  compress/compression.cpp
  compress/checkpoint.cpp
  compress/analysis.cpp
  compress/plots.cpp
  compress/vtk_output.cpp
  compress/study.cpp
  compress/compress_summary.cpp
  compress/compress_report.cpp
  compress/sweep.cpp
  exec/executor.cpp
  calibrate/calibration.cpp
  repose/heap_profile.cpp
  repose/repose_spec.cpp
  repose/repose.cpp
  repose/repose_report.cpp
)
add_library(gangue::compress ALIAS gangue_compress)
# dlib: the derivative-free global optimizer of gangue calibrate (docs/calibration.md).
find_package(dlib REQUIRED)
target_include_directories(gangue_compress PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gangue_compress
  PUBLIC gangue::core gangue::shape gangue::clump gangue::dem nlohmann_json::nlohmann_json
  PRIVATE gangue_warnings tomlplusplus::tomlplusplus dlib::dlib PkgConfig::PLPLOT)

add_library(gangue_cli
  cli/common_options.cpp
  cli/subprocess.cpp
  cli/dem.cpp
  cli/run.cpp
  cli/shape.cpp
  cli/clump.cpp
  cli/grade.cpp
  cli/compress.cpp
  cli/repose.cpp
  cli/sweep.cpp
  cli/calibrate.cpp
)
add_library(gangue::cli ALIAS gangue_cli)
target_link_libraries(gangue_cli
  PUBLIC gangue_compress CLI11::CLI11
  PRIVATE gangue_warnings tomlplusplus::tomlplusplus opencv_core opencv_imgproc opencv_imgcodecs)

add_executable(gangue cli/main.cpp)
target_link_libraries(gangue PRIVATE gangue_cli gangue_warnings)
