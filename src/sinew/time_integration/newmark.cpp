#include <sinew/time_integration/newmark.hpp>

#include <chrono>
#include <cmath>

#include <sinew/common/error.hpp>

namespace sinew::time_integration {

Newmark::Newmark(const optimization::OptimizerSettings& settings, double beta, double gamma)
    : m_solver(settings), m_beta(beta), m_gamma(gamma)
{
    if (!(beta > 0) || !std::isfinite(beta)) fail("newmark beta must be > 0, got {}", beta);
    if (!(gamma > 0) || !std::isfinite(gamma)) fail("newmark gamma must be > 0, got {}", gamma);
}

StepReport Newmark::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    if (!m_have_history || !same_bits(state, m_last)) {
        // aₙ = M⁻¹f(qₙ) with the obstacles where they are at tₙ. At their end-of-step poses
        // one that reaches the body by then would be felt now: touching it, the barrier's
        // force was 10¹¹ N, aₙ 10¹⁴ m/s², and the step needed 100 regularized iterations
        // before it was split.
        if (system.place_obstacles) system.place_obstacles(state.t);
        m_a = m_acceleration.acceleration(system, state.q);
        if (system.place_obstacles) system.place_obstacles(state.t + h);
    }

    const double beta = m_beta, gamma = m_gamma;
    const VecX v_hat = state.v + h * (1 - gamma) * m_a;
    const VecX x_hat = state.q + h * state.v + h * h * (0.5 - beta) * m_a;
    const double c = beta * h / gamma;
    VecX q_target = state.q;
    if (system.prescribe) system.prescribe(state.t + h, q_target);
    ImplicitResult result;
    m_solver.solve(system, x_hat - c * v_hat, v_hat, c, gamma * gamma / beta, std::move(q_target), v_hat, state.q,
                   result, report);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (report.status == StepStatus::DIVERGED) return report;
    State next{std::move(result.x), std::move(result.v), state.t + h};
    if (!accept_if_sane(system, next, report)) return report;
    VecX a_next = (next.v - v_hat) / (gamma * h);
    const double rms = full_rms(system, a_next - m_a);
    report.error_estimate = std::abs(beta - 1.0 / 6.0) * h * h * rms / system.length_scale;
    m_a = std::move(a_next);
    state = std::move(next);
    m_last = state;
    m_have_history = true;
    return report;
}

}  // namespace sinew::time_integration
