#include <sinew/time_integration/implicit_solve.hpp>

#include <sinew/time_integration/incremental_potential.hpp>
#include <sinew/time_integration/time_integrator.hpp>

#include <cmath>
#include <limits>

namespace sinew::time_integration {

void ImplicitSolver::solve(const MechanicalSystem& system, const VecX& q0, const VecX& v_tilde, double c,
                           double w, VecX q_target, VecX v_guess, const VecX& q_start, ImplicitResult& result,
                           StepReport& report)
{
    if (m_mass_pattern != system.pattern) {
        m_mass_entries = mass_hessian_entries(system);
        m_mass_pattern = system.pattern;
    }
    IncrementalPotential objective(system, q0, v_tilde, c, w, q_target, m_mass_entries);
    VecX().swap(q_target);  // the objective holds the fixed DOFs' velocities now
    VecX v = system.dofs().restrict_to_free(v_guess);
    VecX().swap(v_guess);
    {
        // The step starts where the last one ended, which is feasible, unless an obstacle moves
        // into it during this step: then the vertices in its way ride along with it first. The
        // predicted positions v_guess leads to are tried only when reachable from there
        // without crossing an obstacle (the collision check) and finite (no inverted element).
        // (A block: its whole-body vectors are gone before the minimization.)
        VecX start = q_start;
        if (system.make_feasible_start) system.make_feasible_start(start);
        const VecX v_start = system.dofs().restrict_to_free(((start - q0) / c).eval());
        if (objective.max_step_size(v_start, v - v_start) < 1.0 || !std::isfinite(objective.value(v))) {
            v = v_start;
            if (!std::isfinite(objective.value(v))) {
                // Nothing feasible to start from: a shorter step (the caller splits) moves less.
                report.status = StepStatus::DIVERGED;
                report.failed_positions = objective.positions(v);
                report.message = "no feasible start: the energy is infinite at the predicted positions and at "
                                 "the start of the step (an obstacle moves into the body faster than the step "
                                 "resolves)";
                return;
            }
        }
    }
    report.solve = m_minimizer.minimize(objective, v);
    if (report.solve.status == optimization::MinimizeStatus::NOT_FINITE) {
        report.status = StepStatus::DIVERGED;
        report.message = report.solve.message;
        report.failed_positions = objective.positions(v);
        return;
    }
    result.v = objective.full_velocity(v);
    result.x = objective.positions(v);
    if (!state_within(system, result.x, result.v, std::numeric_limits<double>::infinity())) {
        report.status = StepStatus::DIVERGED;
        report.message = "the state became non-finite";
        report.failed_positions = result.x;
        return;
    }
    report.status = report.solve.converged() ? StepStatus::OK : StepStatus::NOT_CONVERGED;
    if (!report.solve.converged()) {
        report.message = report.solve.message;
        report.failed_positions = result.x;
    }
}

}  // namespace sinew::time_integration
