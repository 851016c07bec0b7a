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
option(SINEW_BUILD_APP "Build the sinew command-line program" ON)
option(SINEW_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)
option(SINEW_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)

set(SINEW_ALL_MODULES common mesh fem materials energies optimization time_integration scene output
    simulation)
# Building a subset (e.g. -DSINEW_MODULES="common;mesh") compiles just those modules and their
# unit tests: handy while one module is under construction.
set(SINEW_MODULES "${SINEW_ALL_MODULES}" CACHE STRING "Modules to build (default: all)")

list(APPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake")
include(SinewWarnings)
include(SinewDependencies)

# The CLI and test binaries land at a stable place: <build>/bin.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")

add_subdirectory(src/sinew)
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
