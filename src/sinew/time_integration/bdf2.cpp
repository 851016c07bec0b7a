#include <sinew/time_integration/bdf2.hpp>

#include <chrono>
#include <cmath>

namespace sinew::time_integration {

StepReport Bdf2::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    const bool continuing = m_history > 0 && h == m_h && same_bits(state, m_last);
    if (!continuing) m_history = 0;

    VecX q_target = state.q;
    if (system.prescribe) system.prescribe(state.t + h, q_target);
    ImplicitResult result;
    if (m_history == 0)  // start with Backward Euler
        m_solver.solve(system, state.q, state.v, h, 1.0, std::move(q_target), state.v, state.q, result, report);
    else
        m_solver.solve(system, (4 * state.q - m_previous.q) / 3, (4 * state.v - m_previous.v) / 3, 2 * h / 3, 1.0,
                       std::move(q_target), state.v, state.q, result, report);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (report.status == StepStatus::DIVERGED) return report;
    State next{std::move(result.x), std::move(result.v), state.t + h};
    if (!accept_if_sane(system, next, report)) return report;
    if (m_history >= 2) {
        const VecX extrapolated = 3 * state.q - 3 * m_previous.q + m_before_previous;
        const double rms = full_rms(system, next.q - extrapolated);
        report.error_estimate = (2.0 / 9.0) * rms / system.length_scale;
    }
    if (m_history >= 1) m_before_previous = m_previous.q;
    m_previous = state;
    m_h = h;
    m_history = std::min(m_history + 1, 2);
    state = std::move(next);
    m_last = state;
    return report;
}

}  // namespace sinew::time_integration
