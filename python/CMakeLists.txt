# The Python module `posebench` (docs/python.md): pybind11 bindings of metrics/, eval/, gate/,
# synth/ and baselines/ over numpy arrays. Built when Python3 (Interpreter, Development.Module,
# NumPy) and pybind11 (Debian: python3-dev, python3-numpy, pybind11-dev) are found; importable from
# the build tree with PYTHONPATH=<build>/python; `cmake --install` puts it into
# POSEBENCH_PYTHON_INSTALL_DIR under the prefix.
# The first python3 on PATH may lack numpy (pyenv, a virtualenv) while the system one has it:
# unless Python3_EXECUTABLE is given, take the first of them that imports numpy.
if(NOT DEFINED Python3_EXECUTABLE AND NOT DEFINED CACHE{Python3_EXECUTABLE})
  find_program(posebench_path_python3 python3 NO_CACHE)
  foreach(candidate ${posebench_path_python3} /usr/bin/python3)
    execute_process(COMMAND ${candidate} -c "import numpy"
      RESULT_VARIABLE posebench_no_numpy OUTPUT_QUIET ERROR_QUIET)
    if(posebench_no_numpy EQUAL 0)
      set(Python3_EXECUTABLE ${candidate} CACHE FILEPATH "Python interpreter of the posebench module")
      break()
    endif()
  endforeach()
endif()
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "Python module posebench: not built, its tests are not registered (needs "
                 "python3-dev, python3-numpy and pybind11-dev: scripts/install-deps)")
  return()
endif()
message(STATUS "Python module posebench: built for ${Python3_EXECUTABLE} "
               "(${Python3_VERSION}, numpy ${Python3_NumPy_VERSION})")

# NO_EXTRAS: no link-time optimisation (a longer link; the time is spent in the libraries,
# which are not LTO-built).
# Two extension modules: posebench (metrics, results, evaluate, gate, Dataset; no OpenCV, so
# `import posebench` is fast) and _posebench_vision (synth, predictors, predict), which posebench
# imports on the first use of one of those names (module.cc).
pybind11_add_module(posebench_python MODULE NO_EXTRAS
  module.cc json_bridge.cc inputs.cc arrays.cc models.cc estimate_arrays.cc metrics_bindings.cc
  bop_bindings.cc renderer_bindings.cc
  results_bindings.cc paired_bindings.cc data_bindings.cc)
set_target_properties(posebench_python PROPERTIES OUTPUT_NAME posebench
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(posebench_python PRIVATE ${POSEBENCH_WARNINGS})
posebench_architecture_target(posebench_python)
target_link_libraries(posebench_python PRIVATE posebench_gate posebench_eval posebench_loaders
  posebench_metrics posebench_core nlohmann_json::nlohmann_json fmt::fmt)

pybind11_add_module(posebench_python_vision MODULE NO_EXTRAS
  vision_module.cc vision_bindings.cc json_bridge.cc inputs.cc estimate_arrays.cc)
set_target_properties(posebench_python_vision PROPERTIES OUTPUT_NAME _posebench_vision
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
target_compile_options(posebench_python_vision PRIVATE ${POSEBENCH_WARNINGS})
posebench_architecture_target(posebench_python_vision)
target_link_libraries(posebench_python_vision PRIVATE posebench_synth posebench_baselines
  posebench_loaders posebench_loaders_images posebench_core fmt::fmt)
add_dependencies(posebench_python posebench_python_vision)

# Debian's interpreter reads <prefix>/lib/python3.X/dist-packages for the prefix /usr/local;
# other builds read lib/python3.X/site-packages.
set(posebench_python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
if(Python3_SITEARCH MATCHES "dist-packages")
  set(posebench_python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
endif()
set(POSEBENCH_PYTHON_INSTALL_DIR "${posebench_python_dir}" CACHE STRING
  "where cmake --install puts the Python module, relative to the prefix")
install(TARGETS posebench_python posebench_python_vision LIBRARY DESTINATION ${POSEBENCH_PYTHON_INSTALL_DIR})

if(NOT POSEBENCH_BUILD_TESTS)
  return()
endif()
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest"
  RESULT_VARIABLE posebench_no_pytest OUTPUT_QUIET ERROR_QUIET)
if(posebench_no_pytest)
  message(STATUS "Python module posebench: pytest not found for ${Python3_EXECUTABLE}, its "
                 "tests are not registered (python3-pytest: scripts/install-deps)")
  return()
endif()
# One CTest test per pytest file, so that ctest -j runs them side by side.
foreach(test_file metrics_test results_test evaluate_test bootstrap_test inputs_test docs_test
    converter_test bop_test)
  add_test(NAME python_${test_file}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/${test_file}.py)
  set_tests_properties(python_${test_file} PROPERTIES LABELS e2e
    ENVIRONMENT "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};PYTHONDONTWRITEBYTECODE=1;POSEBENCH_BIN=$<TARGET_FILE:posebench>;POSEBENCH_DATA=${POSEBENCH_TEST_DATA}")
endforeach()
