# core: the shared vocabulary, lowest layer (STYLE.md section 1): shape classes, units, file
# names, and the records that cross module lines (shape library, clump template) with their
# one reader and writer. Depends on nothing but the standard library and nlohmann-json
# (header-only); shape and clump link it, dem does not.
add_library(core
  shape_class.cpp
  units.cpp
  file_names.cpp
  json_file.cpp
  shape_library.cpp
  clump_template.cpp
  template_library.cpp
)
add_library(gangue::core ALIAS core)
target_include_directories(core PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(core PUBLIC cxx_std_20)
target_link_libraries(core PUBLIC nlohmann_json::nlohmann_json PRIVATE gangue_warnings)
