// The time-integrator family against theory: observed orders of accuracy on a linear
// oscillator (exact solution) and on a nonlinear beam (self-convergence), energy behaviour on a
// linear elastic body, and adaptive step splitting.

#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "studies.hpp"
#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

struct Expected {
    std::string integrator;
    double order;
};

const std::vector<Expected> SCHEMES = {
    {"backward_euler", 1}, {"bdf2", 2}, {"newmark", 2}, {"implicit_midpoint", 2}, {"symplectic_euler", 1}};

TEST(TimeOrder, LinearOscillatorConvergesAtEachSchemesOrder)
{
    const double omega = 2 * std::numbers::pi;  // period 1 s
    const std::vector<double> steps = {1.0 / 40, 1.0 / 80, 1.0 / 160, 1.0 / 320};
    for (const Expected& scheme : SCHEMES) {
        // 1⅛ periods: at whole periods symplectic Euler's O(h) error term cancels.
        const auto errors = verification::oscillator_errors(scheme.integrator, omega, 1.125, steps);
        const auto orders = verification::observed_orders(errors);
        // Every pair near the theory, the finest (most asymptotic) pair closely.
        for (std::size_t i = 0; i < orders.size(); ++i)
            EXPECT_NEAR(orders[i], scheme.order, i + 1 == orders.size() ? 0.1 : 0.2)
                << scheme.integrator << ": h = " << steps[i] << " → " << steps[i + 1] << ", errors "
                << errors[i] << " → " << errors[i + 1];
    }
}

TEST(TimeOrder, NonlinearBeamSelfConvergesAtEachSchemesOrder)
{
    const std::vector<double> steps = {0.02, 0.01, 0.005, 0.0025};
    for (const Expected& scheme : SCHEMES) {
        if (scheme.integrator == "symplectic_euler") continue;  // unstable at these steps
        const auto solutions = verification::beam_positions(scheme.integrator, 0.2, steps);
        const auto differences = verification::successive_differences(solutions);
        const auto orders = verification::observed_orders(differences);
        EXPECT_NEAR(orders.back(), scheme.order, 0.25) << scheme.integrator << ": differences "
                                                        << differences[0] << ", " << differences[1] << ", "
                                                        << differences[2];
    }
}

TEST(EnergyBehaviour, NewmarkAndMidpointConserveBackwardEulerDissipatesBdf2DampsLess)
{
    const int steps = 200;
    for (const std::string integrator : {"newmark", "implicit_midpoint"}) {
        const auto energy = verification::linear_body_energy(integrator, 0.005, steps);
        ASSERT_EQ(energy.size(), std::size_t(steps + 1)) << integrator;
        double drift = 0;
        for (double e : energy) drift = std::max(drift, std::abs(e / energy.front() - 1));
        EXPECT_LT(drift, 1e-7) << integrator << " on a linear body";
    }
    const auto be = verification::linear_body_energy("backward_euler", 0.005, steps);
    ASSERT_EQ(be.size(), std::size_t(steps + 1));
    for (std::size_t i = 1; i < be.size(); ++i) EXPECT_LT(be[i], be[i - 1]) << "backward Euler, step " << i;
    const auto bdf2 = verification::linear_body_energy("bdf2", 0.005, steps);
    EXPECT_LT(bdf2.back(), bdf2.front());
    EXPECT_GT(bdf2.back() / bdf2.front(), be.back() / be.front()) << "BDF2 should dissipate less";
}

TEST(AdaptiveSteps, FailedStepsAreSplitAndTheStepGridStaysExact)
{
    // One Newton iteration is not enough for this step; halves (and quarters) are.
    auto sim = testing::simulation_from_text(R"({
      "mesh": {"box": {"max": [1, 0.1, 0.1], "cells": [6, 1, 1]}},
      "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3}],
      "fixed": [{"select": {"side": "x_min"}}],
      "time": {"dt": 0.05, "duration": 0.1, "max_splits": 6},
      "solver": {"max_iterations": 2}
    })");
    const auto report = sim->step();
    EXPECT_TRUE(report.ok()) << report.message;
    EXPECT_GT(report.substeps, 1);
    EXPECT_EQ(sim->state().t, 0.05);

    auto strict = testing::simulation_from_text(R"({
      "mesh": {"box": {"max": [1, 0.1, 0.1], "cells": [6, 1, 1]}},
      "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3}],
      "fixed": [{"select": {"side": "x_min"}}],
      "time": {"dt": 0.05, "duration": 0.1, "max_splits": 0},
      "solver": {"max_iterations": 2}
    })");
    const auto unsplit = strict->step();
    EXPECT_FALSE(unsplit.ok()) << "without splitting the step must report it did not converge";
    EXPECT_EQ(unsplit.substeps, 1);
}

TEST(AdaptiveSteps, ErrorControlSplitsInaccurateSecondOrderSteps)
{
    auto run = [](double tolerance) {
        auto sim = testing::simulation_from_text(fmt::format(R"({{
          "mesh": {{"box": {{"max": [1, 0.1, 0.1], "cells": [6, 1, 1]}}}},
          "materials": [{{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3}}],
          "fixed": [{{"select": {{"side": "x_min"}}}}],
          "time": {{"integrator": "newmark", "dt": 0.04, "duration": 0.4, "error_tolerance": {}}}
        }})", tolerance));
        int substeps = 0;
        double worst = 0;
        for (int i = 0; i < 10; ++i) {
            const auto report = sim->step();
            substeps += report.substeps;
            worst = std::max(worst, report.error_estimate);
        }
        return std::make_pair(substeps, worst);
    };
    const auto [loose_substeps, loose_error] = run(0);
    const auto [tight_substeps, tight_error] = run(1e-5);
    EXPECT_EQ(loose_substeps, 10);
    EXPECT_GT(loose_error, 1e-5) << "the test needs steps that trip the tolerance";
    EXPECT_GT(tight_substeps, 10);
    EXPECT_LE(tight_error, 1e-5 * 1.0001);
}

}  // namespace
}  // namespace sinew

namespace sinew {
namespace {

// Spatial convergence of P1 tets on a bar under self-weight (exact quadratic displacement):
// the L² error falls as h², the energy-norm (gradient) error as h.
TEST(SpaceOrder, HangingBarConvergesAtTheP1Rates)
{
    std::vector<double> l2, gradient;
    for (int n : {4, 8, 16}) {
        const auto e = verification::hanging_bar(n);
        l2.push_back(e.l2_error);
        gradient.push_back(e.gradient_error);
    }
    const auto l2_orders = verification::observed_orders(l2);
    const auto gradient_orders = verification::observed_orders(gradient);
    EXPECT_NEAR(l2_orders.back(), 2.0, 0.15) << l2[0] << " " << l2[1] << " " << l2[2];
    EXPECT_NEAR(gradient_orders.back(), 1.0, 0.1) << gradient[0] << " " << gradient[1] << " " << gradient[2];
}

// A cantilever's tip deflection under small load approaches beam theory from below as the
// mesh is refined (linear tets are too stiff in bending on coarse meshes).
TEST(SpaceOrder, CantileverApproachesBeamTheoryUnderRefinement)
{
    const auto coarse = verification::cantilever_deflection(10, 1);
    const auto fine = verification::cantilever_deflection(20, 2);
    EXPECT_LT(coarse.tip_deflection, fine.tip_deflection);
    EXPECT_LT(fine.tip_deflection, fine.timoshenko);
    EXPECT_GT(fine.tip_deflection, 0.5 * fine.euler_bernoulli);
}

}  // namespace
}  // namespace sinew
