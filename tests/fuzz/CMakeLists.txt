# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DGANGUE_FUZZ=ON.
# scripts/fuzz.sh builds and runs each for a bounded time. Each target compiles only the
# sources it exercises (plus the DEM core), so the fuzz build stays small.
add_executable(fuzz_config fuzz_config.cpp
  ${PROJECT_SOURCE_DIR}/pipelines/common/config.cpp
  ${PROJECT_SOURCE_DIR}/pipelines/common/scenario.cpp
  ${PROJECT_SOURCE_DIR}/pipelines/common/body_template.cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_config PRIVATE gangue::core gangue::dem gangue_warnings tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)

# Mesh reading (assimp, after our PLY/OFF pre-checks) and the checks/repair that follow it.
add_executable(fuzz_mesh fuzz_mesh.cpp
  ${PROJECT_SOURCE_DIR}/clump/mesh.cpp
  ${PROJECT_SOURCE_DIR}/clump/mesh_io.cpp)
target_include_directories(fuzz_mesh PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_mesh PRIVATE gangue_warnings Eigen3::Eigen CGAL::CGAL assimp::assimp)
target_compile_options(fuzz_mesh PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_mesh PRIVATE -fsanitize=fuzzer,address,undefined)

# Image decoding (OpenCV), then segmentation and label tracing of small images.
add_executable(fuzz_image fuzz_image.cpp
  ${PROJECT_SOURCE_DIR}/shape/image.cpp
  ${PROJECT_SOURCE_DIR}/shape/segment.cpp
  ${PROJECT_SOURCE_DIR}/shape/contour.cpp)
target_include_directories(fuzz_image PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_image PRIVATE gangue_warnings Eigen3::Eigen opencv_core opencv_imgproc
                      opencv_imgcodecs)
target_compile_options(fuzz_image PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_image PRIVATE -fsanitize=fuzzer,address,undefined)
