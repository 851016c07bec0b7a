/// @file
/// The linear solvers on the Newton matrix of each case (the step objective's Hessian at the
/// bent state, as the first Newton iteration sees it), through optimization::LinearSolver
/// exactly as the Minimizer drives it:
///   cholmod_analyze          symbolic analysis (ordering, elimination tree, supernodes)
///   cholmod_factorize        numeric supernodal Cholesky
///   cholmod_solve            the two triangular solves
///   cholmod_factorize_solve  both: the denominator of R_floor (bench/README.md)
///   cholmod_metis_factorize_solve  the same with CHOLMOD told to order by METIS alone (the
///                            library lets CHOLMOD choose, which means AMD unless AMD's fill is
///                            poor): how much a nested-dissection ordering would save
///   eigen_ldlt_factorize_solve  Eigen's simplicial LDLᵀ, the BLAS-free fallback
///   pcg                      CG with block Jacobi to ‖Hd + g‖ ≤ 0.1‖g‖ (the forcing of a
///                            first inexact-Newton iteration)
/// Factor statistics (nonzeros of L, flops, the ordering CHOLMOD chose) come from a CHOLMOD
/// analysis with the same settings as the library's ("cholmod": supernodal LLᵀ, upper
/// triangle), so achieved GFLOP/s can be read off the factorization time.

#include <sinew/optimization/conjugate_gradient.hpp>
#include <sinew/optimization/linear_solver.hpp>

#include <Eigen/CholmodSupport>
#include <fmt/format.h>

#include <chrono>
#include <map>

#include "bench_support.hpp"

namespace sinew::bench {
namespace {

using optimization::SparseMatrix;

/// The Newton matrix and right-hand side −g of a case's first iteration. Convexified when the
/// exact Hessian is not positive definite, as the Minimizer would.
struct NewtonSystem {
    SparseMatrix H;
    VecX rhs;
    bool convexified = false;
};

const NewtonSystem& newton_system(const MeshCase& mesh_case)
{
    static std::map<std::string, NewtonSystem> cache;
    auto found = cache.find(mesh_case.name);
    if (found != cache.end()) return found->second;
    const Problem& p = problem(mesh_case);
    const auto objective = p.objective();
    NewtonSystem system;
    const VecX v = VecX::Zero(p.num_free());
    VecX g;
    objective->gradient_hessian(v, g, system.H);
    system.rhs = -g;
    if (mesh_case.direct) {
        auto solver = optimization::make_linear_solver("cholmod");
        solver->analyze_pattern(system.H);
        if (!solver->factorize(system.H)) {
            objective->convexified_hessian(v, system.H);
            system.convexified = true;
        }
    }
    return cache.emplace(mesh_case.name, std::move(system)).first->second;
}

/// nnz(L), flops and ordering of CHOLMOD's analysis with the library's settings.
struct FactorStatistics {
    double nonzeros = 0;
    double flops = 0;
    int ordering = -1;  // CHOLMOD_NATURAL 0, GIVEN 1, AMD 2, METIS 3, NESDIS 4, COLAMD 5
};

using Cholmod = Eigen::CholmodDecomposition<SparseMatrix, Eigen::Upper>;

/// The library's CHOLMOD settings (optimization/linear_solver.cpp), optionally with METIS as
/// the only ordering tried.
void configure(Cholmod& cholmod, bool metis)
{
    cholmod.setMode(Eigen::CholmodSupernodalLLt);
    cholmod.cholmod().print = 0;
    if (metis) {
        cholmod.cholmod().nmethods = 1;
        cholmod.cholmod().method[0].ordering = CHOLMOD_METIS;
    }
}

FactorStatistics factor_statistics(const SparseMatrix& H, bool metis = false)
{
    Cholmod cholmod;
    configure(cholmod, metis);
    cholmod.analyzePattern(H);
    const cholmod_common& c = cholmod.cholmod();
    FactorStatistics stats{c.lnz, c.fl, -1};
    if (c.selected >= 0 && c.selected < CHOLMOD_MAXMETHODS)
        stats.ordering = c.method[c.selected].ordering;
    return stats;
}

enum class Phase {
    ANALYZE,
    FACTORIZE,
    SOLVE,
    FACTORIZE_SOLVE,
    METIS_FACTORIZE_SOLVE,
    LDLT_FACTORIZE_SOLVE,
    PCG
};

void metis_factorize_solve(benchmark::State& state, const MeshCase& mesh_case, int threads)
{
    const NewtonSystem& system = newton_system(mesh_case);
    const ThreadScope scope(threads);
    Cholmod cholmod;
    configure(cholmod, true);
    const auto start = std::chrono::steady_clock::now();
    cholmod.analyzePattern(system.H);
    const double analyze =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    VecX d;
    for (auto _ : state) {
        cholmod.factorize(system.H);
        d = cholmod.solve(system.rhs);
        benchmark::ClobberMemory();
    }
    if (cholmod.info() != Eigen::Success)
        state.SkipWithError("the Newton matrix does not factorize");
    const FactorStatistics stats = factor_statistics(system.H, true);
    state.counters["analyze_s"] = analyze;
    state.counters["factor_nonzeros"] = stats.nonzeros;
    state.counters["factor_flops"] = stats.flops;
    state.counters["ordering"] = stats.ordering;
}

void linear_solver(benchmark::State& state, const MeshCase& mesh_case, Phase phase, int threads)
{
    const NewtonSystem& system = newton_system(mesh_case);
    const ThreadScope scope(threads);
    const SparseMatrix& H = system.H;
    const bool ldlt = phase == Phase::LDLT_FACTORIZE_SOLVE;
    std::unique_ptr<optimization::LinearSolver> solver;
    if (phase != Phase::PCG) {
        solver = optimization::make_linear_solver(ldlt ? "eigen_ldlt" : "cholmod");
        solver->analyze_pattern(H);
        if (phase == Phase::SOLVE && !solver->factorize(H)) {
            state.SkipWithError("the Newton matrix does not factorize");
            return;
        }
    }
    VecX d;
    int cg_iterations = 0;
    bool ok = true;
    for (auto _ : state) {
        switch (phase) {
            case Phase::ANALYZE:
                solver->analyze_pattern(H);
                break;
            case Phase::FACTORIZE:
                ok = solver->factorize(H) && ok;
                break;
            case Phase::SOLVE:
                d = solver->solve(system.rhs);
                break;
            case Phase::FACTORIZE_SOLVE:
            case Phase::LDLT_FACTORIZE_SOLVE:
                ok = solver->factorize(H) && ok;
                d = solver->solve(system.rhs);
                break;
            case Phase::PCG: {
                const optimization::BlockJacobi preconditioner(H);
                d.setZero(H.rows());
                const optimization::CgResult cg = optimization::preconditioned_cg(
                    H, system.rhs, [&](const VecX& r, VecX& z) { preconditioner.apply(r, z); }, d,
                    0.1, 2000);
                cg_iterations += cg.iterations;
                break;
            }
            case Phase::METIS_FACTORIZE_SOLVE:
                break;  // metis_factorize_solve()
        }
        benchmark::ClobberMemory();
    }
    if (!ok) state.SkipWithError("the Newton matrix does not factorize");
    state.counters["dofs"] = static_cast<double>(H.rows());
    state.counters["nonzeros"] = static_cast<double>(H.nonZeros());
    state.counters["convexified"] = system.convexified ? 1 : 0;
    if (phase == Phase::PCG) state.counters["cg_iterations"] = per_iteration(cg_iterations);
    if (phase == Phase::FACTORIZE || phase == Phase::FACTORIZE_SOLVE) {
        const FactorStatistics stats = factor_statistics(H);
        state.counters["factor_nonzeros"] = stats.nonzeros;
        state.counters["factor_flops"] = stats.flops;
        state.counters["ordering"] = stats.ordering;
    }
}

}  // namespace

void register_linear_solver_benchmarks()
{
    const std::vector<std::pair<Phase, const char*>> phases = {
        {Phase::ANALYZE, "cholmod_analyze"},
        {Phase::FACTORIZE, "cholmod_factorize"},
        {Phase::SOLVE, "cholmod_solve"},
        {Phase::FACTORIZE_SOLVE, "cholmod_factorize_solve"},
        {Phase::METIS_FACTORIZE_SOLVE, "cholmod_metis_factorize_solve"},
        {Phase::LDLT_FACTORIZE_SOLVE, "eigen_ldlt_factorize_solve"},
        {Phase::PCG, "pcg"},
    };
    for (const MeshCase& mesh_case : all_cases())
        for (const auto& [phase, label] : phases) {
            if (phase != Phase::PCG && !mesh_case.direct) continue;
            // The simplicial LDLᵀ has no supernodes: on the 100k box it alone would take
            // minutes per repetition, and it is the fallback, not the default.
            if (phase == Phase::LDLT_FACTORIZE_SOLVE && mesh_case.name == "box_100k") continue;
            // BLAS threads matter for the factorization: scale it 1 → all.
            const std::vector<int> counts = phase == Phase::FACTORIZE_SOLVE
                                                ? thread_counts()
                                                : std::vector<int>{options().max_threads};
            for (int threads : counts)
                add_benchmark(
                    with_threads(fmt::format("linear_solvers/{}/{}", label, mesh_case.name),
                                 threads),
                    [mesh_case, phase = phase, threads](benchmark::State& state) {
                        if (phase == Phase::METIS_FACTORIZE_SOLVE)
                            metis_factorize_solve(state, mesh_case, threads);
                        else
                            linear_solver(state, mesh_case, phase, threads);
                    });
        }
}

}  // namespace sinew::bench
