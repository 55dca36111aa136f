# Every dependency is a Debian 12 package (scripts/install-deps lists them).
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(assimp REQUIRED)
# SHA-256 for data_manifest.txt (posebench verify): libcrypto's EVP digest API (libssl-dev).
find_package(OpenSSL REQUIRED)
find_package(OpenMP REQUIRED COMPONENTS CXX)
# zlib (zlib1g-dev): the MAT v5 reader inflates and MatWriter deflates with it (loaders/mat/; no
# MAT library: docs/performance.md, "MAT reading: one reader").
find_package(ZLIB REQUIRED)

# nanoflann is header-only; Debian ships no CMake config for it.
find_path(NANOFLANN_INCLUDE_DIR nanoflann.hpp REQUIRED)
add_library(posebench_nanoflann INTERFACE)
target_include_directories(posebench_nanoflann SYSTEM INTERFACE ${NANOFLANN_INCLUDE_DIR})

# Only three OpenCV modules are needed (Debian's libopencv-{core,imgproc,imgcodecs}-dev ship
# no CMake config of their own, the full libopencv-dev pulls in ~1 GB).
find_path(OPENCV_INCLUDE_DIR opencv2/core.hpp PATH_SUFFIXES opencv4 REQUIRED)
add_library(posebench_opencv INTERFACE)
# Their paths are this machine's: BUILD_INTERFACE only, so the installed package carries none of
# them; its config finds the same libraries on the consumer's machine (posebenchConfig.cmake.in).
target_include_directories(posebench_opencv SYSTEM INTERFACE
  $<BUILD_INTERFACE:${OPENCV_INCLUDE_DIR}>)
foreach(module core imgproc imgcodecs)
  find_library(OPENCV_${module}_LIBRARY opencv_${module} REQUIRED)
  target_link_libraries(posebench_opencv INTERFACE $<BUILD_INTERFACE:${OPENCV_${module}_LIBRARY}>)
endforeach()

# GoogleTest: the tests, and the testing library (tests/support/) the benchmarks link too.
# OpenCV's dnn module (libopencv-dnn-dev): only features/ (the ONNX backbones) links it.
find_library(OPENCV_dnn_LIBRARY opencv_dnn REQUIRED)
add_library(posebench_opencv_dnn INTERFACE)
target_link_libraries(posebench_opencv_dnn INTERFACE posebench_opencv
  $<BUILD_INTERFACE:${OPENCV_dnn_LIBRARY}>)

if(POSEBENCH_BUILD_TESTS OR POSEBENCH_BUILD_BENCH)
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()
if(POSEBENCH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
