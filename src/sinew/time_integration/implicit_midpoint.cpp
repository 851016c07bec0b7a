#include <sinew/time_integration/implicit_midpoint.hpp>

#include <chrono>

namespace sinew::time_integration {

StepReport ImplicitMidpoint::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    VecX q_mid_target = state.q;  // first the positions prescribed at the step's end
    if (system.prescribe) system.prescribe(state.t + h, q_mid_target);
    q_mid_target = 0.5 * (state.q + q_mid_target);
    ImplicitResult result;
    m_solver.solve(system, state.q, state.v, 0.5 * h, 1.0, std::move(q_mid_target), state.v, state.q, result,
                   report);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (report.status == StepStatus::DIVERGED) return report;
    State next{2 * result.x - state.q, 2 * result.v - state.v, state.t + h};
    if (!accept_if_sane(system, next, report)) return report;
    state = std::move(next);
    return report;
}

}  // namespace sinew::time_integration
