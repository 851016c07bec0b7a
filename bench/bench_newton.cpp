/// @file
/// One Newton iteration of a Backward Euler step, at the bent state of bench_support.hpp.
///
/// Sinew ("cholmod", "pcg"): the library's own objects, called as Minimizer::minimize calls
/// them in one iteration: IncrementalPotential::gradient_hessian and stopping_measure; the
/// LinearSolver's factorize (then convexified_hessian and factorize again if the exact Hessian
/// is not positive definite) and solve — or, for "pcg", BlockJacobi and preconditioned_cg to
/// the first iteration's forcing η = forcing_max; then backtracking_line_search. The symbolic
/// analysis is done once beforehand, as the Minimizer does once per pattern, and E at the
/// iterate is known from the previous line search, as in the Minimizer. (Minimizer::minimize
/// with max_iterations = 1 would also assemble the gradient and Hessian of the new iterate
/// before returning, so it is not used for the timing.)
///
/// Times are paired so that the ratios survive a shared, noisy machine: each Sinew "cholmod"
/// iteration is followed by a factorization + solve of the same matrix (counter floor_s, the
/// denominator of R_floor), and each naive iteration by a Sinew iteration (counter sinew_s,
/// the denominator of R_naive). The reported time is the iteration's alone.
///
/// Naive: naive_newton.hpp, the textbook baseline, serial, on the same objective and state.

#include <sinew/materials/lame.hpp>
#include <sinew/optimization/conjugate_gradient.hpp>
#include <sinew/optimization/line_search.hpp>
#include <sinew/optimization/linear_solver.hpp>
#include <sinew/optimization/settings.hpp>

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>

#include "bench_support.hpp"
#include "naive_newton.hpp"

namespace sinew::bench {
namespace {

using Clock = std::chrono::steady_clock;
using optimization::SparseMatrix;

double seconds(Clock::time_point a, Clock::time_point b)
{
    return std::chrono::duration<double>(b - a).count();
}

/// Sinew's Newton direction at the bent state with the exact Hessian (for comparisons).
VecX sinew_direction(const Problem& p)
{
    const auto objective = p.objective();
    const VecX v = VecX::Zero(p.num_free());
    SparseMatrix H;
    VecX g;
    objective->gradient_hessian(v, g, H);
    auto solver = optimization::make_linear_solver("cholmod");
    solver->analyze_pattern(H);
    if (!solver->factorize(H)) {
        objective->convexified_hessian(v, H);
        solver->factorize(H);
    }
    return solver->solve(-g);
}

/// One Sinew Newton iteration at the bent state, repeatable: every run() starts from the same
/// iterate, so each one does the same work.
class SinewIteration {
public:
    /// Phase times, summed over the runs.
    struct Phases {
        double assembly = 0, factorize = 0, solve = 0, line_search = 0, floor = 0;
        int runs = 0, convexified = 0, backtracks = 0, cg_iterations = 0;
        bool failed = false;
    };

    SinewIteration(const Problem& p, std::string solver_name)
        : m_objective(p.objective()), m_v(VecX::Zero(p.num_free())), m_direct(solver_name != "pcg")
    {
        m_E = m_objective->value(m_v);
        if (m_direct) {
            m_solver = optimization::make_linear_solver(solver_name);
            m_objective->gradient_hessian(m_v, m_g, m_H);
            m_solver->analyze_pattern(m_H);
        }
    }

    /// One iteration; returns its wall-clock seconds.
    double run()
    {
        const auto t0 = Clock::now();
        m_objective->gradient_hessian(m_v, m_g, m_H);
        const double measure = m_objective->stopping_measure(m_v, m_g);
        const auto t1 = Clock::now();
        auto t2 = t1;
        if (m_direct) {
            bool ok = m_solver->factorize(m_H);
            if (!ok && m_objective->convexified_hessian(m_v, m_H)) {
                ++m_phases.convexified;
                ok = m_solver->factorize(m_H);
            }
            m_phases.failed = m_phases.failed || !ok;
            t2 = Clock::now();
            m_d = m_solver->solve(-m_g);
        } else {
            // The first iteration's forcing: η = clamp(√(r/r₀), 1e-10, forcing_max), r = r₀.
            const optimization::BlockJacobi preconditioner(m_H);
            m_d.setZero(m_g.size());
            const optimization::CgResult cg = optimization::preconditioned_cg(
                m_H, -m_g, [&](const VecX& r, VecX& z) { preconditioner.apply(r, z); }, m_d,
                m_settings.forcing_max, m_settings.cg_max_iterations);
            m_phases.cg_iterations += cg.iterations;
        }
        const auto t3 = Clock::now();
        const optimization::LineSearchResult step = optimization::backtracking_line_search(
            *m_objective, m_v, m_E, m_g, measure, m_d, m_settings.line_search, m_v_new);
        const auto t4 = Clock::now();
        m_phases.backtracks += step.backtracks;
        m_phases.failed = m_phases.failed || !step.accepted;
        m_phases.assembly += seconds(t0, t1);
        m_phases.factorize += seconds(t1, t2);
        m_phases.solve += seconds(t2, t3);
        m_phases.line_search += seconds(t3, t4);
        ++m_phases.runs;
        return seconds(t0, t4);
    }

    /// Numeric factorization + solve of the matrix the last run() factorized, with the same
    /// solver object: R_floor's denominator, timed right beside the iteration it divides so
    /// that both see the same machine load.
    double floor()
    {
        const auto t0 = Clock::now();
        m_phases.failed = !m_solver->factorize(m_H) || m_phases.failed;
        m_d = m_solver->solve(-m_g);
        const double s = seconds(t0, Clock::now());
        m_phases.floor += s;
        return s;
    }

    const Phases& phases() const { return m_phases; }

private:
    std::unique_ptr<time_integration::IncrementalPotential> m_objective;
    const optimization::OptimizerSettings m_settings;
    VecX m_v, m_g, m_d, m_v_new;
    double m_E = 0;
    SparseMatrix m_H;
    bool m_direct;
    std::unique_ptr<optimization::LinearSolver> m_solver;
    Phases m_phases;
};

void report_phases(benchmark::State& state, const SinewIteration::Phases& ph,
                   const std::string& prefix)
{
    const double n = std::max(ph.runs, 1);
    state.counters[prefix + "assembly_s"] = ph.assembly / n;
    state.counters[prefix + "factorize_s"] = ph.factorize / n;
    state.counters[prefix + "solve_s"] = ph.solve / n;  // CG for "pcg"
    state.counters[prefix + "line_search_s"] = ph.line_search / n;
    state.counters[prefix + "backtracks"] = ph.backtracks / n;
    state.counters[prefix + "convexified"] = ph.convexified / n;
}

void sinew_iteration(benchmark::State& state, const MeshCase& mesh_case,
                     const std::string& solver_name, int threads)
{
    const Problem& p = problem(mesh_case);
    const ThreadScope scope(threads);
    SinewIteration iteration(p, solver_name);
    const bool direct = solver_name != "pcg";
    std::vector<double> ratios;  // iteration / floor, pair by pair
    for (auto _ : state) {
        const double seconds = iteration.run();
        state.SetIterationTime(seconds);
        if (direct) ratios.push_back(seconds / iteration.floor());
    }
    const SinewIteration::Phases& ph = iteration.phases();
    if (ph.failed) state.SkipWithError("no factorization or no accepted step");
    state.SetItemsProcessed(state.iterations() * p.num_tets());
    state.counters["tets"] = p.num_tets();
    state.counters["dofs"] = p.num_free();
    report_phases(state, ph, "");
    if (direct) {
        state.counters["floor_s"] = ph.floor / std::max(ph.runs, 1);
        state.counters["r_floor"] = median(ratios);  // robust to a contended pair
    }
    if (!direct)
        state.counters["cg_iterations"] =
            static_cast<double>(ph.cg_iterations) / std::max(ph.runs, 1);
}

NaiveNewton make_naive(const Problem& p, std::unique_ptr<materials::Material>& material)
{
    const simulation::Model& model = *p.model;
    material = materials::make_material(BodyParameters::model);
    const materials::Lame lame = materials::lame_from_young_poisson(BodyParameters::youngs_modulus,
                                                                    BodyParameters::poisson_ratio);
    std::vector<bool> fixed(static_cast<std::size_t>(model.dofs().num_full()));
    for (int i = 0; i < model.dofs().num_full(); ++i) fixed[i] = model.dofs().is_fixed(i);
    NaiveNewton::Body body{
        model.mesh().X,          model.mesh().T,
        material.get(),          material->parameters_from_lame(lame.mu, lame.lambda),
        BodyParameters::density, std::move(fixed),
        Vec3(0, -9.81, 0)};
    return NaiveNewton(std::move(body), p.q_bent, p.v_zero, p.h);
}

void naive_iteration(benchmark::State& state, const MeshCase& mesh_case)
{
    const Problem& p = problem(mesh_case);
    std::unique_ptr<materials::Material> material;
    const NaiveNewton naive = make_naive(p, material);
    // Sinew's iteration alternates with the baseline's, so that R_naive compares times taken
    // under the same machine load (all threads for Sinew: its default).
    SinewIteration sinew(p, "cholmod");
    const VecX v0 = VecX::Zero(naive.num_free());
    NaiveNewton::Iteration last;
    double sinew_seconds = 0;
    std::vector<double> ratios;  // naive / Sinew, pair by pair
    for (auto _ : state) {
        VecX v = v0;
        const auto start = Clock::now();
        last = naive.iterate(v);
        const double naive_seconds = seconds(start, Clock::now());
        state.SetIterationTime(naive_seconds);
        benchmark::DoNotOptimize(v.data());
        const double sinew_iteration_seconds = sinew.run();
        sinew_seconds += sinew_iteration_seconds;
        ratios.push_back(naive_seconds / sinew_iteration_seconds);
    }
    if (!last.factored || last.alpha == 0) state.SkipWithError("the naive iteration failed");
    // The baseline must solve the same problem: its direction against Sinew's (they differ
    // only where a 12×12 clamp changes an indefinite element Hessian).
    if (last.factored) {
        const VecX reference = sinew_direction(p);
        state.counters["direction_rel_diff"] =
            (last.direction - reference).norm() / reference.norm();
    }
    state.SetItemsProcessed(state.iterations() * p.num_tets());
    state.counters["tets"] = p.num_tets();
    state.counters["backtracks"] = last.backtracks;
    state.counters["sinew_s"] =
        sinew_seconds /
        static_cast<double>(std::max<benchmark::IterationCount>(state.iterations(), 1));
    state.counters["r_naive"] = median(ratios);
}

}  // namespace

void register_newton_benchmarks()
{
    for (const MeshCase& mesh_case : all_cases()) {
        const bool scaling =
            mesh_case.name == "box_10k" || mesh_case.name == "box_100k" || options().smoke;
        const std::vector<int> counts =
            scaling ? thread_counts() : std::vector<int>{options().max_threads};
        // Paired benchmarks of multi-second iterations: two pairs per repetition.
        const auto size_iterations = [&](benchmark::internal::Benchmark* b) {
            if (mesh_case.tets > 50'000) fixed_iterations(b, 2);
        };
        if (mesh_case.direct)
            for (int threads : counts)
                size_iterations(add_benchmark(
                    with_threads("newton/iteration_cholmod/" + mesh_case.name, threads),
                    [mesh_case, threads](benchmark::State& state) {
                        sinew_iteration(state, mesh_case, "cholmod", threads);
                    },
                    Timing::MANUAL));
        add_benchmark(
            with_threads("newton/iteration_pcg/" + mesh_case.name, options().max_threads),
            [mesh_case](benchmark::State& state) {
                sinew_iteration(state, mesh_case, "pcg", options().max_threads);
            },
            Timing::MANUAL);
        // The baseline's simplicial LDLᵀ from scratch is what makes it slow: on the 100k box an
        // iteration takes about a minute, so it runs there only with --large.
        if (mesh_case.direct && (mesh_case.name != "box_100k" || options().large))
            size_iterations(add_benchmark(
                "newton/iteration_naive/" + mesh_case.name,
                [mesh_case](benchmark::State& state) { naive_iteration(state, mesh_case); },
                Timing::MANUAL));
    }
}

}  // namespace sinew::bench
