#pragma once
/// @file
/// The part every implicit scheme shares: minimizing the incremental potential
///     E(v) = ½ (v − ṽ)ᵀ M (v − ṽ) + w·V(q₀ + c·v)
/// for one step. A scheme is its choice of (q₀, ṽ, c, w) and its update from the minimizer
/// v* (docs/solver.md):
///
///     scheme            q₀                              ṽ                       c        w
///     Backward Euler    qₙ                              vₙ                      h        1
///     BDF2              (4qₙ − qₙ₋₁)/3                  (4vₙ − vₙ₋₁)/3          2h/3     1
///     Newmark (β, γ)    x̂ − c·v̂                        v̂                      βh/γ     γ²/β
///     implicit midpoint qₙ                              vₙ                      h/2      1
///
/// with Newmark's predictors x̂ = qₙ + h vₙ + h²(½ − β)aₙ, v̂ = vₙ + h(1 − γ)aₙ. The Minimizer
/// lives here, so the symbolic factorization is shared by all the steps of a run.

#include <sinew/optimization/minimizer.hpp>
#include <sinew/time_integration/incremental_potential.hpp>
#include <sinew/time_integration/state.hpp>
#include <sinew/time_integration/mechanical_system.hpp>

namespace sinew::time_integration {

/// The minimizer v* of one step's incremental potential and where it leads.
struct ImplicitResult {
    VecX v;  ///< 3#V velocities v* (fixed DOFs: those reaching their targets)
    VecX x;  ///< 3#V positions q₀ + c·v*
};

class ImplicitSolver {
public:
    explicit ImplicitSolver(const optimization::OptimizerSettings& settings) : m_minimizer(settings) {}

    /// Minimizes E from the initial guess v_guess (3#V; its fixed entries are ignored).
    /// @param q_target  3#V positions whose fixed entries x must reach
    /// @param q_start   3#V positions at the start of the step: where the solve starts instead
    ///                  when the guess is infeasible (E infinite there: a barrier crossed, an
    ///                  element inverted), since the start of a step is feasible by construction
    /// Fills report.solve and report.status (OK, NOT_CONVERGED; DIVERGED when the objective
    /// is not finite at the guess nor at q_start, or the result is not sane). `result` is
    /// valid unless DIVERGED. q_target and v_guess are taken by value (move them in) and freed
    /// once the objective and its start are set up: no copy of them lives through the
    /// minimization, where a step's memory peaks (the factorization or the KSP solve).
    void solve(const MechanicalSystem& system, const VecX& q0, const VecX& v_tilde, double c, double w,
               VecX q_target, VecX v_guess, const VecX& q_start, ImplicitResult& result, StepReport& report);

    optimization::Minimizer& minimizer() { return m_minimizer; }

private:
    optimization::Minimizer m_minimizer;
    MassEntries m_mass_entries;  // computed once per pattern
    const fem::HessianPattern* m_mass_pattern = nullptr;
};

}  // namespace sinew::time_integration
