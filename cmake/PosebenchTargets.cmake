# One helper per target kind: posebench_library, posebench_test, posebench_bench.

set(POSEBENCH_WARNINGS -Wall -Wextra -Wshadow -Wconversion -Wno-sign-conversion)
if(POSEBENCH_WERROR)
  list(APPEND POSEBENCH_WARNINGS -Werror)
endif()
if(POSEBENCH_FUZZ)
  # One clang tree for the fuzzers and the ASan + UBSan unit tests (scripts/ci-fuzz): every
  # library is compiled once with libFuzzer's coverage hooks (fuzzer-no-link, inert without the
  # libFuzzer main) and the sanitizers; only posebench_fuzz links libFuzzer itself.
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "POSEBENCH_FUZZ needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++-14")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
elseif(POSEBENCH_SANITIZE)
  # GCC 12 reports false -Wmaybe-uninitialized inside libstdc++ (std::regex, std::function) when
  # AddressSanitizer instruments it; the Release build keeps the warning as an error.
  list(APPEND POSEBENCH_WARNINGS -Wno-maybe-uninitialized)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()
if(POSEBENCH_TSAN)
  if(POSEBENCH_SANITIZE)
    message(FATAL_ERROR "POSEBENCH_TSAN and POSEBENCH_SANITIZE cannot be combined (ThreadSanitizer "
      "excludes AddressSanitizer): use two build folders")
  endif()
  # GCC 12 warns (-Wtsan) that ThreadSanitizer does not support std::atomic_thread_fence; none is
  # used here, libstdc++ headers trigger it. core/parallel.cc runs its loops on std::thread in
  # this build (libgomp is not instrumented; core/CMakeLists.txt, docs/testing.md).
  list(APPEND POSEBENCH_WARNINGS -Wno-maybe-uninitialized -Wno-tsan)
  add_compile_options(-fsanitize=thread -fno-omit-frame-pointer)
  add_link_options(-fsanitize=thread)
endif()

# Test data locations: the environment wins; otherwise ../shared next to the source tree.
if(DEFINED ENV{POSEBENCH_DATA})
  set(POSEBENCH_TEST_DATA "$ENV{POSEBENCH_DATA}")
else()
  get_filename_component(POSEBENCH_TEST_DATA "${CMAKE_SOURCE_DIR}/../shared/data" ABSOLUTE)
endif()
if(DEFINED ENV{POSEBENCH_FIXTURES})
  set(POSEBENCH_TEST_FIXTURES "$ENV{POSEBENCH_FIXTURES}")
else()
  get_filename_component(POSEBENCH_TEST_FIXTURES "${CMAKE_SOURCE_DIR}/../shared/fixtures" ABSOLUTE)
endif()

# posebench_library(NAME SRCS a.cc b.cc DEPS dep1 dep2)
function(posebench_library name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_library(${name} STATIC ${ARG_SRCS})
  # Installed, the headers keep their paths ("metrics/model_index.h") under include/posebench.
  # Position-independent, so that the Python module (a shared object) links them.
  target_include_directories(${name} PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
                                            $<INSTALL_INTERFACE:include/posebench>)
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_compile_options(${name} PRIVATE ${POSEBENCH_WARNINGS})
  target_link_libraries(${name} PUBLIC ${ARG_DEPS})
  set_property(GLOBAL APPEND PROPERTY POSEBENCH_ARCHITECTURE_TARGETS ${name})
endfunction()

# The module picture of docs/architecture.md is checked against the targets (the test
# architecture_test, tests/architecture/check_architecture.cmake): every library target (and the
# interface ones named here, the binary and the Python module) with its direct links, written at
# generate time to <build>/architecture_links.txt as "target|link;link;...".
function(posebench_architecture_target name)
  set_property(GLOBAL APPEND PROPERTY POSEBENCH_ARCHITECTURE_TARGETS ${name})
endfunction()

function(posebench_write_architecture_links)
  get_property(targets GLOBAL PROPERTY POSEBENCH_ARCHITECTURE_TARGETS)
  list(SORT targets)
  set(content "")
  foreach(t IN LISTS targets)
    if(NOT TARGET ${t})
      continue()
    endif()
    get_target_property(type ${t} TYPE)
    if(type STREQUAL "INTERFACE_LIBRARY")
      string(APPEND content "${t}|$<TARGET_PROPERTY:${t},INTERFACE_LINK_LIBRARIES>\n")
    else()
      string(APPEND content "${t}|$<TARGET_PROPERTY:${t},LINK_LIBRARIES>\n")
    endif()
  endforeach()
  file(GENERATE OUTPUT ${PROJECT_BINARY_DIR}/architecture_links.txt CONTENT "${content}")
endfunction()

# `cmake --build . --target posebench_unit_tests` builds every unit-test binary and nothing else
# (the sanitizer run of scripts/test uses it).
if(NOT TARGET posebench_unit_tests)
  add_custom_target(posebench_unit_tests)
endif()

# `cmake --build . --target posebench_tsan_tests` builds the unit tests of the parallel paths
# (those declared with TSAN; the TSAN keyword below), for the ThreadSanitizer run of scripts/test.
if(NOT TARGET posebench_tsan_tests)
  add_custom_target(posebench_tsan_tests)
endif()

# posebench_test(NAME SRCS foo_test.cc DEPS lib [LABELS unit|e2e] [TSAN])
# TSAN: the test exercises a parallel path (evaluate, synth, predictors) and runs under
# ThreadSanitizer in CI (target posebench_tsan_tests).
function(posebench_test name)
  cmake_parse_arguments(ARG "TSAN" "" "SRCS;DEPS;LABELS" ${ARGN})
  if(NOT POSEBENCH_BUILD_TESTS)
    return()
  endif()
  add_executable(${name} ${ARG_SRCS})
  target_compile_options(${name} PRIVATE ${POSEBENCH_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} posebench_testing GTest::gtest GTest::gtest_main)
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(ARG_LABELS STREQUAL "unit")
    add_dependencies(posebench_unit_tests ${name})
  endif()
  # TSAN tests keep their `unit` label: gtest_discover_tests cannot take a list of labels, and
  # build-tsan/ builds only these tests, so `ctest -L unit` there runs exactly them (the tests
  # of binaries not built have no label).
  if(ARG_TSAN)
    add_dependencies(posebench_tsan_tests ${name})
  endif()
  gtest_discover_tests(${name}
    DISCOVERY_TIMEOUT 60
    PROPERTIES LABELS "${ARG_LABELS}"
    # gtest_discover_tests cannot pass a list here: the other locations are compiled in as
    # defaults (tests/support/test_data.cc, tests/support/cli_runner_testing.cc); the environment still overrides them.
    ENVIRONMENT "POSEBENCH_DATA=${POSEBENCH_TEST_DATA}")
endfunction()

# posebench_bench(NAME SRCS foo_bench.cc DEPS lib)
function(posebench_bench name)
  cmake_parse_arguments(ARG "" "" "SRCS;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SRCS})
  target_compile_options(${name} PRIVATE ${POSEBENCH_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS} posebench_testing benchmark::benchmark)
endfunction()
