# clump: 3D surfaces -> inscribed sphere packings -> clump templates (CGAL, assimp, Eigen).
add_library(clump INTERFACE)
add_library(gangue::clump ALIAS clump)
target_include_directories(clump INTERFACE ${PROJECT_SOURCE_DIR})
