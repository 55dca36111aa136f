# The package test (CTest: package_install_test): installs the built tree into a temporary prefix,
# builds tests/package/ against it with find_package(posebench), runs it, and checks the
# pkg-config file and the installed Python module.
# -D: BUILD_DIR, SOURCE_DIR (tests/package), WORK_DIR, CXX, DATA, PYTHON (may be empty),
#     PYTHON_DIR (the module's folder under the prefix), LAUNCHER (may be empty)
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message("${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${err}")
  endif()
  set(run_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${WORK_DIR})
set(prefix ${WORK_DIR}/prefix)
run(${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
# The exported targets carry no path of this machine's libraries (the config finds OpenCV on the
# consumer's machine; docs/install.md).
file(GLOB_RECURSE exported ${prefix}/*posebenchTargets*.cmake)
foreach(f IN LISTS exported)
  file(READ ${f} text)
  if(text MATCHES "(/[^ \";]*libopencv[^ \";]*)" OR text MATCHES "(/usr/include[^ \";]*)")
    message(FATAL_ERROR "${f} exports a path of the build machine: ${CMAKE_MATCH_1}")
  endif()
endforeach()
set(launcher "")
if(LAUNCHER)
  set(launcher -DCMAKE_CXX_COMPILER_LAUNCHER=${LAUNCHER})
endif()
run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/build -DCMAKE_BUILD_TYPE=Release
  -DCMAKE_PREFIX_PATH=${prefix} -DCMAKE_CXX_COMPILER=${CXX} ${launcher})
run(${CMAKE_COMMAND} --build ${WORK_DIR}/build)
set(models ${DATA}/ycbv/models)
if(EXISTS ${models}/002_master_chef_can/points.xyz)
  run(${WORK_DIR}/build/consumer ${WORK_DIR}/synth ${models})
else()
  message("POSEBENCH_DATA (${DATA}) has no ycbv/models: the real-model ADD-S part is skipped")
  run(${WORK_DIR}/build/consumer ${WORK_DIR}/synth)
endif()

file(GLOB pc_file ${prefix}/*/pkgconfig/posebench.pc ${prefix}/*/*/pkgconfig/posebench.pc)
if(NOT pc_file)
  message(FATAL_ERROR "no posebench.pc under ${prefix}")
endif()
get_filename_component(pc_dir ${pc_file} DIRECTORY)
run(${CMAKE_COMMAND} -E env PKG_CONFIG_PATH=${pc_dir} pkg-config --cflags --libs posebench)
# The prefix is relative to the .pc file's folder: the include folder must be the installed one.
if(NOT run_output MATCHES "-lposebench_core" OR NOT run_output MATCHES "-I([^ ]*/include/posebench)")
  message(FATAL_ERROR "pkg-config posebench: unexpected flags: ${run_output}")
endif()
if(NOT EXISTS "${CMAKE_MATCH_1}/metrics/model_index.h")
  message(FATAL_ERROR "pkg-config posebench: ${CMAKE_MATCH_1} holds no metrics/model_index.h")
endif()

if(PYTHON)
  run(${CMAKE_COMMAND} -E env PYTHONPATH=${prefix}/${PYTHON_DIR} ${PYTHON} -c
    "print('python module', __import__('posebench').__version__, __import__('posebench').__file__)")
  if(NOT run_output MATCHES "${prefix}")
    message(FATAL_ERROR "the installed Python module was not the one imported: ${run_output}")
  endif()
endif()
