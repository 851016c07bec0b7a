#include <sinew/time_integration/acceleration.hpp>

#include <span>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/incremental_potential.hpp>

namespace sinew::time_integration {

VecX AccelerationSolver::acceleration(const MechanicalSystem& system, const VecX& q)
{
    const fem::DofMap& dofs = system.dofs();
    VecX force = VecX::Zero(q.size());
    if (system.potential->part_sums() != nullptr) {
        // A process's part: summed on the entries it holds (add_part_sums), all that it reads.
        VecX part = VecX::Zero(q.size());
        system.potential->add_part_gradient(q, -1.0, part);
        add_part_sums(system, part, force);
    } else {
        system.potential->add_gradient(q, -1.0, force);
    }
    VecX a = VecX::Zero(q.size());
    if (system.mass->lumping() == fem::MassLumping::LUMPED) {
        const VecX& m = system.mass->vertex_masses();
        for (int k = 0; k < dofs.num_free(); ++k) {
            const int i = dofs.full_index(k);
            a[i] = force[i] / m[i / 3];
        }
        return a;
    }
    const bool shared = static_cast<bool>(system.make_mass_solver);
    if (m_mass_pattern != system.pattern) {
        optimization::SparseMatrix M;
        if (shared) {
            // The pattern is this process's share (its elements): M_ff's share in its layout,
            // which the processes' solver sums; no process builds the whole M_ff.
            M = system.pattern->make_matrix();
            mass_hessian_entries(system).assign_to(std::span<double>(M.valuePtr(), static_cast<std::size_t>(M.nonZeros())));
            m_mass_solver = system.make_mass_solver();
        } else {
            M = system.mass->free_matrix(dofs);
            m_mass_solver = optimization::make_linear_solver("cholmod");
        }
        m_mass_solver->analyze_pattern(M);
        if (!m_mass_solver->factorize(M)) fail("the consistent mass matrix is not positive definite");
        m_mass_pattern = system.pattern;
    }
    VecX a_free = m_mass_solver->solve(dofs.restrict_to_free(force));
    if (m_mass_solver->solve_found_indefinite()) fail("the consistent mass matrix is not positive definite");
    if (m_mass_solver->solve_broke_down())
        fail("the accelerations of the consistent mass: the {} solver gave no solution (see its warning above)",
             m_mass_solver->name());
    if (shared) forget_unheld(system, a_free);
    dofs.scatter_free(a_free, a);
    return a;
}

}  // namespace sinew::time_integration
