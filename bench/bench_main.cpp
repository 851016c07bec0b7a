/// @file
/// sinew_bench: Sinew's benchmark suite (bench/README.md). Besides Google Benchmark's own
/// flags (--benchmark_filter, --benchmark_repetitions, --benchmark_format=json, ...) it takes
///   --smoke         the smallest box only, one iteration each (what the ctest entries run)
///   --large         add the ~1M-tet box (assembly and CG-based benchmarks only)
///   --meshes=DIR    where the real meshes are (default: ../shared/meshes beside the checkout)
///   --steps=N       timed steps of the dynamic scene (default 6)
///   --wait-quiet=S  before each benchmark, wait up to S seconds for other processes to leave
///                   the CPUs (the machine is shared); --wait-budget=S caps the total (900)
/// and prints, before anything runs, which BLAS CHOLMOD uses and with how many threads.

#include <sinew/common/parallel.hpp>

#include <benchmark/benchmark.h>
#include <fmt/format.h>
#include <sched.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <string>
#include <thread>
#include <vector>

#include "bench_support.hpp"
#include "blas_info.hpp"

int main(int argc, char** argv)
{
    using namespace sinew::bench;
    Options& o = options();
    // The CPUs this process may run on (a container or taskset may allow fewer than exist).
    cpu_set_t cpus;
    CPU_ZERO(&cpus);
    o.max_threads = sched_getaffinity(0, sizeof cpus, &cpus) == 0
                        ? CPU_COUNT(&cpus)
                        : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    std::string probe;
    // Our flags out, Google Benchmark's left for benchmark::Initialize.
    std::vector<char*> rest = {argv[0]};
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--smoke")
            o.smoke = true;
        else if (arg == "--large")
            o.large = true;
        else if (arg.rfind("--meshes=", 0) == 0)
            o.meshes_dir = arg.substr(9);
        else if (arg.rfind("--steps=", 0) == 0)
            o.dynamic_steps = std::max(1, std::stoi(arg.substr(8)));
        else if (arg.rfind("--wait-quiet=", 0) == 0)
            o.wait_quiet = std::max(0.0, std::stod(arg.substr(13)));
        else if (arg.rfind("--wait-budget=", 0) == 0)
            o.wait_budget = std::max(0.0, std::stod(arg.substr(14)));
        else if (arg.rfind("--memory-probe=", 0) == 0)
            probe = arg.substr(15);
        else
            rest.push_back(argv[i]);
    }
    if (o.smoke) o.dynamic_steps = std::min(o.dynamic_steps, 2);
    if (!probe.empty()) return run_memory_probe(probe);

    int rest_count = static_cast<int>(rest.size());
    benchmark::Initialize(&rest_count, rest.data());
    if (benchmark::ReportUnrecognizedArguments(rest_count, rest.data())) return 2;

    const BlasInfo blas = blas_info();
    std::string why_no_real_meshes;
    real_cases(&why_no_real_meshes);
    const std::string blas_line = describe(blas);
    std::fprintf(stderr, "BLAS: %s\n", blas_line.c_str());
    std::fprintf(stderr, "threads: %d (Sinew's element loops and OpenBLAS)\n", o.max_threads);
    if (!why_no_real_meshes.empty())
        std::fprintf(stderr, "real meshes: %s\n", why_no_real_meshes.c_str());
    benchmark::AddCustomContext("blas", blas_line);
    benchmark::AddCustomContext("blas_library", blas.dgemm_library);
    benchmark::AddCustomContext("blas_threads", std::to_string(blas.blas_threads));
    benchmark::AddCustomContext("openblas_config", blas.openblas_config);
    benchmark::AddCustomContext("cholmod_version", blas.cholmod_version);
    benchmark::AddCustomContext("sinew_threads", std::to_string(o.max_threads));
    benchmark::AddCustomContext("real_meshes", why_no_real_meshes.empty()
                                                   ? o.meshes_dir.string()
                                                   : "skipped: " + why_no_real_meshes);
    benchmark::AddCustomContext("mode", o.smoke ? "smoke" : (o.large ? "large" : "default"));
    benchmark::AddCustomContext("dynamic_steps", std::to_string(o.dynamic_steps));

    register_material_benchmarks();
    register_assembly_benchmarks();
    register_linear_solver_benchmarks();
    register_newton_benchmarks();
    register_time_integration_benchmarks();
    benchmark::RunSpecifiedBenchmarks();
    benchmark::Shutdown();
    if (failed_benchmarks() > 0) {
        std::fprintf(stderr, "sinew_bench: %d benchmark(s) failed (see their error messages)\n",
                     failed_benchmarks());
        return 1;
    }
    return 0;
}
