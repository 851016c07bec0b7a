#pragma once
/// @file
/// Convergence studies shared by the verification tests and the verification report: a
/// linear oscillator with a known solution and a swinging Neo-Hookean beam, run at a sequence
/// of halved time steps.

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "support/scene_fixture.hpp"

namespace sinew::testing {

/// One free vertex (mass 0.25 kg) on a spring of stiffness k = m ω², pulled by `amplitude`
/// along x and released: x(t) = amplitude·cos(ωt). The surrounding body is negligibly soft.
inline std::unique_ptr<simulation::Simulation> spring_oscillator(const std::string& integrator, double omega,
                                                                 double h, double duration, double amplitude)
{
    const double k = 0.25 * omega * omega;
    auto sim = simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.1, 0.1, 0.1], "cells": [1, 1, 1]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": 1e-9, "poisson_ratio": 0.3, "density": 1000}}],
      "fixed": [{{"select": {{"indices": [0, 1, 2, 3, 4, 5, 6]}}}}],
      "loads": {{"gravity": [0, 0, 0],
                "springs": [{{"select": {{"indices": [7]}}, "target": [0, 0, 0], "relative": true, "stiffness": {}}}]}},
      "time": {{"integrator": "{}", "dt": {}, "duration": {}, "max_splits": 0}},
      "solver": {{"tolerance": 1e-14, "relative_tolerance": 0}}
    }})", k, integrator, h, duration));
    sim->state().q[21] += amplitude;
    return sim;
}

/// The oscillator's state error at T in the energy norm, √(|x − x*|² + |v − v*|²/ω²) with
/// x* = A cos ωT, v* = −Aω sin ωT, for each time step in `steps`. (Position alone would hide
/// the leading phase error at whole periods, where cos′ vanishes.)
inline std::vector<double> oscillator_errors(const std::string& integrator, double omega, double duration,
                                             const std::vector<double>& steps)
{
    std::vector<double> errors;
    for (double h : steps) {
        auto sim = spring_oscillator(integrator, omega, h, duration, 0.01);
        const int n = static_cast<int>(std::llround(duration / h));
        for (int i = 0; i < n; ++i) sim->step();
        const double X = sim->model().rest_positions()[21];
        const double dx = sim->state().q[21] - X - 0.01 * std::cos(omega * duration);
        const double dv = sim->state().v[21] + 0.01 * omega * std::sin(omega * duration);
        errors.push_back(std::sqrt(dx * dx + dv * dv / (omega * omega)));
    }
    return errors;
}

/// A Neo-Hookean beam clamped at one end, released from rest under gravity: the positions at
/// `duration` for each time step in `steps`.
inline std::vector<VecX> beam_positions(const std::string& integrator, double duration,
                                        const std::vector<double>& steps)
{
    std::vector<VecX> result;
    for (double h : steps) {
        auto sim = simulation_from_text(fmt::format(R"({{
          "mesh": {{"box": {{"max": [1, 0.1, 0.1], "cells": [8, 1, 1]}}}},
          "materials": [{{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 1000}}],
          "fixed": [{{"select": {{"side": "x_min"}}}}],
          "time": {{"integrator": "{}", "dt": {}, "duration": {}, "max_splits": 0}},
          "solver": {{"tolerance": 1e-13}}
        }})", integrator, h, duration));
        const int n = static_cast<int>(std::llround(duration / h));
        for (int i = 0; i < n; ++i) sim->step();
        result.push_back(sim->state().q);
    }
    return result;
}

/// Observed orders log₂(e(h)/e(h/2)) of a sequence of errors at halved steps.
inline std::vector<double> observed_orders(const std::vector<double>& errors)
{
    std::vector<double> orders;
    for (std::size_t i = 0; i + 1 < errors.size(); ++i) orders.push_back(std::log2(errors[i] / errors[i + 1]));
    return orders;
}

/// Self-convergence: errors ‖x_h − x_{h/2}‖ of a sequence of solutions at halved steps.
inline std::vector<double> successive_differences(const std::vector<VecX>& solutions)
{
    std::vector<double> differences;
    for (std::size_t i = 0; i + 1 < solutions.size(); ++i)
        differences.push_back((solutions[i] - solutions[i + 1]).norm() / std::sqrt(double(solutions[i].size())));
    return differences;
}

}  // namespace sinew::testing
