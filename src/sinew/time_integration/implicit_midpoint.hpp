#pragma once
/// @file
/// The implicit midpoint rule as optimization: with u = (vₙ + vₙ₊₁)/2,
///     qₙ₊₁ = qₙ + h u,   M (u − vₙ) = −(h/2) ∇V(qₙ + (h/2) u)
/// is the incremental potential with q₀ = qₙ, ṽ = vₙ, c = h/2, w = 1 (a Backward Euler half
/// step to the midpoint), followed by qₙ₊₁ = 2 x_mid − qₙ, vₙ₊₁ = 2u − vₙ. Second order and
/// symplectic: it conserves quadratic invariants exactly and keeps the energy of nonlinear
/// bodies bounded. Fixed DOFs reach the midpoint of their prescribed motion at the half step.
/// Contact and friction are evaluated at the step's end instead (TermAtStepEnd): the barrier
/// keeps clear what it is evaluated at, and the end is what the next step starts from.

#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

/// A term that acts on the step's end (PotentialTerm::acts_on_step_end: contact, friction) as
/// a function of the midpoint x of a step from qₙ: T(2x − qₙ), with gradient 2∇T and Hessian
/// 4∇²T there, and the step bound of the end's motion, 2 dx. The step objective then holds
/// −h∇T(qₙ₊₁) in its stationarity condition, M(u − vₙ) + (h/2)∇V(x_mid) + h∇T(qₙ₊₁) = 0.
class TermAtStepEnd final : public energies::PotentialTerm {
public:
    /// @param term, start  outlive this (start: qₙ, 3#V)
    TermAtStepEnd(const energies::PotentialTerm& term, const VecX& start) : m_term(term), m_start(start) {}
    std::string_view name() const override { return m_term.name(); }
    double value(const VecX& x) const override;
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient, const fem::HessianPattern& pattern,
                              std::span<double> values, materials::PsdProjection projection) const override;
    double max_step_size(const VecX& x, const VecX& dx) const override;
    bool acts_on_step_end() const override { return true; }

private:
    VecX end(const VecX& x) const { return 2 * x - m_start; }

    const energies::PotentialTerm& m_term;
    const VecX& m_start;
};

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
