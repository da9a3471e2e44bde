# shape: photographs -> outlines -> descriptors -> classes -> statistics (OpenCV, FFTW).
add_library(shape
  image.cpp
  contour.cpp
  segment.cpp
  scale.cpp
  ruler.cpp
  scale_card.cpp
  fourier_descriptors.cpp
  indices.cpp
  measure.cpp
  classify.cpp
  library.cpp
  overlay.cpp
  synthetic.cpp
  bed.cpp
  photo_pipeline.cpp
  grain_classifier.cpp
  segment_packed.cpp
  segmentation_score.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/grain_model_data.cpp
)
# The packed-bed pixel classifier (scripts/train_packed_model.sh) is compiled in as text.
set(GANGUE_GRAIN_MODEL ${CMAKE_CURRENT_SOURCE_DIR}/models/packed_bed_rf.txt)
set(GANGUE_GRAIN_MODEL_DEP "")
if(EXISTS ${GANGUE_GRAIN_MODEL})
  set(GANGUE_GRAIN_MODEL_DEP ${GANGUE_GRAIN_MODEL})
endif()
add_custom_command(
  OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/grain_model_data.cpp
  COMMAND ${CMAKE_COMMAND} -DIN=${GANGUE_GRAIN_MODEL}
          -DOUT=${CMAKE_CURRENT_BINARY_DIR}/grain_model_data.cpp
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_model.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/embed_model.cmake ${GANGUE_GRAIN_MODEL_DEP}
  COMMENT "Embedding the packed-bed grain classifier")
set_source_files_properties(${CMAKE_CURRENT_BINARY_DIR}/grain_model_data.cpp
                            PROPERTIES COMPILE_OPTIONS "-Wno-overlength-strings")
add_library(gangue::shape ALIAS shape)
target_include_directories(shape PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(shape PUBLIC cxx_std_20)
# core (the shape classes, the library record) and Eigen appear in the public headers
# (ShapeClass, Outline); OpenCV and FFTW stay inside.
target_link_libraries(shape
  PUBLIC gangue::core Eigen3::Eigen
  PRIVATE gangue_warnings opencv_core opencv_imgproc opencv_imgcodecs opencv_ml PkgConfig::FFTW
          nlohmann_json::nlohmann_json)
