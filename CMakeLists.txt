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
option(SM_BUILD_APP "Build the desktop app scenemark-app (wxWidgets 3.2, OpenGL 3.3)" ON)
option(SM_BUILD_PYTHON "Build the Python module scenemark (pybind11, python/; docs/python.md)" ON)
option(SM_BUILD_FUZZERS "Build the libFuzzer targets under tests/fuzz (Clang only; instruments our libraries)" OFF)
option(SM_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer (CI's second build, scripts/sanitize.sh)" OFF)

# Fuzzing (scripts/fuzz.sh): libFuzzer coverage, ASan and UBSan on our libraries, so that the
# fuzz targets see into model, ops and format. UBSan findings abort, as ASan's do.
if(SM_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SM_BUILD_FUZZERS needs Clang (libFuzzer), not ${CMAKE_CXX_COMPILER_ID}: configure with CC=clang CXX=clang++")
  endif()
  if(NOT SM_BUILD_TESTS)
    message(FATAL_ERROR "SM_BUILD_FUZZERS needs SM_BUILD_TESTS (the fuzz targets live in tests/fuzz)")
  endif()
  set(SM_SANITIZE_COMPILE_OPTIONS -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                                  -fno-omit-frame-pointer)
endif()

# The suite under ASan + UBSan (scripts/sanitize.sh, .ci/run): every target, dependencies' headers
# included; any UBSan finding aborts the test that met it, as ASan's do.
if(SM_SANITIZE)
  if(SM_BUILD_FUZZERS)
    message(FATAL_ERROR "SM_SANITIZE and SM_BUILD_FUZZERS are two builds: the fuzzers instrument themselves")
  endif()
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(SM_SANITIZED=1)
endif()

include(cmake/toolchain_speedups.cmake)
include(cmake/dependencies.cmake)
include(cmake/warnings.cmake)

# One library per folder; the links below are the dependency graph of DESIGN.md, nothing more.
add_subdirectory(algorithms)
add_subdirectory(model)
add_subdirectory(ops)
add_subdirectory(format)
add_subdirectory(dataset)  # whole datasets as batch work: format → dataset → cli (spec/dataset.md)
add_subdirectory(cli)
if(SM_BUILD_PYTHON)
  # The module is a shared object, so the libraries it links are compiled position-independent;
  # -fno-semantic-interposition keeps calls within them as direct (and inlinable) as in the
  # executables' default PIE code.
  foreach(lib sm_algorithms sm_model sm_ops sm_format)
    set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_options(${lib} PRIVATE -fno-semantic-interposition)
  endforeach()
  add_subdirectory(python)  # bindings: ops, format → the scenemark Python module
endif()
if(SM_BUILD_APP)
  add_subdirectory(app)
endif()

if(SM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()

if(SM_BUILD_FUZZERS)
  # Every executable that links an instrumented library gets the sanitizer runtimes through it;
  # the fuzz executables add libFuzzer's main (tests/fuzz/CMakeLists.txt).
  foreach(lib sm_model sm_ops sm_format sm_algorithms sm_test_support)
    get_target_property(type ${lib} TYPE)
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      target_compile_options(${lib} PRIVATE ${SM_SANITIZE_COMPILE_OPTIONS})
      target_link_options(${lib} INTERFACE -fsanitize=address,undefined)
    endif()
  endforeach()
endif()
