#pragma once
/// @file
/// Accelerations a = M⁻¹(−∇V(q)) on the free DOFs, for explicit schemes and for Newmark's
/// initial acceleration. With a consistent mass, M_ff is factorized once per pattern: the
/// whole M_ff by CHOLMOD, or, where the system's pattern is a process's share
/// (MechanicalSystem::make_mass_solver), the share by the processes' solver.

#include <memory>

#include <sinew/optimization/linear_solver.hpp>
#include <sinew/time_integration/mechanical_system.hpp>

namespace sinew::time_integration {

class AccelerationSolver {
public:
    /// 3#V accelerations at positions q: free entries M⁻¹f, fixed entries 0 (coupling of
    /// prescribed accelerations through a consistent mass is neglected: exact for fixed DOFs at
    /// rest).
    VecX acceleration(const MechanicalSystem& system, const VecX& q);

private:
    std::unique_ptr<optimization::LinearSolver> m_mass_solver;  // consistent mass only
    const fem::HessianPattern* m_mass_pattern = nullptr;
};

}  // namespace sinew::time_integration
