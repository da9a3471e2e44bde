# Benchmarks: programs that print figures (never timed unit tests).
add_executable(bench_clump_compare clump_compare.cpp)
target_link_libraries(bench_clump_compare PRIVATE gangue::clump gangue_warnings)
target_compile_definitions(bench_clump_compare PRIVATE GANGUE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
