#include <sinew/time_integration/quasi_static.hpp>

#include <chrono>
#include <cmath>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/static_potential.hpp>

namespace sinew::time_integration {

QuasiStatic::QuasiStatic(const optimization::OptimizerSettings& settings, int load_increments)
    : m_minimizer(settings), m_load_increments(load_increments)
{
    if (load_increments < 1) fail("load_increments must be ≥ 1, got {}", load_increments);
}

StepReport QuasiStatic::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    VecX q_target = state.q;
    if (system.prescribe) system.prescribe(state.t + h, q_target);
    StaticPotential objective(system, q_target);
    // An obstacle that moves into the body during the step has its path cleared first.
    VecX cleared = state.q;
    if (system.make_feasible_start) system.make_feasible_start(cleared);
    VecX x = system.dofs().restrict_to_free(cleared);

    const int increments = (m_first_step && system.set_load_scale) ? m_load_increments : 1;
    for (int k = 1; k <= increments; ++k) {
        if (increments > 1) system.set_load_scale(double(k) / increments);
        optimization::MinimizeReport solve = m_minimizer.minimize(objective, x);
        report.solve.iterations += solve.iterations;
        report.solve.backtracks += solve.backtracks;
        report.solve.solve_fallbacks += solve.solve_fallbacks;
        report.solve.convexified += solve.convexified;
        report.solve.factorizations += solve.factorizations;
        report.solve.cg_iterations += solve.cg_iterations;
        report.solve.assembly_seconds += solve.assembly_seconds;
        report.solve.solve_seconds += solve.solve_seconds;
        report.solve.line_search_seconds += solve.line_search_seconds;
        report.solve.history.insert(report.solve.history.end(), solve.history.begin(), solve.history.end());
        report.solve.status = solve.status;
        report.solve.energy = solve.energy;
        report.solve.measure = solve.measure;
        if (k == 1) report.solve.initial_measure = solve.initial_measure;
        report.solve.message = solve.message;
        if (solve.status == optimization::MinimizeStatus::NOT_FINITE) break;
    }
    if (increments > 1) system.set_load_scale(1.0);
    m_first_step = false;
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    if (report.solve.status == optimization::MinimizeStatus::NOT_FINITE) {
        report.status = StepStatus::DIVERGED;
        report.message = report.solve.message;
        report.failed_positions = objective.positions(x);
        return report;
    }
    State next{objective.positions(x), VecX(), state.t + h};
    next.v = (next.q - state.q) / h;
    if (!accept_if_sane(system, next, report)) return report;
    state = std::move(next);
    if (!report.solve.converged()) {
        report.status = StepStatus::NOT_CONVERGED;
        report.message = report.solve.message;
        report.failed_positions = state.q;
    }
    return report;
}

}  // namespace sinew::time_integration
