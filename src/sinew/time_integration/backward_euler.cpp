#include <sinew/time_integration/backward_euler.hpp>

#include <chrono>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/incremental_potential.hpp>

namespace sinew::time_integration {

std::vector<double> mass_hessian_values(const MechanicalSystem& system)
{
    std::vector<double> values(static_cast<std::size_t>(system.pattern->num_nonzeros()), 0.0);
    system.mass->add_to_hessian(*system.pattern, 1.0, values);
    return values;
}

BackwardEuler::BackwardEuler(const optimization::OptimizerSettings& settings, std::string initial_guess)
    : m_minimizer(settings), m_zero_guess(initial_guess == "zero")
{
    if (initial_guess != "previous" && initial_guess != "zero")
        fail("unknown initial guess '{}'; available: previous, zero", initial_guess);
}

StepReport BackwardEuler::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    if (m_mass_pattern != system.pattern) {
        m_mass_values = mass_hessian_values(system);
        m_mass_pattern = system.pattern;
    }
    VecX q_target = state.q;
    if (system.prescribe) system.prescribe(state.t + h, q_target);

    IncrementalPotential objective(system, state.q, state.v, h, 1.0, q_target, m_mass_values);
    VecX v = m_zero_guess ? VecX::Zero(objective.num_variables())
                          : system.dofs().restrict_to_free(state.v);
    report.solve = m_minimizer.minimize(objective, v);
    report.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

    if (report.solve.status == optimization::MinimizeStatus::NOT_FINITE) {
        report.status = StepStatus::DIVERGED;
        report.message = report.solve.message;
        return report;
    }
    State next{objective.positions(v), objective.full_velocity(v), state.t + h};
    if (!state_is_sane(system, next)) {
        report.status = StepStatus::DIVERGED;
        report.message = "the state became non-finite or ran away";
        return report;
    }
    state = std::move(next);
    if (!report.solve.converged()) {
        report.status = StepStatus::NOT_CONVERGED;
        report.message = report.solve.message;
    }
    return report;
}

}  // namespace sinew::time_integration
