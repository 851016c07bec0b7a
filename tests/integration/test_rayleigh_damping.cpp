// Rayleigh damping as a dissipation term of the step objective (time_integration/
// rayleigh_damping.hpp): a damped linear oscillator follows Backward Euler's damped recurrence
// exactly, every step's energy drop is the damping work plus Backward Euler's own numerical
// dissipation, and the objective's gradient and Hessian still match finite differences.

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/incremental_potential.hpp>

#include "support/finite_difference.hpp"
#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

constexpr int VERTEX = 7;  // the free corner of the unit-cell box, in all 6 tets

/// One free vertex (7) of a unit-cell box of edge 0.1 m, density 1000 (lumped mass 0.25 kg),
/// held by its elastic stiffness K₇₇ (linear material) or, with a negligibly soft body, by a
/// spring of stiffness k.
std::unique_ptr<simulation::Simulation> oscillator(double youngs_modulus, double spring, double alpha, double beta,
                                                   double h)
{
    return testing::simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.1, 0.1, 0.1], "cells": [1, 1, 1]}}}},
      "materials": [{{"model": "linear", "youngs_modulus": {}, "poisson_ratio": 0.3, "density": 1000}}],
      "fixed": [{{"select": {{"indices": [0, 1, 2, 3, 4, 5, 6]}}}}],
      "loads": {{"gravity": [0, 0, 0], "springs": [{}]}},
      "time": {{"integrator": "backward_euler", "dt": {}, "duration": 100}},
      "damping": {{"mass": {}, "stiffness": {}}},
      "solver": {{"tolerance": 1e-13}}
    }})", youngs_modulus,
        spring > 0 ? fmt::format(R"({{"select": {{"indices": [7]}}, "target": [0, 0, 0], "relative": true, "stiffness": {}}})", spring) : "",
        h, alpha, beta));
}

/// Backward Euler on u'' = −ω² u − γ u' (γ = α + β ω², the mode's damping coefficient):
///     v' = (v − h ω² u) / (1 + h γ + h² ω²),   u' = u + h v'.
void damped_step(double& u, double& v, double omega2, double gamma, double h)
{
    v = (v - h * omega2 * u) / (1 + h * gamma + h * h * omega2);
    u += h * v;
}

TEST(RayleighDamping, MassProportionalDampingFollowsTheDampedRecurrence)
{
    const double h = 0.01, m = 0.25, omega = 50, alpha = 5;  // damping ratio α/(2ω) = 0.05
    auto sim = oscillator(1e-6, m * omega * omega, alpha, 0.0, h);
    const Vec3 u0(0.01, -0.004, 0.002);
    sim->state().q.segment<3>(3 * VERTEX) += u0;
    Vec3 u = u0, v = Vec3::Zero();
    for (int step = 0; step < 30; ++step) {
        const auto report = sim->step();
        ASSERT_TRUE(report.ok()) << report.message;
        for (int k = 0; k < 3; ++k) damped_step(u[k], v[k], omega * omega, alpha, h);
        const Vec3 u_sim = sim->state().q.segment<3>(3 * VERTEX) - sim->model().rest_positions().segment<3>(3 * VERTEX);
        EXPECT_LT((u_sim - u).norm(), 1e-7 * u0.norm()) << "step " << step;
        EXPECT_LT((sim->state().v.segment<3>(3 * VERTEX) - v).norm(), 1e-7 * omega * u0.norm()) << "step " << step;
    }
    // Lightly damped: after 30 steps (2.4 periods) the amplitude has decayed, but not to nothing.
    EXPECT_LT(u.norm(), 0.6 * u0.norm());
}

TEST(RayleighDamping, StiffnessProportionalDampingDampsEachModeByItsFrequency)
{
    // K₇₇ of the linear body: the free vertex's 3 modes, ω_i² = κ_i/m. Displaced along the
    // stiffest mode, the vertex stays in it and follows the recurrence with γ = α + β ω².
    const double h = 1e-3, alpha = 2.0, beta = 4e-4;
    auto sim = oscillator(1e5, 0.0, alpha, beta, h);
    const double m = sim->model().mass().vertex_masses()[VERTEX];
    const VecX X = sim->model().rest_positions();
    Mat3 K;
    for (int j = 0; j < 3; ++j) {  // exact columns: the linear body's gradient is linear in x
        VecX x = X, g = VecX::Zero(X.size());
        x[3 * VERTEX + j] += 1e-3;
        sim->model().elastic().add_gradient(x, 1.0, g);
        K.col(j) = g.segment<3>(3 * VERTEX) / 1e-3;
    }
    const Eigen::SelfAdjointEigenSolver<Mat3> modes(0.5 * (K + K.transpose()));
    const double omega2 = modes.eigenvalues()[2] / m;
    const double gamma = alpha + beta * omega2;
    const Vec3 direction = modes.eigenvectors().col(2);
    const double u0 = 1e-3;
    sim->state().q.segment<3>(3 * VERTEX) += u0 * direction;
    double u = u0, v = 0;
    for (int step = 0; step < 40; ++step) {
        ASSERT_TRUE(sim->step().ok());
        damped_step(u, v, omega2, gamma, h);
        const Vec3 u_sim = sim->state().q.segment<3>(3 * VERTEX) - X.segment<3>(3 * VERTEX);
        EXPECT_LT((u_sim - u * direction).norm(), 1e-6 * u0) << "step " << step;
    }
    EXPECT_GT(beta * omega2, alpha);  // the stiffness-proportional part dominates here
}

/// A cantilever of linear material (quadratic V, constant K): every step's energy balance
/// can be written in closed form.
std::unique_ptr<simulation::Simulation> cantilever(const std::string& model, double alpha, double beta,
                                                   const std::string& mass = "lumped",
                                                   const std::string& integrator = "backward_euler")
{
    return testing::simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.3, 0.1, 0.1], "cells": [3, 1, 1]}}}},
      "materials": [{{"model": "{}", "youngs_modulus": 1e4, "poisson_ratio": 0.3}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}],
      "loads": {{"gravity": [0, 0, 0]}},
      "time": {{"integrator": "{}", "dt": 0.01, "duration": 1, "mass": "{}"}},
      "damping": {{"mass": {}, "stiffness": {}}},
      "solver": {{"tolerance": 1e-13}}
    }})", model, integrator, mass, alpha, beta));
}

void perturb_positions(VecX& x, unsigned seed, double amplitude)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += u(rng);
}

TEST(RayleighDamping, EachStepDissipatesTheDampingWorkPlusBackwardEulersOwn)
{
    // For quadratic V (linear elasticity, V(X + u) = ½ uᵀKu) Backward Euler with damping gives
    // exactly, per step (v' the new velocity, Δ the step's changes):
    //     E' − E = −h v'ᵀ(αM + βK)v' − ½ Δvᵀ M Δv − ½ Δxᵀ K Δx,    E = ½ vᵀMv + V.
    for (const std::string mass : {"lumped", "consistent"}) {
        const double alpha = 3.0, beta = 2e-3, h = 0.01;
        auto sim = cantilever("linear", alpha, beta, mass);
        const VecX X = sim->model().rest_positions();
        const auto& model = sim->model();
        const auto quadratic_K = [&](const VecX& u) { return 2 * model.elastic().value(X + u); };  // uᵀKu
        const auto energy = [&](const VecX& q, const VecX& v) {
            return 0.5 * v.dot(model.mass().multiply(v)) + model.elastic().value(q);
        };
        VecX u = VecX::Zero(X.size());
        perturb_positions(u, 5, 0.005);
        for (int i = 0; i < u.size(); ++i)
            if (model.dofs().is_fixed(i)) u[i] = 0;
        sim->state().q = X + u;
        double dissipated = 0;
        const double E0 = energy(sim->state().q, sim->state().v);
        for (int step = 0; step < 10; ++step) {
            const VecX q = sim->state().q, v = sim->state().v;
            const auto report = sim->step();
            ASSERT_TRUE(report.ok()) << report.message;
            const VecX& q1 = sim->state().q;
            const VecX& v1 = sim->state().v;
            const VecX dv = v1 - v, dx = q1 - q;
            const double damping_work = h * (alpha * v1.dot(model.mass().multiply(v1)) + beta * quadratic_K(v1));
            const double numerical = 0.5 * dv.dot(model.mass().multiply(dv)) + 0.5 * quadratic_K(dx);
            const double drop = energy(q, v) - energy(q1, v1);
            EXPECT_NEAR(drop, damping_work + numerical, 1e-7 * E0) << mass << ", step " << step;
            EXPECT_GT(damping_work, 0.1 * numerical) << "the damping is not negligible";
            dissipated += damping_work;
        }
        EXPECT_GT(dissipated, 0.1 * E0);
    }
}

TEST(RayleighDamping, EveryImplicitSchemeLosesEnergyFasterWithIt)
{
    // Newmark (¼, ½) and implicit midpoint conserve a linear body's energy, BDF2 nearly so;
    // with damping each loses energy step by step, and far more than without.
    for (const std::string integrator : {"newmark", "implicit_midpoint", "bdf2", "backward_euler"}) {
        double remaining[2] = {0, 0};
        for (int damped = 0; damped < 2; ++damped) {
            auto sim = cantilever("linear", damped ? 3.0 : 0.0, damped ? 2e-3 : 0.0, "lumped", integrator);
            const auto& model = sim->model();
            const auto energy = [&] {
                return 0.5 * sim->state().v.dot(model.mass().multiply(sim->state().v)) +
                       model.elastic().value(sim->state().q);
            };
            VecX u = VecX::Zero(sim->state().q.size());
            perturb_positions(u, 7, 0.005);
            for (int i = 0; i < u.size(); ++i)
                if (model.dofs().is_fixed(i)) u[i] = 0;
            sim->state().q += u;
            const double E0 = energy();
            double previous = E0;
            for (int step = 0; step < 20; ++step) {
                const auto report = sim->step();
                ASSERT_TRUE(report.ok()) << integrator << ": " << report.message;
                const double E = energy();
                if (damped) {
                    EXPECT_LT(E, previous) << integrator << ", step " << step;
                }
                previous = E;
            }
            remaining[damped] = previous / E0;
        }
        EXPECT_LT(remaining[1], 0.5 * remaining[0]) << integrator;
    }
}

TEST(RayleighDamping, StepObjectiveGradientAndHessianMatchFiniteDifferences)
{
    for (const std::string model : {"neo_hookean", "ogden", "holzapfel_gasser_ogden"}) {
        auto sim = cantilever(model, 2.0, 5e-3);
        const auto& system = sim->model().system();
        ASSERT_NE(system.damping, nullptr);
        time_integration::State start = sim->state();
        perturb_positions(start.q, 1, 0.004);
        sim->model().prescribe(0.0, start.q);
        sim->model().begin_step(start, 0.01);
        system.damping->begin_step(start.q);  // K of the damping at the start of the step
        VecX v = VecX::Zero(start.q.size());
        perturb_positions(v, 2, 0.1);
        const time_integration::MassEntries mass_entries = time_integration::mass_hessian_entries(system);
        time_integration::MechanicalSystem exact = system;
        exact.project_on_demand = true;
        time_integration::IncrementalPotential E(exact, start.q, v, 0.01, 1.0, start.q, mass_entries);
        VecX v_free = system.dofs().restrict_to_free(v);
        perturb_positions(v_free, 3, 0.05);
        VecX g;
        E.gradient(v_free, g);
        const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return E.value(y); }, v_free, 1e-7);
        EXPECT_LT(testing::relative_error(g, g_fd), 1e-6) << model;
        optimization::SparseMatrix H;
        VecX g2;
        E.gradient_hessian(v_free, g2, H);
        EXPECT_LT(testing::relative_error(g2, g), 1e-12) << model;
        const MatX H_fd = testing::fd_jacobian(
            [&](const VecX& y) {
                VecX gy;
                E.gradient(y, gy);
                return gy;
            },
            v_free, 1e-7);
        const MatX H_dense = MatX(optimization::SparseMatrix(H.selfadjointView<Eigen::Upper>()));
        EXPECT_LT(testing::relative_error(H_dense, H_fd), 1e-6) << model;

        // The damping term is there: without it the objective differs by ½ h vᵀ(αM + βK)v > 0.
        time_integration::MechanicalSystem undamped = exact;
        undamped.damping = nullptr;
        time_integration::IncrementalPotential E_undamped(undamped, start.q, v, 0.01, 1.0, start.q, mass_entries);
        EXPECT_GT(E.value(v_free) - E_undamped.value(v_free), 0.0) << model;
    }
}

TEST(RayleighDamping, ItsStiffnessIsMadeAtTheFirstStepAndNotBefore)
{
    // K is built lazily (a damping that is never stepped costs no memory): evaluating the
    // stiffness part first is an error that says so, not an empty-matrix product.
    auto sim = cantilever("neo_hookean", 0.0, 5e-3);
    time_integration::Damping& damping = *sim->model().system().damping;
    const VecX v = VecX::Constant(sim->state().q.size(), 0.1);
    try {
        (void)damping.value(v, 0.01);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("before the first begin_step"), std::string::npos) << e.what();
    }
    // The stepper begins each step: then D(v) = ½ s β vᵀKv > 0 for a v that strains the body.
    ASSERT_TRUE(sim->step().ok());
    VecX bend = VecX::Zero(v.size());
    for (Eigen::Index i = 1; i < bend.size(); i += 3) bend[i] = sim->model().mesh().X(i / 3, 0);
    EXPECT_GT(damping.value(bend, 0.01), 0.0);
    // Without β nothing is deferred: the mass part needs no K.
    auto mass_only = cantilever("neo_hookean", 2.0, 0.0);
    EXPECT_GT(mass_only->model().system().damping->value(v, 0.01), 0.0);
}

TEST(RayleighDamping, ExplicitAndQuasiStaticSchemesRefuseIt)
{
    for (const std::string integrator : {"quasi_static", "forward_euler", "symplectic_euler"}) {
        try {
            (void)testing::scene_from_text(fmt::format(R"({{
              "mesh": {{"box": {{"max": [1, 1, 1], "cells": [1, 1, 1]}}}},
              "materials": [{{"model": "neo_hookean", "youngs_modulus": 1e4, "poisson_ratio": 0.3}}],
              "time": {{"integrator": "{}"}},
              "damping": {{"stiffness": 0.01}}
            }})", integrator));
            FAIL() << integrator;
        } catch (const SceneError& e) {
            EXPECT_NE(std::string(e.what()).find("/damping"), std::string::npos) << e.what();
        }
    }
    EXPECT_THROW((void)testing::scene_from_text(R"({
          "mesh": {"box": {"max": [1, 1, 1], "cells": [1, 1, 1]}},
          "materials": [{"model": "neo_hookean", "youngs_modulus": 1e4, "poisson_ratio": 0.3}],
          "damping": {"mass": -1}
        })"),
                 SceneError);
}

}  // namespace
}  // namespace sinew
