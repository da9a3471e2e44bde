# clump: 3D surfaces -> inscribed sphere packings -> clump templates (CGAL, assimp, Eigen).
# CGAL is confined to mesh.cpp and surface_distance.cpp (slow to compile); assimp to mesh_io.cpp.
add_library(clump
  mesh.cpp
  mesh_io.cpp
  mass_properties.cpp
  surface_distance.cpp
  voxel_grid.cpp
  sphere_fill.cpp
  metrics.cpp
  parametric.cpp
  clump_template.cpp
  template_io.cpp
  library.cpp
)
add_library(gangue::clump ALIAS clump)
target_include_directories(clump PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(clump PUBLIC cxx_std_20)
target_link_libraries(clump
  PUBLIC gangue::core Eigen3::Eigen
  PRIVATE gangue_warnings CGAL::CGAL assimp::assimp)
