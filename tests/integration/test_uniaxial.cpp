// Quasi-static uniaxial stretch of a Neo-Hookean bar against its closed form. Rollers on the
// three min faces and the x_max face pulled along x only leave the bar free to contract
// sideways, so the exact solution is homogeneous: F = diag(s, t, t) with the lateral stretch t
// solving P₂₂ = μ(t − 1/t) + λ ln(s t²)/t = 0, and the nominal stress
// P₁₁ = μ(s − 1/s) + λ ln(s t²)/s times the rest area is the force on the pulled face.

#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/materials/lame.hpp>

#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

TEST(UniaxialStretch, NeoHookeanBarMatchesTheClosedForm)
{
    const double E = 1e6, nu = 0.3, s = 1.5, area = 0.2 * 0.2;
    auto sim = testing::simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [1, 0.2, 0.2], "cells": [5, 2, 2]}}}},
      "materials": [{{"model": "neo_hookean", "youngs_modulus": {}, "poisson_ratio": {}}}],
      "fixed": [{{"select": {{"side": "x_min"}}, "axes": "x"}},
                {{"select": {{"side": "y_min"}}, "axes": "y"}},
                {{"select": {{"side": "z_min"}}, "axes": "z"}}],
      "prescribed": [{{"select": {{"side": "x_max"}}, "axes": "x",
                      "keyframes": [{{"time": 1, "translation": [{}, 0, 0]}}]}}],
      "loads": {{"gravity": [0, 0, 0]}},
      "time": {{"integrator": "quasi_static", "dt": 0.25, "duration": 1}},
      "solver": {{"tolerance": 1e-12}}
    }})", E, nu, s - 1));
    for (int step = 0; step < 4; ++step) ASSERT_TRUE(sim->step().ok()) << "step " << step;

    const auto lame = materials::lame_from_young_poisson(E, nu);
    const double mu = lame.mu, lambda = lame.lambda;
    double t = 1;  // Newton on P₂₂(t) = 0
    for (int i = 0; i < 50; ++i) {
        const double f = mu * (t - 1 / t) + lambda * std::log(s * t * t) / t;
        const double df = mu * (1 + 1 / (t * t)) + lambda * (2 - std::log(s * t * t)) / (t * t);
        t -= f / df;
    }
    const double P11 = mu * (s - 1 / s) + lambda * std::log(s * t * t) / s;

    const Mat3 F_exact = Vec3(s, t, t).asDiagonal();
    double worst = 0;
    for (const Mat3& F : sim->model().elastic().deformation_gradients(sim->state().q))
        worst = std::max(worst, (F - F_exact).norm());
    EXPECT_LT(worst, 1e-8) << "lateral stretch t = " << t;

    // Reaction on the pulled face: the x components of the internal forces there.
    VecX g = VecX::Zero(sim->state().q.size());
    sim->model().elastic().add_gradient(sim->state().q, 1.0, g);
    double reaction = 0;
    const auto& X = sim->model().mesh().X;
    for (int v = 0; v < X.rows(); ++v)
        if (X(v, 0) > 1 - 1e-9) reaction += g[3 * v];
    EXPECT_NEAR(reaction, P11 * area, 1e-7 * P11 * area);
}

// Newton converges quadratically on a smooth FEM problem (quasi-static cantilever sag).
TEST(UniaxialStretch, NewtonConvergesQuadraticallyOnAQuasiStaticBeam)
{
    auto sim = testing::simulation_from_text(R"({
      "mesh": {"box": {"max": [1, 0.1, 0.1], "cells": [10, 2, 2]}},
      "materials": [{"model": "neo_hookean", "youngs_modulus": 1e7, "poisson_ratio": 0.4, "density": 1000}],
      "fixed": [{"select": {"side": "x_min"}}],
      "time": {"integrator": "quasi_static", "dt": 1, "duration": 1},
      "solver": {"tolerance": 1e-11}
    })");
    const auto report = sim->step();
    ASSERT_TRUE(report.ok()) << report.message;
    std::vector<double> r;
    for (const auto& record : report.solve.history) r.push_back(record.measure);
    r.push_back(report.solve.measure);
    // The last two iterations are in the asymptotic regime: r_{k+1} ≤ C r_k².
    ASSERT_GE(r.size(), 4u);
    for (std::size_t k = r.size() - 3; k + 1 < r.size(); ++k)
        EXPECT_LT(r[k + 1], 100 * r[k] * r[k]) << r[k] << " → " << r[k + 1];
    // Energy never rises across accepted iterations.
    for (std::size_t k = 1; k < report.solve.history.size(); ++k)
        EXPECT_LE(report.solve.history[k].energy, report.solve.history[k - 1].energy);
}

}  // namespace
}  // namespace sinew
