cmake_minimum_required(VERSION 3.20)
project(gangue VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)

option(GANGUE_WITH_OPENMP "Parallelise the DEM core with OpenMP" ON)
option(GANGUE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(GANGUE_NATIVE "Optimise for the build machine (-march=native)" OFF)
option(GANGUE_FUZZ "Build the libFuzzer targets (clang)" OFF)

# Shared warning flags (pbrt-v4 style): every target links this.
add_library(gangue_warnings INTERFACE)
target_compile_options(gangue_warnings INTERFACE -Wall -Wextra -Wpedantic)
if(GANGUE_SANITIZE OR GANGUE_FUZZ)
  # Fuzzing instruments the libraries too (coverage + address/UB checks).
  target_compile_options(gangue_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
                         -fno-sanitize-recover=undefined)
  target_link_options(gangue_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(GANGUE_FUZZ)
  target_compile_options(gangue_warnings INTERFACE -fsanitize=fuzzer-no-link)
endif()
if(GANGUE_NATIVE)
  target_compile_options(gangue_warnings INTERFACE -march=native)
endif()

# Third-party dependencies: all Debian packages, installed by scripts/setup.sh.
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(CGAL REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(assimp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tomlplusplus REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW REQUIRED IMPORTED_TARGET fftw3)
# PLplot (C++ API, cairo drivers) draws the compression plots as PNG and SVG.
pkg_check_modules(PLPLOT REQUIRED IMPORTED_TARGET plplot-c++)
if(GANGUE_WITH_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
endif()
if(NOT TARGET Eigen3::Eigen)
  # CGAL's FindEigen3 module may shadow Eigen's config: make the target ourselves.
  add_library(Eigen3::Eigen INTERFACE IMPORTED)
  set_target_properties(Eigen3::Eigen PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${EIGEN3_INCLUDE_DIR}")
endif()

# Layers, lowest first: core -> shape -> clump -> dem -> pipelines (STYLE.md section 1);
# dem does not link core.
add_subdirectory(core)
add_subdirectory(shape)
add_subdirectory(clump)
add_subdirectory(dem)
add_subdirectory(pipelines)

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  # Our own switch: some dependency configs set BUILD_TESTING OFF in the cache.
  option(GANGUE_BUILD_TESTS "Build the GoogleTest suites" ON)
  if(GANGUE_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
  endif()
  # The benchmark programs: CI's sanitizer build turns them off (no test runs them).
  option(GANGUE_BUILD_BENCH "Build the bench/ programs" ON)
  if(GANGUE_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
  if(GANGUE_FUZZ)
    add_subdirectory(tests/fuzz)
  endif()
endif()
