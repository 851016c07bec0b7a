#pragma once
/// @file
/// The verification studies: convergence in time and space and energy behaviour, each a
/// function returning its numbers. The test suite runs them small (tests/integration), the
/// report generator (verification/run.sh → docs/verification.md) runs them fully.

#include <memory>
#include <string>
#include <vector>

#include <sinew/simulation/simulation.hpp>

namespace sinew::verification {

/// A Simulation from scene JSON text.
std::unique_ptr<simulation::Simulation> simulation_from_text(const std::string& json_text);

// ---- time ----

/// One free vertex (mass 0.25 kg) on a spring of stiffness m ω², released from `amplitude`
/// along x: x(t) = A cos ωt. The surrounding body is negligibly soft.
std::unique_ptr<simulation::Simulation> spring_oscillator(const std::string& integrator, double omega, double h,
                                                          double duration, double amplitude);

/// The oscillator's state error at T in the energy norm √(|x − x*|² + |v − v*|²/ω²), per step.
std::vector<double> oscillator_errors(const std::string& integrator, double omega, double duration,
                                      const std::vector<double>& steps);

/// Positions at `duration` of a Neo-Hookean beam (clamped at x = 0, released under gravity),
/// per time step.
std::vector<VecX> beam_positions(const std::string& integrator, double duration, const std::vector<double>& steps);

/// log₂(e(h)/e(h/2)) of errors at halved steps.
std::vector<double> observed_orders(const std::vector<double>& errors);

/// RMS ‖x_h − x_{h/2}‖ of successive solutions at halved steps (self-convergence).
std::vector<double> successive_differences(const std::vector<VecX>& solutions);

/// Total energy ½vᵀMv + V(q) of a linear elastic block (clamped at x = 0, no gravity),
/// released from a sheared shape, at every step (entry 0: initial).
std::vector<double> linear_body_energy(const std::string& integrator, double h, int steps);

// ---- space ----

/// A bar hanging under its own weight, small strain (linear elasticity, ν = 0), whose exact
/// displacement is u_z = ρg (z² − L²)/(2E): errors of the P1 solution.
struct BarErrors {
    double h;               ///< element size along the bar
    int tets;
    double l2_error;        ///< ‖u_h − u‖_L² / ‖u‖_L²
    double gradient_error;  ///< ‖∇u_h − ∇u‖_L² / ‖∇u‖_L²  (energy norm)
};
BarErrors hanging_bar(int cells_along);

/// A cantilever under its own weight at small load (linear elasticity): tip deflection
/// against Euler–Bernoulli qL⁴/(8EI) and Timoshenko qL⁴/(8EI) + qL²/(2κGA), κ = 5/6.
struct CantileverResult {
    int cells_along;
    int cells_across;
    int tets;
    double tip_deflection;
    double euler_bernoulli;
    double timoshenko;
};
CantileverResult cantilever_deflection(int cells_along, int cells_across);

}  // namespace sinew::verification
