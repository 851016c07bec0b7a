#include <sinew/time_integration/explicit_euler.hpp>

#include <chrono>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/backward_euler.hpp>

namespace sinew::time_integration {

VecX ExplicitEuler::acceleration(const MechanicalSystem& system, const VecX& q)
{
    const fem::DofMap& dofs = system.dofs();
    VecX force = VecX::Zero(q.size());
    system.potential->add_gradient(q, -1.0, force);
    VecX a = VecX::Zero(q.size());
    if (system.mass->lumping() == fem::MassLumping::LUMPED) {
        const VecX& m = system.mass->vertex_masses();
        for (int k = 0; k < dofs.num_free(); ++k) {
            const int i = dofs.full_index(k);
            a[i] = force[i] / m[i / 3];
        }
        return a;
    }
    if (m_mass_pattern != system.pattern) {
        optimization::SparseMatrix M = system.pattern->make_matrix();
        const std::vector<double> values = mass_hessian_values(system);
        std::copy(values.begin(), values.end(), M.valuePtr());
        m_mass_solver = optimization::make_linear_solver("cholmod");
        m_mass_solver->analyze_pattern(M);
        if (!m_mass_solver->factorize(M)) fail("the consistent mass matrix is not positive definite");
        m_mass_pattern = system.pattern;
    }
    dofs.scatter_free(m_mass_solver->solve(dofs.restrict_to_free(force)), a);
    return a;
}

StepReport ExplicitEuler::step(const MechanicalSystem& system, State& state, double h)
{
    const auto start = std::chrono::steady_clock::now();
    StepReport report;
    const fem::DofMap& dofs = system.dofs();
    const VecX a = acceleration(system, state.q);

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
        return report;
    }
    state = std::move(next);
    return report;
}

}  // namespace sinew::time_integration
