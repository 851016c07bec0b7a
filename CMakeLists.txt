cmake_minimum_required(VERSION 3.22)
project(sinew VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Nonlinear heterogeneous soft-solid FEM with Backward Euler as optimization")

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Tests and benchmarks are on only when Sinew is the top-level project.
string(COMPARE EQUAL "${CMAKE_SOURCE_DIR}" "${PROJECT_SOURCE_DIR}" SINEW_TOP_LEVEL)
option(SINEW_BUILD_TESTS "Build the test suite" ${SINEW_TOP_LEVEL})
option(SINEW_BUILD_BENCHMARKS "Build the benchmark suite (bench/, Google Benchmark)" ${SINEW_TOP_LEVEL})
option(SINEW_BUILD_APP "Build the sinew command-line program" ON)
option(SINEW_BUILD_PYTHON "Build the Python module (python/) when pybind11 and python3's headers are found" ON)
option(SINEW_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(SINEW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SINEW_BUILD_FUZZERS "Build the libFuzzer targets of fuzz/ (clang; see fuzz/README.md)" OFF)
if(SINEW_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "SINEW_BUILD_FUZZERS needs clang: configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  # Everything, the library included, is instrumented for coverage and sanitized; any UBSan
  # report aborts, so the fuzzer keeps it as a crash.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(SINEW_ALL_MODULES common mesh fem materials energies contact optimization time_integration scene output
    simulation render fitting)
# Building a subset (e.g. -DSINEW_MODULES="common;mesh") compiles just those modules and their
# unit tests: handy while one module is under construction.
# The simulation module uses every other one, so a list naming it means all of them.
set(SINEW_MODULES "all" CACHE STRING "Modules to build: 'all' or a list")
if(SINEW_MODULES STREQUAL "all" OR "simulation" IN_LIST SINEW_MODULES)
  set(SINEW_MODULES ${SINEW_ALL_MODULES})
endif()

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(SinewWarnings)
include(SinewDependencies)

# The CLI and test binaries land at a stable place: <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

add_subdirectory(src/sinew)
if(SINEW_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()
if(SINEW_BUILD_APP AND "simulation" IN_LIST SINEW_MODULES)
  add_subdirectory(app)
endif()
if("simulation" IN_LIST SINEW_MODULES)
  add_subdirectory(verification)
endif()
if(SINEW_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
# After tests: the Python module registers its pytest files in the same ctest suite.
if(SINEW_PYTHON_FOUND AND "simulation" IN_LIST SINEW_MODULES)
  add_subdirectory(python)
endif()
# After tests: the benchmarks register their smoke runs in the same ctest suite.
if(SINEW_BUILD_BENCHMARKS AND "simulation" IN_LIST SINEW_MODULES)
  add_subdirectory(bench)
endif()
