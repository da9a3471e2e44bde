# libFuzzer targets (clang only): configure with -DCMAKE_CXX_COMPILER=clang++ -DGANGUE_FUZZ=ON.
# scripts/fuzz.sh builds and runs each for a bounded time.
foreach(target fuzz_config)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE gangue_pipelines)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer,address,undefined)
endforeach()
