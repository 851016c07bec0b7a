#pragma once
/// @file
/// Backward (implicit) Euler as optimization: v* = argmin ½(v − q̇ᵗ)ᵀM(v − q̇ᵗ) + V(qᵗ + h v),
/// qᵗ⁺¹ = qᵗ + h v*, q̇ᵗ⁺¹ = v*. First order, unconditionally stable; damps high frequencies (a
/// linear oscillator's energy shrinks by 1/(1 + (ωh)²) per step).

#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

class BackwardEuler final : public TimeIntegrator {
public:
    /// @param initial_guess  "previous" (v⁰ = q̇ᵗ) or "zero"
    BackwardEuler(const optimization::OptimizerSettings& settings, const std::string& initial_guess);

    std::string_view name() const override { return "backward_euler"; }
    bool is_implicit() const override { return true; }
    int order() const override { return 1; }
    StepReport step(const MechanicalSystem& system, State& state, double h) override;

private:
    ImplicitSolver m_solver;
    bool m_zero_guess;
};

}  // namespace sinew::time_integration
