#pragma once
/// @file
/// A time-stepping scheme: advances a State by one step of size h. Implicit schemes turn the
/// step into an Objective and minimize it; explicit ones evaluate forces.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <sinew/optimization/settings.hpp>
#include <sinew/time_integration/mechanical_system.hpp>
#include <sinew/time_integration/state.hpp>

namespace sinew::time_integration {

class TimeIntegrator {
public:
    virtual ~TimeIntegrator() = default;

    virtual std::string_view name() const = 0;
    virtual bool is_implicit() const = 0;
    /// Order of accuracy in time (0 for quasi-static).
    virtual int order() const = 0;
    /// Advances `state` from t to t + h. On DIVERGED the state is left unchanged.
    virtual StepReport step(const MechanicalSystem& system, State& state, double h) = 0;
};

/// Names accepted by make_integrator(): backward_euler, bdf2, newmark, implicit_midpoint,
/// quasi_static, forward_euler, symplectic_euler.
std::vector<std::string> available_integrators();

/// Options of the integrators that need them.
struct IntegratorOptions {
    optimization::OptimizerSettings optimizer;
    /// Backward Euler's initial guess: "previous" (q̇ᵗ) or "zero".
    std::string initial_guess = "previous";
    /// Quasi-static: the first solve ramps the loads in this many equal increments.
    int load_increments = 1;
    /// Newmark's parameters (¼, ½: the trapezoidal rule).
    double newmark_beta = 0.25;
    double newmark_gamma = 0.5;
};

/// Throws Error listing the available names if unknown.
std::unique_ptr<TimeIntegrator> make_integrator(std::string_view name, const IntegratorOptions& options);

/// True when the state is finite and no vertex has moved more than 10³·L from rest: the test
/// explicit schemes use to call a run diverged.
bool state_is_sane(const MechanicalSystem& system, const State& state);

}  // namespace sinew::time_integration
