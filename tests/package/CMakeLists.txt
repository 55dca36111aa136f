# A tiny consumer of the installed C++ package (docs/install.md), built by the package test
# (tests/package/run_package_test.cmake) against a temporary prefix.
cmake_minimum_required(VERSION 3.25)
project(posebench_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(posebench 0.1 CONFIG REQUIRED)
add_executable(consumer consumer.cc)
target_link_libraries(consumer PRIVATE posebench::synth posebench::eval posebench::metrics
  posebench::loaders posebench::core)
