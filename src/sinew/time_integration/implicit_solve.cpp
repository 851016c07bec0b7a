#include <sinew/time_integration/implicit_solve.hpp>

#include <sinew/time_integration/incremental_potential.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

std::vector<double> mass_hessian_values(const MechanicalSystem& system)
{
    std::vector<double> values(static_cast<std::size_t>(system.pattern->num_nonzeros()), 0.0);
    system.mass->add_to_hessian(*system.pattern, 1.0, values);
    return values;
}

void ImplicitSolver::solve(const MechanicalSystem& system, const VecX& q0, const VecX& v_tilde, double c,
                           double w, const VecX& q_target, const VecX& v_guess, ImplicitResult& result,
                           StepReport& report)
{
    if (m_mass_pattern != system.pattern) {
        m_mass_values = mass_hessian_values(system);
        m_mass_pattern = system.pattern;
    }
    IncrementalPotential objective(system, q0, v_tilde, c, w, q_target, m_mass_values);
    VecX v = system.dofs().restrict_to_free(v_guess);
    report.solve = m_minimizer.minimize(objective, v);
    if (report.solve.status == optimization::MinimizeStatus::NOT_FINITE) {
        report.status = StepStatus::DIVERGED;
        report.message = report.solve.message;
        return;
    }
    result.v = objective.full_velocity(v);
    result.x = objective.positions(v);
    if (!result.x.allFinite() || !result.v.allFinite()) {
        report.status = StepStatus::DIVERGED;
        report.message = "the state became non-finite";
        return;
    }
    report.status = report.solve.converged() ? StepStatus::OK : StepStatus::NOT_CONVERGED;
    if (!report.solve.converged()) report.message = report.solve.message;
}

}  // namespace sinew::time_integration
