# shape: photographs -> outlines -> descriptors -> classes -> statistics (OpenCV, FFTW).
add_library(shape
  image.cpp
  contour.cpp
  segment.cpp
  scale.cpp
  fourier_descriptors.cpp
  indices.cpp
  measure.cpp
  classify.cpp
  library.cpp
  overlay.cpp
  synthetic.cpp
  bed.cpp
  photo_pipeline.cpp
)
add_library(gangue::shape ALIAS shape)
target_include_directories(shape PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_features(shape PUBLIC cxx_std_20)
# Eigen appears in the public headers (Outline); OpenCV, FFTW and JSON stay inside.
target_link_libraries(shape
  PUBLIC Eigen3::Eigen
  PRIVATE gangue_warnings opencv_core opencv_imgproc opencv_imgcodecs PkgConfig::FFTW
          nlohmann_json::nlohmann_json)
