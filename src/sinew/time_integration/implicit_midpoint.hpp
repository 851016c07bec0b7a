#pragma once
/// @file
/// The implicit midpoint rule as optimization: with u = (vₙ + vₙ₊₁)/2,
///     qₙ₊₁ = qₙ + h u,   M (u − vₙ) = −(h/2) ∇V(qₙ + (h/2) u)
/// is the incremental potential with q₀ = qₙ, ṽ = vₙ, c = h/2, w = 1 (a Backward Euler half
/// step to the midpoint), followed by qₙ₊₁ = 2 x_mid − qₙ, vₙ₊₁ = 2u − vₙ. Second order and
/// symplectic: it conserves quadratic invariants exactly and keeps the energy of nonlinear
/// bodies bounded. Fixed DOFs reach the midpoint of their prescribed motion at the half step.

#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

class ImplicitMidpoint final : public TimeIntegrator {
public:
    explicit ImplicitMidpoint(const optimization::OptimizerSettings& settings) : m_solver(settings) {}

    std::string_view name() const override { return "implicit_midpoint"; }
    bool is_implicit() const override { return true; }
    int order() const override { return 2; }
    StepReport step(const MechanicalSystem& system, State& state, double h) override;

private:
    ImplicitSolver m_solver;
};

}  // namespace sinew::time_integration
