# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DGANGUE_FUZZ=ON.
# scripts/fuzz.sh builds and runs each for a bounded time. Each target compiles only the
# sources it exercises (plus the DEM core), so the fuzz build stays small.
add_executable(fuzz_config fuzz_config.cpp
  ${PROJECT_SOURCE_DIR}/pipelines/config.cpp
  ${PROJECT_SOURCE_DIR}/pipelines/scenario.cpp)
target_include_directories(fuzz_config PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(fuzz_config PRIVATE gangue::dem gangue_warnings tomlplusplus::tomlplusplus
                      nlohmann_json::nlohmann_json)
target_compile_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
target_link_options(fuzz_config PRIVATE -fsanitize=fuzzer,address,undefined)
