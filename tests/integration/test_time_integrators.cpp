// The time-integrator family against theory: observed orders of accuracy on a linear
// oscillator (exact solution) and on a nonlinear beam (self-convergence), energy behaviour on a
// linear elastic body, and adaptive step splitting.

#include <cmath>
#include <numbers>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include "support/time_studies.hpp"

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
        const auto errors = testing::oscillator_errors(scheme.integrator, omega, 1.125, steps);
        const auto orders = testing::observed_orders(errors);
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
        const auto solutions = testing::beam_positions(scheme.integrator, 0.2, steps);
        const auto differences = testing::successive_differences(solutions);
        const auto orders = testing::observed_orders(differences);
        EXPECT_NEAR(orders.back(), scheme.order, 0.25) << scheme.integrator << ": differences "
                                                        << differences[0] << ", " << differences[1] << ", "
                                                        << differences[2];
    }
}

/// A linear elastic block held at its base, released from a stretched shape with no gravity:
/// the total energy ½vᵀMv + V(q) along the run.
std::vector<double> linear_body_energy(const std::string& integrator, int steps)
{
    auto sim = testing::simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.4, 0.1, 0.1], "cells": [4, 1, 1]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 1000}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}],
      "loads": {{"gravity": [0, 0, 0]}},
      "time": {{"integrator": "{}", "dt": 0.005, "duration": 10}},
      "solver": {{"tolerance": 1e-14}}
    }})", integrator));
    VecX& q = sim->state().q;
    const VecX& X = sim->model().rest_positions();
    for (int v = 0; v < q.size() / 3; ++v)
        if (X[3 * v] > 1e-9) q[3 * v + 1] += 0.05 * X[3 * v];  // shear the free part
    std::vector<double> energy;
    auto total = [&] { return sim->model().mass().kinetic_energy(sim->state().v) + sim->model().potential().value(q); };
    energy.push_back(total());
    for (int i = 0; i < steps; ++i) {
        EXPECT_TRUE(sim->step().ok());
        energy.push_back(total());
    }
    return energy;
}

TEST(EnergyBehaviour, NewmarkAndMidpointConserveBackwardEulerDissipatesBdf2DampsLess)
{
    const int steps = 200;
    for (const std::string integrator : {"newmark", "implicit_midpoint"}) {
        const auto energy = linear_body_energy(integrator, steps);
        double drift = 0;
        for (double e : energy) drift = std::max(drift, std::abs(e / energy.front() - 1));
        EXPECT_LT(drift, 1e-7) << integrator << " on a linear body";
    }
    const auto be = linear_body_energy("backward_euler", steps);
    for (std::size_t i = 1; i < be.size(); ++i) EXPECT_LT(be[i], be[i - 1]) << "backward Euler, step " << i;
    const auto bdf2 = linear_body_energy("bdf2", steps);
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
