#include <sinew/time_integration/acceleration.hpp>

#include <sinew/common/error.hpp>

namespace sinew::time_integration {

VecX AccelerationSolver::acceleration(const MechanicalSystem& system, const VecX& q)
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
        // From the mass itself, not the Hessian pattern: a distributed run's pattern holds only
        // its rank's share, and every rank solves with the whole M_ff.
        const optimization::SparseMatrix M = system.mass->free_matrix(dofs);
        m_mass_solver = optimization::make_linear_solver("cholmod");
        m_mass_solver->analyze_pattern(M);
        if (!m_mass_solver->factorize(M)) fail("the consistent mass matrix is not positive definite");
        m_mass_pattern = system.pattern;
    }
    dofs.scatter_free(m_mass_solver->solve(dofs.restrict_to_free(force)), a);
    return a;
}

}  // namespace sinew::time_integration
