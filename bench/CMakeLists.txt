# Benchmarks: programs that print figures (never timed unit tests). See bench/README.md.
add_executable(gangue_dem_bench dem_bench.cpp)
target_link_libraries(gangue_dem_bench PRIVATE gangue::dem gangue_warnings)

add_executable(bench_clump_compare clump_compare.cpp)
target_link_libraries(bench_clump_compare PRIVATE gangue::clump gangue_warnings)
target_compile_definitions(bench_clump_compare PRIVATE GANGUE_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")

add_executable(shape_eval shape_eval.cpp)
target_link_libraries(shape_eval PRIVATE gangue::shape gangue_warnings)
target_compile_definitions(shape_eval PRIVATE GANGUE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(shape_train_packed shape_train_packed.cpp)
target_link_libraries(shape_train_packed PRIVATE gangue::shape gangue_warnings)

# Regenerates the shipped renders samples/photos/render_* (samples/photos/SOURCES.md).
add_executable(render_sample_photos render_sample_photos.cpp)
target_link_libraries(render_sample_photos PRIVATE gangue::clump gangue::shape gangue_warnings)

# The rate study of issue 13 on the 2 kg sample (one bed loaded at two rates).
add_executable(bench_compress_rate compress_rate.cpp)
target_link_libraries(bench_compress_rate PRIVATE gangue::compress gangue_warnings)
