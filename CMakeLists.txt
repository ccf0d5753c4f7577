cmake_minimum_required(VERSION 3.25)
project(scenemark VERSION 0.1.0 LANGUAGES C CXX)  # C: CapnProto's config probes libatomic with the C compiler

# Release unless the caller asks otherwise: the benchmarks and the demo are meaningless at -O0.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SM_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (CI turns this on)" OFF)
option(SM_BUILD_TESTS "Build the doctest suite" ON)
option(SM_BUILD_BENCH "Build the benchmark programs under tests/bench" ON)

include(cmake/toolchain_speedups.cmake)
include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)

# One library per folder; the links below are the dependency graph of DESIGN.md, nothing more.
add_subdirectory(algorithms)
add_subdirectory(model)
add_subdirectory(ops)
add_subdirectory(format)
add_subdirectory(cli)

if(SM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
