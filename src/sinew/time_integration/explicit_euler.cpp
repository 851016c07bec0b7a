#include <sinew/time_integration/explicit_euler.hpp>

#include <chrono>

#include <sinew/common/error.hpp>

namespace sinew::time_integration {

StepReport ExplicitEuler::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    const fem::DofMap& dofs = system.dofs();
    const VecX a = m_acceleration.acceleration(system, state.q);

    State next{state.q, state.v, state.t + h};
    if (m_variant == Variant::FORWARD) {
        next.q += h * state.v;
        next.v += h * a;
    } else {
        next.v += h * a;
        next.q += h * next.v;
    }
    if (system.prescribe) {
        system.prescribe(next.t, next.q);
        for (int i = 0; i < dofs.num_full(); ++i)
            if (dofs.is_fixed(i)) next.v[i] = (next.q[i] - state.q[i]) / h;
    }
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!state_is_sane(system, next)) {
        report.status = StepStatus::DIVERGED;
        report.message = fmt::format("{} diverged: the state became non-finite or moved more than "
                                     "10³ body sizes (h = {} is beyond the scheme's stability limit)",
                                     name(), h);
        report.failed_positions = std::move(next.q);
        return report;
    }
    state = std::move(next);
    return report;
}

}  // namespace sinew::time_integration
