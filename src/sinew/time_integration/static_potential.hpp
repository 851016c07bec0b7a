#pragma once
/// @file
/// The objective of a quasi-static solve: V(x) over the free positions, the fixed DOFs at
/// their prescribed positions. Equilibrium is its minimizer (∇V = 0 on the free DOFs).

#include <sinew/optimization/objective.hpp>
#include <sinew/time_integration/mechanical_system.hpp>

namespace sinew::time_integration {

class StaticPotential final : public optimization::Objective {
public:
    /// @param system  the body;  @param q_fixed  3#V positions, fixed entries prescribed
    StaticPotential(const MechanicalSystem& system, const VecX& q_fixed);

    int num_variables() const override { return m_system.dofs().num_free(); }
    double value(const VecX& x_free) override;
    void gradient(const VecX& x_free, VecX& g) override;
    void gradient_hessian(const VecX& x_free, VecX& g, optimization::SparseMatrix& H) override;
    bool convexified_hessian(const VecX& x_free, optimization::SparseMatrix& H) override;
    double max_step_size(const VecX& x_free, const VecX& dx_free) override;
    double stopping_measure(const VecX& x_free, const VecX& g) override;
    double value_scale(const VecX& x_free, double value) override;
    /// Where the potential is a process's part: over the DOFs it counts, summed over the
    /// processes (MechanicalSystem::counted_free_dofs); end_minimization() marks the
    /// entries the process does not hold (forget_unheld).
    double dot(const VecX& a, const VecX& b) override { return free_dot(m_system, a, b); }
    bool all_finite(const VecX& a) override { return free_all_finite(m_system, a); }
    void end_minimization(VecX& x) override { forget_unheld(m_system, x); }

    /// 3#V positions with the free entries from x_free.
    const VecX& positions(const VecX& x_free);

private:
    void assemble(const VecX& free, VecX& g, optimization::SparseMatrix& H, materials::PsdProjection projection);

    const MechanicalSystem& m_system;
    VecX m_x;
};

}  // namespace sinew::time_integration
