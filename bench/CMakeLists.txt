# Benchmarks: programs that print figures (never timed unit tests). See bench/README.md.
add_executable(gangue_dem_bench dem_bench.cpp)
target_link_libraries(gangue_dem_bench PRIVATE gangue::dem gangue_warnings)
