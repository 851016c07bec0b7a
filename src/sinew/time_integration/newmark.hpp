#pragma once
/// @file
/// Implicit Newmark (β, γ) as optimization:
///     qₙ₊₁ = qₙ + h vₙ + h²((½ − β) aₙ + β aₙ₊₁),   vₙ₊₁ = vₙ + h((1 − γ) aₙ + γ aₙ₊₁)
/// Eliminating aₙ₊₁ = (vₙ₊₁ − v̂)/(γh) gives the incremental potential with ṽ = v̂ = vₙ +
/// h(1 − γ)aₙ, c = βh/γ, q₀ = x̂ − c v̂ (x̂ = qₙ + h vₙ + h²(½ − β)aₙ) and w = γ²/β, whose
/// stationarity is exactly M aₙ₊₁ = −∇V(qₙ₊₁). The default β = ¼, γ = ½ (the trapezoidal rule)
/// is second order and conserves the energy of a linear elastic body; γ > ½ adds numerical
/// damping (first order). Requires β > 0 and γ > 0.
///
/// aₙ is carried from step to step; the first step (or one whose state was changed from
/// outside) computes it from the forces. Error estimate (Zienkiewicz & Xie 1991):
/// e = |β − 1/6| h² ‖aₙ₊₁ − aₙ‖, reported as an RMS fraction of L.

#include <sinew/time_integration/acceleration.hpp>
#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

class Newmark final : public TimeIntegrator {
public:
    /// Throws Error unless β > 0 and γ > 0.
    Newmark(const optimization::OptimizerSettings& settings, double beta, double gamma);

    std::string_view name() const override { return "newmark"; }
    bool is_implicit() const override { return true; }
    int order() const override { return m_gamma == 0.5 ? 2 : 1; }
    StepReport step(const MechanicalSystem& system, State& state, double h) override;
    std::string save_history(const WholeVector& whole) const override
    {
    return HistoryWriter(whole).state(m_last).vector(m_a).integer(m_have_history ? 1 : 0).bytes();
    }
    void load_history(std::string_view history) override
    {
        if (history.empty()) return;  // a checkpoint from before the first step
    HistoryReader r(history);
    m_last = r.state();
    m_a = r.vector();
    m_have_history = r.integer() != 0;
    r.finish();
    }

private:
    ImplicitSolver m_solver;
    AccelerationSolver m_acceleration;
    double m_beta;
    double m_gamma;
    State m_last;  // the state this scheme produced last
    VecX m_a;      // its acceleration
    bool m_have_history = false;
};

}  // namespace sinew::time_integration
