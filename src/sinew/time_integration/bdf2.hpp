#pragma once
/// @file
/// BDF2, the second-order backward differentiation formula, as optimization:
///     qₙ₊₁ = (4qₙ − qₙ₋₁)/3 + (2h/3) vₙ₊₁,   vₙ₊₁ = (4vₙ − vₙ₋₁)/3 + (2h/3) aₙ₊₁
/// i.e. the incremental potential with q₀ = (4qₙ − qₙ₋₁)/3, ṽ = (4vₙ − vₙ₋₁)/3, c = 2h/3, w = 1.
/// Second order and L-stable: it damps far less than Backward Euler at resolved frequencies.
/// The first step (or any step whose previous state is not the one this scheme produced, or
/// whose h differs) is a Backward Euler step.
///
/// Error estimate: with the quadratic extrapolation x̂ = 3qₙ − 3qₙ₋₁ + qₙ₋₂ (error −h³q‴),
/// BDF2's local error −(2/9)h³q‴ ≈ (2/9)(qₙ₊₁ − x̂), reported as an RMS fraction of L.

#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

class Bdf2 final : public TimeIntegrator {
public:
    explicit Bdf2(const optimization::OptimizerSettings& settings) : m_solver(settings) {}

    std::string_view name() const override { return "bdf2"; }
    bool is_implicit() const override { return true; }
    int order() const override { return 2; }
    StepReport step(const MechanicalSystem& system, State& state, double h) override;
    std::string save_history(const WholeVector& whole) const override
    {
    return HistoryWriter(whole).state(m_last).state(m_previous).vector(m_before_previous).number(m_h).integer(m_history).bytes();
    }
    void load_history(std::string_view history) override
    {
        if (history.empty()) return;  // a checkpoint from before the first step
    HistoryReader r(history);
    m_last = r.state();
    m_previous = r.state();
    m_before_previous = r.vector();
    m_h = r.number();
    m_history = static_cast<int>(r.integer());
    r.finish();
    }

private:
    ImplicitSolver m_solver;
    State m_last;            // the state this scheme produced last (to detect outside changes)
    State m_previous;        // qₙ₋₁, vₙ₋₁
    VecX m_before_previous;  // qₙ₋₂, for the error estimate
    double m_h = 0;
    int m_history = 0;       // consecutive steps of this h on record (0: none)
};

}  // namespace sinew::time_integration
