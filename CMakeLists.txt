cmake_minimum_required(VERSION 3.25)
project(posebench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

option(POSEBENCH_WERROR "Treat warnings as errors" OFF)
option(POSEBENCH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(POSEBENCH_FUZZ "Build the libFuzzer targets (tests/fuzz/; clang), everything with ASan + UBSan" OFF)
option(POSEBENCH_TSAN "Build with ThreadSanitizer (the parallel paths; docs/testing.md)" OFF)
option(POSEBENCH_BUILD_TESTS "Build tests" ON)
option(POSEBENCH_BUILD_BENCH "Build benchmarks" ON)
option(POSEBENCH_BUILD_PYTHON
  "Build the Python module (python/; off by itself when Python3 Development + NumPy or pybind11 are missing)"
  ON)

# One version: project() above, core/version.h (posebench::kVersion, `posebench --version`, every
# results file), the package config, CHANGELOG.md.
file(STRINGS core/version.h posebench_version_line REGEX "kVersion = \"[^\"]*\"")
if(NOT posebench_version_line MATCHES "\"${PROJECT_VERSION}\"")
  message(FATAL_ERROR "core/version.h (${posebench_version_line}) differs from project() "
                      "VERSION ${PROJECT_VERSION}")
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(PosebenchDependencies)
include(PosebenchTargets)
include(PosebenchInstall)
posebench_install_interface(posebench_opencv opencv)
posebench_install_interface(posebench_opencv_dnn opencv_dnn)

if(POSEBENCH_BUILD_TESTS)
  enable_testing()
endif()

# Dependencies point one way (docs/architecture.md has the picture, checked by architecture_test).
add_subdirectory(core)
add_subdirectory(metrics)
add_subdirectory(loaders)
add_subdirectory(eval)
add_subdirectory(nets)
add_subdirectory(features)
add_subdirectory(gate)
add_subdirectory(baselines)
add_subdirectory(synth)
add_subdirectory(reports)
add_subdirectory(tools)
if(POSEBENCH_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(POSEBENCH_BUILD_TESTS OR POSEBENCH_BUILD_BENCH)
  add_subdirectory(tests/support)
endif()
if(POSEBENCH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(POSEBENCH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

posebench_install_package()
posebench_write_architecture_links()
# docs/architecture.md's module table against the targets and their links (e2e: the Release tree
# only, the one that builds every target, the Python module included).
if(POSEBENCH_BUILD_TESTS)
  # Targets the doc lists that this build leaves out by choice (the Python module without
  # Python): their rows are not checked.
  set(posebench_absent_optional "")
  foreach(optional posebench_python posebench_python_vision)
    if(NOT TARGET ${optional})
      list(APPEND posebench_absent_optional ${optional})
    endif()
  endforeach()
  add_test(NAME architecture_test
    COMMAND ${CMAKE_COMMAND} "-DOPTIONAL_ABSENT=${posebench_absent_optional}"
      -DLINKS=${PROJECT_BINARY_DIR}/architecture_links.txt
      -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md
      -P ${PROJECT_SOURCE_DIR}/tests/architecture/check_architecture.cmake)
  set_tests_properties(architecture_test PROPERTIES LABELS e2e)
  # posebench (and the Python module's light part) load no OpenCV, image codec or HDF5 library.
  set(posebench_start_files $<TARGET_FILE:posebench>)
  if(TARGET posebench_python)
    list(APPEND posebench_start_files $<TARGET_FILE:posebench_python>)
  endif()
  add_test(NAME start_libraries_test
    COMMAND ${CMAKE_COMMAND} "-DFILES=${posebench_start_files}"
      -P ${PROJECT_SOURCE_DIR}/tests/architecture/check_start_libraries.cmake)
  set_tests_properties(start_libraries_test PROPERTIES LABELS e2e)
endif()
# The installed package, used by a consumer project (tests/package/): installs this build tree
# into a temporary prefix, builds and runs tests/package/consumer.cc against it.
if(POSEBENCH_BUILD_TESTS)
  set(posebench_package_python "")
  if(TARGET posebench_python)
    set(posebench_package_python ${Python3_EXECUTABLE})
  endif()
  add_test(NAME package_install_test
    COMMAND ${CMAKE_COMMAND} -DBUILD_DIR=${PROJECT_BINARY_DIR}
      -DSOURCE_DIR=${PROJECT_SOURCE_DIR}/tests/package
      -DWORK_DIR=${PROJECT_BINARY_DIR}/package_test -DCXX=${CMAKE_CXX_COMPILER}
      -DDATA=${POSEBENCH_TEST_DATA} -DPYTHON=${posebench_package_python}
      -DPYTHON_DIR=${POSEBENCH_PYTHON_INSTALL_DIR} "-DLAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER}"
      -P ${PROJECT_SOURCE_DIR}/tests/package/run_package_test.cmake)
  set_tests_properties(package_install_test PROPERTIES LABELS e2e)
endif()
