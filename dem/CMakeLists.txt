# dem: the DEM core. Needs nothing from shape/ or clump/; third-party: OpenMP and Google Highway
# (libhwy-dev: the batch contact kernel's SIMD with run-time dispatch).
find_package(hwy REQUIRED CONFIG)
add_library(dem
  material.cpp
  walls.cpp
  inertia.cpp
  cell_list.cpp
  neighbour_list.cpp
  contact_forces.cpp
  contact_batch.cpp
  clump_rotation.cpp
  integrate.cpp
  system.cpp
)
add_library(gangue::dem ALIAS dem)
target_include_directories(dem PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(dem PUBLIC cxx_std_20)
target_link_libraries(dem PRIVATE gangue_warnings hwy::hwy)
# sqrt() without the errno branch: the core never reads errno, and every contact takes
# several square roots. IEEE results are unchanged.
target_compile_options(dem PRIVATE -fno-math-errno)
if(GANGUE_WITH_OPENMP)
  target_link_libraries(dem PUBLIC OpenMP::OpenMP_CXX)
endif()
