// Time integrators on a linear oscillator with a known solution: one free vertex of mass m on a
// zero-rest-length spring of stiffness k (the elastic body around it is made negligibly soft),
// ω² = k/m. Per step, the oscillator's energy ½m|v|² + ½k|x − X|² changes by exactly
//   Backward Euler: 1/(1 + ω²h²)      forward Euler: (1 + ω²h²)
// and symplectic Euler keeps it bounded (it conserves a nearby quadratic form).

#include <cmath>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

/// A unit-cell box of edge 0.1 m (8 vertices, 6 tets sharing the diagonal 0–7), density
/// 1000: vertex 7 lies in all 6 tets, so its lumped mass is ρV/4 = 0.25 kg.
std::unique_ptr<simulation::Simulation> oscillator(const std::string& integrator, double k, double h)
{
    const std::string text = fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.1, 0.1, 0.1], "cells": [1, 1, 1]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": 1e-6, "poisson_ratio": 0.3, "density": 1000}}],
      "fixed": [{{"select": {{"indices": [0, 1, 2, 3, 4, 5, 6]}}}}],
      "loads": {{"gravity": [0, 0, 0],
                "springs": [{{"select": {{"indices": [7]}}, "target": [0, 0, 0], "relative": true, "stiffness": {}}}]}},
      "time": {{"integrator": "{}", "dt": {}, "duration": 100}},
      "solver": {{"tolerance": 1e-13}}
    }})", k, integrator, h);
    auto sim = testing::simulation_from_text(text);
    sim->state().q[3 * 7 + 0] += 0.01;  // pull the vertex 1 cm along x and let go
    sim->state().q[3 * 7 + 1] -= 0.004;
    return sim;
}

double oscillator_energy(const simulation::Simulation& sim, double k)
{
    const double m = sim.model().mass().vertex_masses()[7];
    const VecX& q = sim.state().q;
    const Vec3 u = q.segment<3>(21) - sim.model().rest_positions().segment<3>(21);
    return 0.5 * m * sim.state().v.segment<3>(21).squaredNorm() + 0.5 * k * u.squaredNorm();
}

TEST(Oscillator, LumpedMassOfTheCornerVertexIsAQuarterOfTheBox)
{
    auto sim = oscillator("backward_euler", 1.0, 0.01);
    EXPECT_NEAR(sim->model().mass().vertex_masses()[7], 0.25, 1e-12);
}

TEST(Oscillator, BackwardEulerDampsByTheAnalyticFactorPerStep)
{
    const double h = 0.01, m = 0.25;
    for (double omega_h : {0.3, 1.0, 4.0}) {
        const double k = m * std::pow(omega_h / h, 2);
        auto sim = oscillator("backward_euler", k, h);
        const double factor = 1 / (1 + omega_h * omega_h);
        double E = oscillator_energy(*sim, k);
        for (int step = 0; step < 8; ++step) {
            ASSERT_TRUE(sim->step().ok());
            const double E_next = oscillator_energy(*sim, k);
            EXPECT_NEAR(E_next / E, factor, 1e-6) << "ωh = " << omega_h << ", step " << step;
            E = E_next;
        }
    }
}

TEST(Oscillator, ForwardEulerGrowsByTheAnalyticFactorPerStep)
{
    const double h = 0.01, m = 0.25, omega_h = 0.5;
    const double k = m * std::pow(omega_h / h, 2);
    auto sim = oscillator("forward_euler", k, h);
    double E = oscillator_energy(*sim, k);
    for (int step = 0; step < 20; ++step) {
        ASSERT_TRUE(sim->step().ok());
        const double E_next = oscillator_energy(*sim, k);
        EXPECT_NEAR(E_next / E, 1 + omega_h * omega_h, 1e-6) << "step " << step;
        E = E_next;
    }
}

TEST(Oscillator, SymplecticEulerKeepsEnergyBounded)
{
    const double h = 0.01, m = 0.25, omega_h = 0.5;
    const double k = m * std::pow(omega_h / h, 2);
    auto sim = oscillator("symplectic_euler", k, h);
    const double E0 = oscillator_energy(*sim, k);
    double lowest = E0, highest = E0;
    for (int step = 0; step < 2000; ++step) {  // ≈ 160 periods
        ASSERT_TRUE(sim->step().ok());
        const double E = oscillator_energy(*sim, k);
        lowest = std::min(lowest, E);
        highest = std::max(highest, E);
    }
    // The conserved quadratic form differs from the energy by O(ωh): the energy oscillates
    // within a fixed band and does not drift.
    EXPECT_GT(lowest, (1 - omega_h) * E0);
    EXPECT_LT(highest, (1 + omega_h) * E0);
    EXPECT_GT(highest / lowest, 1.01);  // it does oscillate: the band is not trivially tight
}

}  // namespace
}  // namespace sinew
