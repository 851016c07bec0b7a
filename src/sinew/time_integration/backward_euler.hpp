#pragma once
/// @file
/// Backward (implicit) Euler as optimization: v* = argmin ½(v − q̇ᵗ)ᵀM(v − q̇ᵗ) + V(qᵗ + h v),
/// qᵗ⁺¹ = qᵗ + h v*, q̇ᵗ⁺¹ = v*. Unconditionally stable; damps high frequencies (a linear
/// oscillator's amplitude shrinks by 1/√(1 + (ωh)²) per step).

#include <vector>

#include <sinew/optimization/minimizer.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

class BackwardEuler final : public TimeIntegrator {
public:
    /// @param initial_guess  "previous" (v⁰ = q̇ᵗ) or "zero"
    BackwardEuler(const optimization::OptimizerSettings& settings, std::string initial_guess);

    std::string_view name() const override { return "backward_euler"; }
    bool is_implicit() const override { return true; }
    StepReport step(const MechanicalSystem& system, State& state, double h) override;

    optimization::Minimizer& minimizer() { return m_minimizer; }

private:
    optimization::Minimizer m_minimizer;
    bool m_zero_guess;
    std::vector<double> m_mass_values;  // M in the pattern's layout, computed once per pattern
    const fem::HessianPattern* m_mass_pattern = nullptr;
};

/// M's free-DOF entries laid out as the nonzeros of pattern.make_matrix().
std::vector<double> mass_hessian_values(const MechanicalSystem& system);

}  // namespace sinew::time_integration
