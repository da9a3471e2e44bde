# shape: photographs -> outlines -> descriptors -> classes -> statistics (OpenCV, FFTW).
add_library(shape INTERFACE)
add_library(gangue::shape ALIAS shape)
target_include_directories(shape INTERFACE ${PROJECT_SOURCE_DIR})
