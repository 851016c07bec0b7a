#pragma once
/// @file
/// What every benchmark file shares: the command-line options, the meshes the suite runs on
/// (generated boxes of about 1k, 10k, 100k and 1M tets, and real meshes from ../shared/meshes),
/// the body built on each (a clamped neo-Hookean beam under gravity) with a bent state to
/// evaluate at, thread control, and the registration of each module's benchmarks.

#include <sinew/common/parallel.hpp>
#include <sinew/scene/scene.hpp>
#include <sinew/simulation/model.hpp>
#include <sinew/time_integration/incremental_potential.hpp>

#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sinew::bench {

/// What the command line asked for (bench_main.cpp parses it).
struct Options {
    bool smoke = false;  ///< smallest box only, one iteration per benchmark (the ctest entries)
    bool large = false;  ///< add the ~1M-tet box (assembly and CG-based runs only)
    std::filesystem::path meshes_dir = SINEW_SHARED_MESHES_DIR;  ///< real meshes
    int max_threads = 1;    ///< the hardware's threads: the default for every benchmark
    int dynamic_steps = 6;  ///< timed steps of the dynamic cantilever (after one warm-up step)
    double wait_quiet = 0;     ///< seconds to wait, before a benchmark, for a quiet machine
    double wait_budget = 900;  ///< seconds of such waiting in the whole run
};

/// The options of this run (set once in main before registration).
Options& options();

/// A mesh the suite runs on: a generated box or a real mesh file.
struct MeshCase {
    std::string name;             ///< "box_10k", "bunny", ...
    Vec3i cells = Vec3i::Zero();  ///< box: cells along x, y, z (6 tets each)
    std::filesystem::path file;   ///< real mesh: the file (empty for boxes)
    /// False where a direct factorization is out of reach on this machine (the 1M box): only
    /// assembly and CG-based benchmarks run there.
    bool direct = true;
    /// Tets, known before loading (real meshes: ../shared/meshes/README.md), to size
    /// iteration counts at registration.
    int tets = 0;

    bool is_box() const { return file.empty(); }
};

/// Every mesh the suite knows, whatever the options (the memory probe looks names up here).
const std::vector<MeshCase>& known_cases();
/// The boxes this run uses: 1k only in smoke mode; 1k, 10k, 100k; plus 1M with --large.
std::vector<MeshCase> box_cases();
/// The real meshes this run uses: none in smoke mode or when options().meshes_dir lacks them
/// (`why_not`, when given, says which and why).
std::vector<MeshCase> real_cases(std::string* why_not = nullptr);
/// box_cases() then real_cases().
std::vector<MeshCase> all_cases();
/// The known case named `name`.
std::optional<MeshCase> find_case(std::string_view name);

/// The body every benchmark uses: neo-Hookean rubber, E = 0.5 MPa, ν = 0.45, ρ = 1100 kg/m³,
/// clamped at its low end along its longest axis, under gravity, Backward Euler with h = 0.01 s.
struct BodyParameters {
    static constexpr std::string_view model = "neo_hookean";
    static constexpr double youngs_modulus = 5e5;
    static constexpr double poisson_ratio = 0.45;
    static constexpr double density = 1100;
    static constexpr double dt = 0.01;
};

/// A case's body and the state its single-iteration benchmarks evaluate at.
struct Problem {
    MeshCase mesh_case;
    std::unique_ptr<simulation::Model> model;
    double h = BodyParameters::dt;
    /// 3#V positions: bent downwards by 0.1 L at the free end and twisted by 0.25 rad about
    /// the long axis (smooth, strains of a few percent), fixed DOFs at rest.
    VecX q_bent;
    VecX v_zero;                      ///< 3#V zeros (ṽ, and the velocity at the bent state)
    time_integration::MassEntries mass_entries;  ///< M in the Hessian pattern's layout

    int num_tets() const { return model->mesh().num_tets(); }
    int num_free() const { return model->dofs().num_free(); }
    /// The Backward Euler step objective at the bent state, at rest there: x = q_bent + h v,
    /// v = 0 as the initial iterate. Its first Newton iteration sees real elastic forces.
    std::unique_ptr<time_integration::IncrementalPotential> objective() const;
};

/// The body of a case, built on first use and cached for the rest of the run.
const Problem& problem(const MeshCase& mesh_case);

/// The scene of a case (what problem() builds its Model from).
scene::Scene make_scene(const MeshCase& mesh_case);

/// Limits Sinew's element loops (TBB) and OpenBLAS to `threads` while it lives.
class ThreadScope {
public:
    explicit ThreadScope(int threads);
    ~ThreadScope();
    ThreadScope(const ThreadScope&) = delete;
    ThreadScope& operator=(const ThreadScope&) = delete;

private:
    ThreadLimit m_limit;
    int m_previous_blas_threads;
};

/// Thread counts of the scaling runs: 1 and options().max_threads (just one when equal).
std::vector<int> thread_counts();

/// How a benchmark's time is taken.
enum class Timing {
    WALL,    ///< wall-clock time of the whole iteration (the loops are parallel)
    MANUAL,  ///< the benchmark reports it (SetIterationTime): a part of the iteration, per step
};

/// The system's 1-minute load average (getloadavg), −1 when unavailable.
double load_average();

/// CPU time used so far by the whole machine and by this process (all threads), in clock ticks
/// of /proc/stat; the difference of two samples says how many cores other processes used.
struct CpuSample {
    long long machine_busy = 0;
    long long machine_total = 0;  ///< busy + idle, summed over the CPUs
    long long own = 0;            ///< this process's user + system time
};
CpuSample cpu_sample();
/// Cores' worth of CPU other processes used between two samples (0 ... number of CPUs).
double other_cores(const CpuSample& from, const CpuSample& to);

/// Waits, within options().wait_quiet and the run's wait_budget, until other processes use
/// less than a quarter of a core (probed over 0.3 s, at most every 10 s). Returns the cores
/// they used at the last probe.
double wait_for_quiet_machine();

/// Benchmarks that ended with SkipWithError so far: main exits non-zero when any did, so the
/// smoke runs in the test suite fail instead of printing an error and passing.
int& failed_benchmarks();

/// Registers `body` under `name` with the suite's defaults: milliseconds, a single iteration
/// in smoke mode, a "min" statistic beside Google Benchmark's mean/median/stddev over
/// repetitions (the least contended repetition), and, since the machine is shared, counters
/// others_cores (cores other processes used while it ran: above 0 means contended timings),
/// load_avg_1m (the load average when it ended), after waiting for a quiet machine when asked
/// (wait_for_quiet_machine).
template <typename Body>
benchmark::internal::Benchmark* add_benchmark(const std::string& name, Body&& body,
                                              Timing timing = Timing::WALL)
{
    auto with_load = [body = std::forward<Body>(body)](benchmark::State& state) {
        wait_for_quiet_machine();
        const CpuSample start = cpu_sample();
        body(state);
        state.counters["others_cores"] = other_cores(start, cpu_sample());
        state.counters["load_avg_1m"] = load_average();
        if (state.error_occurred()) ++failed_benchmarks();
    };
    benchmark::internal::Benchmark* b =
        benchmark::RegisterBenchmark(name.c_str(), std::move(with_load));
    if (timing == Timing::WALL)
        b->UseRealTime();
    else
        b->UseManualTime();
    b->Unit(benchmark::kMillisecond);
    b->ComputeStatistics(
        "min", [](const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); });
    if (options().smoke) b->Iterations(1);
    return b;
}

/// Fixes the iteration count of a long benchmark (smoke mode keeps its single iteration): Google
/// Benchmark would otherwise rerun a multi-second iteration to estimate how many fit min_time.
inline benchmark::internal::Benchmark* fixed_iterations(benchmark::internal::Benchmark* b,
                                                        int iterations)
{
    if (!options().smoke) b->Iterations(iterations);
    return b;
}

/// The median of `values` (reordered); 0 for none.
double median(std::vector<double> values);

/// A counter averaged over the iterations of a benchmark (seconds spent in a phase, say).
inline benchmark::Counter per_iteration(double total)
{
    return benchmark::Counter(total, benchmark::Counter::kAvgIterations);
}

/// "box_10k/threads=2": the suffix every multi-threaded benchmark carries.
std::string with_threads(const std::string& name, int threads);

// One registration function per benchmark file.
void register_material_benchmarks();
void register_assembly_benchmarks();
void register_linear_solver_benchmarks();
void register_newton_benchmarks();
void register_time_integration_benchmarks();

/// The child side of the peak-memory benchmark (bench_time_integration.cpp): builds the case
/// named in `spec` ("box_100k:cholmod") in this fresh process, takes one step, and prints its
/// peak resident memory. Returns the exit status.
int run_memory_probe(const std::string& spec);

}  // namespace sinew::bench
