# One test binary; every case is its own ctest entry, labelled by the folder it lives in.
set(test_globs "${CMAKE_CURRENT_SOURCE_DIR}/support/*.cpp")
foreach(module IN LISTS SINEW_MODULES)
  list(APPEND test_globs "${CMAKE_CURRENT_SOURCE_DIR}/unit/${module}/*.cpp")
endforeach()
if("simulation" IN_LIST SINEW_MODULES)
  list(APPEND test_globs "${CMAKE_CURRENT_SOURCE_DIR}/integration/*.cpp")
endif()
if(TARGET sinew_distributed)
  list(APPEND test_globs "${CMAKE_CURRENT_SOURCE_DIR}/unit/distributed/*.cpp")
endif()
file(GLOB_RECURSE SINEW_TEST_SOURCES CONFIGURE_DEPENDS ${test_globs})

add_executable(sinew_tests ${SINEW_TEST_SOURCES})
target_link_libraries(sinew_tests PRIVATE sinew::sinew GTest::gtest GTest::gtest_main sinew_warnings)
if(TARGET sinew_verification)
  target_link_libraries(sinew_tests PRIVATE sinew_verification)
endif()
target_include_directories(sinew_tests PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
target_compile_definitions(sinew_tests PRIVATE
  SINEW_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  SINEW_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  # Real meshes live beside the checkout; tests that need them skip when it is absent.
  SINEW_SHARED_MESHES_DIR="${PROJECT_SOURCE_DIR}/../shared/meshes"
  SINEW_CLI_PATH="$<$<TARGET_EXISTS:sinew_cli>:$<TARGET_FILE:sinew_cli>>")
if(TARGET sinew_cli)
  add_dependencies(sinew_tests sinew_cli)
endif()
# The distributed module's tests (only when it is built) launch two ranks with the MPI that
# PETSc was found with.
if(TARGET sinew_distributed)
  target_link_libraries(sinew_tests PRIVATE sinew_distributed)
  set_property(SOURCE unit/distributed/mpirun.cpp APPEND PROPERTY COMPILE_DEFINITIONS
               SINEW_MPIEXEC="${MPIEXEC_EXECUTABLE}")
endif()

# The third-party headers nearly every test source includes take about 4.5 s to parse at -O3,
# a third of a typical test source's compile: parse them once for the target.
target_precompile_headers(sinew_tests PRIVATE <gtest/gtest.h> <gmock/gmock.h> <Eigen/Core> <Eigen/SparseCore>
                          <nlohmann/json.hpp> <fmt/format.h> <filesystem> <map> <string> <vector>)
# GCC 12 inlines std::string's copy into run_process.cpp's argument vectors and then reports a
# false -Warray-bounds there when the headers come precompiled (GCC bug 105651's family).
set_source_files_properties(support/run_process.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

include(GoogleTest)
gtest_discover_tests(sinew_tests DISCOVERY_TIMEOUT 120 PROPERTIES LABELS unit)

# ctest -j starts the costliest tests first, but a fresh clone has no timings yet: without this
# the kill test (the longest by far, 4 minutes under the sanitizers) may start last and run alone.
# Read by ctest after the discovered tests are defined.
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/test_costs.cmake)
