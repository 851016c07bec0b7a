# The benchmark suite: one binary, one source file per module benchmarked (bench/README.md).
# `bench/run.sh` builds it in Release into build-bench/, runs it and prints the table.
add_executable(sinew_bench
  bench_main.cpp
  bench_support.cpp
  bench_materials.cpp
  bench_assembly.cpp
  bench_linear_solvers.cpp
  bench_newton.cpp
  bench_time_integration.cpp
  naive_newton.cpp
  blas_info.cpp)
# CHOLMOD directly only for the factor statistics (nonzeros, flops) of bench_linear_solvers.cpp;
# every timing goes through the library's own solver objects. dl for blas_info.cpp's dladdr.
target_link_libraries(sinew_bench PRIVATE sinew::sinew CHOLMOD::CHOLMOD benchmark::benchmark
                                          ${CMAKE_DL_LIBS} sinew_warnings)
target_compile_definitions(sinew_bench PRIVATE
  # Real meshes live beside the checkout; the suite skips them, saying so, when it is absent.
  SINEW_SHARED_MESHES_DIR="${PROJECT_SOURCE_DIR}/../shared/meshes")

# Smoke runs, so the benchmarks never rot: each module's benchmarks once, on the smallest mesh,
# one iteration each. No timing is checked.
if(SINEW_BUILD_TESTS)
  foreach(module materials assembly linear_solvers newton time_integration)
    add_test(NAME bench_smoke_${module}
             COMMAND sinew_bench --smoke --benchmark_filter=^${module}/ --benchmark_min_time=0.001)
    set_tests_properties(bench_smoke_${module} PROPERTIES LABELS bench TIMEOUT 120)
  endforeach()
endif()

# The partitioners' interface sizes (docs/distributed.md), when the distributed module is built.
if(TARGET sinew_distributed)
  add_executable(sinew_partition_quality distributed/partition_quality.cpp)
  target_link_libraries(sinew_partition_quality PRIVATE sinew::sinew sinew_distributed sinew_warnings)
endif()
