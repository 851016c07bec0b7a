#include <sinew/time_integration/backward_euler.hpp>

#include <chrono>

#include <sinew/common/error.hpp>

namespace sinew::time_integration {

BackwardEuler::BackwardEuler(const optimization::OptimizerSettings& settings, const std::string& initial_guess)
    : m_solver(settings), m_zero_guess(initial_guess == "zero")
{
    if (initial_guess != "previous" && initial_guess != "zero")
        fail("unknown initial guess '{}'; available: previous, zero", initial_guess);
}

StepReport BackwardEuler::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    VecX q_target = state.q;
    if (system.prescribe) system.prescribe(state.t + h, q_target);
    ImplicitResult result;
    m_solver.solve(system, state.q, state.v, h, 1.0, std::move(q_target),
                   m_zero_guess ? VecX::Zero(state.v.size()) : state.v, state.q, result, report);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (report.status == StepStatus::DIVERGED) return report;
    State next{std::move(result.x), std::move(result.v), state.t + h};
    if (!accept_if_sane(system, next, report)) return report;
    state = std::move(next);
    return report;
}

}  // namespace sinew::time_integration
