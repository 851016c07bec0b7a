#pragma once
/// @file
/// Quasi-static equilibrium: each step minimizes V(x) with the boundary conditions of its end
/// time, inertia dropped. The first solve can ramp the loads in increments, which keeps
/// Newton in its basin under heavy loads.

#include <sinew/optimization/minimizer.hpp>
#include <sinew/time_integration/time_integrator.hpp>

namespace sinew::time_integration {

class QuasiStatic final : public TimeIntegrator {
public:
    /// @param load_increments  ≥ 1: equal load increments of the first solve
    QuasiStatic(const optimization::OptimizerSettings& settings, int load_increments);

    std::string_view name() const override { return "quasi_static"; }
    bool is_implicit() const override { return true; }
    int order() const override { return 0; }
    /// Velocities become (qᵗ⁺¹ − qᵗ)/h.
    StepReport step(const MechanicalSystem& system, State& state, double h) override;
    /// Whether the load ramp of the first step is still to come.
    std::string save_history(const WholeVector& /*whole*/) const override { return HistoryWriter().integer(m_first_step ? 1 : 0).bytes(); }
    void load_history(std::string_view history) override
    {
        if (history.empty()) return;
        HistoryReader r(history);
        m_first_step = r.integer() != 0;
        r.finish();
    }

private:
    optimization::Minimizer m_minimizer;
    int m_load_increments;
    bool m_first_step = true;
};

}  // namespace sinew::time_integration
