/// @file
/// Whole Backward Euler steps of the clamped beam under gravity, released from the bent and
/// twisted state of bench_support.hpp at rest (so it swings), through
/// time_integration::BackwardEuler (the Minimizer to convergence, tolerance 10⁻⁸):
///   step_cholmod, step_pcg   one step, the second of a run (the first, untimed,
///                            pays the symbolic analysis once as a run does)
///   dynamic                  options().dynamic_steps steps after one untimed warm-up step,
///                            seconds per step, factorizing every iteration vs reusing the
///                            factorization as CG preconditioner vs "pcg", run back to back;
///                            R_reuse and R_pcg per repetition; final positions compared with
///                            factor-every-iteration's (reuse_max_diff_m, pcg_max_diff_m)
///   peak_memory_cholmod, peak_memory_pcg
///                            peak resident memory of a fresh process that builds the case and
///                            takes one step, per tet (the benchmark re-runs its own binary)

#include <sinew/common/resources.hpp>
#include <sinew/time_integration/backward_euler.hpp>

#include <fmt/format.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "bench_support.hpp"

namespace sinew::bench {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

/// Peak resident set size of this process so far, in KiB.
long peak_rss_kib() { return std::lround(peak_resident_bytes() / 1024); }

/// The start of every run here: the beam held bent and twisted (Problem::q_bent), released at
/// rest under gravity, so that it swings and the Newton matrices change from step to step.
time_integration::State released_state(const Problem& p)
{
    time_integration::State state;
    state.q = p.q_bent;
    state.v = VecX::Zero(state.q.size());
    state.t = 0;
    return state;
}

/// Solver settings of each variant.
optimization::OptimizerSettings settings_for(const std::string& variant)
{
    optimization::OptimizerSettings settings;
    if (variant == "pcg") settings.linear_solver = "pcg";
    if (variant == "reuse") settings.reuse_factorization = true;
    return settings;
}

/// Accumulates the solver's work over steps, reported per step.
struct StepTotals {
    int steps = 0;
    int newton = 0;
    int factorizations = 0;
    int cg = 0;
    int not_converged = 0;
    double assembly = 0;
    double solve = 0;
    double line_search = 0;

    void add(const time_integration::StepReport& r)
    {
        ++steps;
        newton += r.solve.iterations;
        factorizations += r.solve.factorizations;
        cg += r.solve.cg_iterations;
        not_converged += r.status == time_integration::StepStatus::OK ? 0 : 1;
        assembly += r.solve.assembly_seconds;
        solve += r.solve.solve_seconds;
        line_search += r.solve.line_search_seconds;
    }
    /// Counters named prefix + quantity, e.g. "reuse_newton_per_step".
    void report(benchmark::State& state, const std::string& prefix = "") const
    {
        const double n = std::max(steps, 1);
        state.counters[prefix + "newton_per_step"] = newton / n;
        state.counters[prefix + "factorizations_per_step"] = factorizations / n;
        state.counters[prefix + "cg_per_step"] = cg / n;
        state.counters[prefix + "assembly_s_per_step"] = assembly / n;
        state.counters[prefix + "solve_s_per_step"] = solve / n;
        state.counters[prefix + "line_search_s_per_step"] = line_search / n;
        state.counters[prefix + "not_converged_steps"] = not_converged;
    }
};

void one_step(benchmark::State& state, const MeshCase& mesh_case, const std::string& variant)
{
    const Problem& p = problem(mesh_case);
    time_integration::BackwardEuler integrator(settings_for(variant), "previous");
    time_integration::State warm = released_state(p);
    integrator.step(p.model->system(), warm, p.h);
    StepTotals totals;
    for (auto _ : state) {
        time_integration::State s = warm;
        const auto start = Clock::now();
        const time_integration::StepReport report = integrator.step(p.model->system(), s, p.h);
        state.SetIterationTime(seconds_since(start));
        totals.add(report);
    }
    totals.report(state);
    state.counters["tets"] = p.num_tets();
}

/// The trajectory of the dynamic scene: a warm-up step, then `steps` timed ones.
struct Trajectory {
    VecX q;              ///< final positions
    double seconds = 0;  ///< of the timed steps
    StepTotals totals;
};

Trajectory dynamic_trajectory(const Problem& p, const std::string& variant, int steps)
{
    time_integration::BackwardEuler integrator(settings_for(variant), "previous");
    time_integration::State s = released_state(p);
    integrator.step(p.model->system(), s, p.h);
    Trajectory t;
    const auto start = Clock::now();
    for (int k = 0; k < steps; ++k) t.totals.add(integrator.step(p.model->system(), s, p.h));
    t.seconds = seconds_since(start);
    t.q = s.q;
    return t;
}

/// The three variants of the dynamic scene, factor-every-iteration (the reference) first.
const std::array<std::string, 3> DYNAMIC_VARIANTS = {"factor_every", "reuse", "pcg"};

void dynamic(benchmark::State& state, const MeshCase& mesh_case)
{
    const Problem& p = problem(mesh_case);
    const int steps = options().dynamic_steps;
    // The variants run one after another inside each iteration, and their ratios are taken
    // per iteration: a load that drifts over minutes then hits all three alike.
    std::array<std::vector<double>, 3> seconds_per_step;
    std::vector<double> r_reuse, r_pcg;
    std::array<Trajectory, 3> last;
    for (auto _ : state) {
        for (std::size_t k = 0; k < DYNAMIC_VARIANTS.size(); ++k) {
            last[k] = dynamic_trajectory(p, DYNAMIC_VARIANTS[k], steps);
            seconds_per_step[k].push_back(last[k].seconds / steps);
        }
        r_reuse.push_back(seconds_per_step[1].back() / seconds_per_step[0].back());
        r_pcg.push_back(seconds_per_step[2].back() / seconds_per_step[0].back());
        state.SetIterationTime(seconds_per_step[0].back());  // the reported time: factor every
    }
    const VecX& reference = last[0].q;
    for (std::size_t k = 0; k < DYNAMIC_VARIANTS.size(); ++k) {
        const std::string prefix = DYNAMIC_VARIANTS[k] + "_";
        state.counters[prefix + "s_per_step"] = median(seconds_per_step[k]);
        last[k].totals.report(state, prefix);
        if (k > 0)
            state.counters[prefix + "max_diff_m"] = (last[k].q - reference).cwiseAbs().maxCoeff();
    }
    state.counters["R_reuse"] = median(r_reuse);
    state.counters["R_pcg"] = median(r_pcg);
    state.counters["tets"] = p.num_tets();
    state.counters["steps"] = steps;
    state.counters["max_displacement_m"] =
        (reference - p.model->rest_positions()).cwiseAbs().maxCoeff();
}

void peak_memory(benchmark::State& state, const MeshCase& mesh_case, const std::string& solver)
{
    const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe");
    const std::string command =
        fmt::format("'{}' --memory-probe={}:{} --meshes='{}'", self.string(), mesh_case.name,
                    solver, options().meshes_dir.string());
    long base = -1, peak = -1, tets = -1;
    for (auto _ : state) {
        const auto start = Clock::now();
        FILE* pipe = popen(command.c_str(), "r");
        if (pipe == nullptr) {
            state.SkipWithError("cannot start the memory probe");
            return;
        }
        char line[512];
        while (std::fgets(line, sizeof line, pipe) != nullptr)
            std::sscanf(line, "memory-probe base_rss_kib=%ld peak_rss_kib=%ld tets=%ld", &base,
                        &peak, &tets);
        const int status = pclose(pipe);
        state.SetIterationTime(seconds_since(start));
        if (status != 0 || peak < 0) {
            state.SkipWithError("the memory probe failed");
            return;
        }
    }
    state.counters["tets"] = static_cast<double>(tets);
    state.counters["peak_rss_mib"] = peak / 1024.0;
    state.counters["bytes_per_tet"] =
        1024.0 * static_cast<double>(peak - base) / static_cast<double>(tets);
}

}  // namespace

int run_memory_probe(const std::string& spec)
{
    const auto colon = spec.find(':');
    const std::optional<MeshCase> mesh_case = find_case(spec.substr(0, colon));
    const std::string solver = colon == std::string::npos ? "cholmod" : spec.substr(colon + 1);
    if (!mesh_case) {
        std::fprintf(stderr, "memory probe: unknown case '%s'\n", spec.c_str());
        return 2;
    }
    const long base = peak_rss_kib();
    const Problem& p = problem(*mesh_case);
    time_integration::BackwardEuler integrator(
        settings_for(solver == "pcg" ? "pcg" : "factor_every"), "previous");
    time_integration::State s = released_state(p);
    integrator.step(p.model->system(), s, p.h);
    std::printf("memory-probe base_rss_kib=%ld peak_rss_kib=%ld tets=%d\n", base, peak_rss_kib(),
                p.num_tets());
    return 0;
}

void register_time_integration_benchmarks()
{
    for (const MeshCase& mesh_case : all_cases()) {
        for (const std::string solver : {"cholmod", "pcg"}) {
            if (solver == "cholmod" && !mesh_case.direct) continue;
            add_benchmark(
                fmt::format("time_integration/step_{}/{}", solver, mesh_case.name),
                [mesh_case, solver](benchmark::State& state) {
                    one_step(state, mesh_case, solver == "pcg" ? "pcg" : "factor_every");
                },
                Timing::MANUAL);
            // One fresh process per case and solver: a peak is not a median.
            add_benchmark(
                fmt::format("time_integration/peak_memory_{}/{}", solver, mesh_case.name),
                [mesh_case, solver](benchmark::State& state) {
                    peak_memory(state, mesh_case, solver);
                },
                Timing::MANUAL)
                ->Iterations(1)
                ->Repetitions(1);
        }
        const bool dynamic_case =
            mesh_case.name == "box_10k" || mesh_case.name == "box_100k" || options().smoke;
        if (dynamic_case)
            add_benchmark(
                "time_integration/dynamic/" + mesh_case.name,
                [mesh_case](benchmark::State& state) { dynamic(state, mesh_case); }, Timing::MANUAL)
                ->Iterations(1);
    }
}

}  // namespace sinew::bench
