// Contact scenes against analytic expectations: a body dropped on the ground never touches it
// (in any frame or any Newton iterate) and comes to rest; a block on an incline sticks below the
// friction angle and slides with a = g(sin θ − μ cos θ) above it; a ball squeezed between the
// ground and a descending plate stays intersection-free and its contact forces balance.

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/write_medit.hpp>

#include "support/paths.hpp"
#include "support/scene_fixture.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
constexpr double GRAVITY = 9.81;

struct ContactRun {
    double min_distance_in_frames = std::numeric_limits<double>::infinity();
    int failed_steps = 0;
};

/// Steps the whole scene, checking the gap to every obstacle after every step.
ContactRun run_checking_every_step(simulation::Simulation& sim, const std::function<void()>& after_step = {})
{
    ContactRun run;
    for (int s = 0; s < sim.num_steps(); ++s) {
        const time_integration::StepReport report = sim.step();
        if (!report.ok()) ++run.failed_steps;
        run.min_distance_in_frames = std::min(run.min_distance_in_frames, sim.model().contact()->min_distance(sim.state().q));
        if (after_step) after_step();
    }
    return run;
}

double total_mass(const simulation::Simulation& sim) { return sim.model().mass().vertex_masses().sum(); }

Vec3 centroid(const simulation::Simulation& sim, const VecX& field)
{
    const VecX& m = sim.model().mass().vertex_masses();
    Vec3 sum = Vec3::Zero();
    for (int v = 0; v < field.size() / 3; ++v) sum += m[v] * field.segment<3>(3 * v);
    return sum / m.sum();
}

TEST(Contact, DroppedBodyNeverTouchesTheGroundAndComesToRest)
{
    auto sim = simulation_from_text(R"({
        "mesh": {"box": {"min": [-0.05, 0.05, -0.05], "max": [0.05, 0.15, 0.05], "cells": [3, 3, 3]}},
        "materials": [{"model": "stable_neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4, "density": 1000}],
        "contact": {"obstacles": [{"plane": {"point": [0, 0, 0], "normal": [0, 1, 0]}, "friction": 0.5}]},
        "time": {"dt": 0.01, "duration": 1.5}
    })");
    const double dhat = sim->model().contact()->dhat();
    const ContactRun run = run_checking_every_step(*sim);
    const contact::ContactPotential& contact = *sim->model().contact();
    EXPECT_EQ(run.failed_steps, 0);
    // Every frame and every Newton iterate (each gradient evaluation records its gap) stayed
    // off the ground, and no line-search trial point crossed it.
    EXPECT_GT(run.min_distance_in_frames, 0);
    EXPECT_GT(contact.min_distance_seen(), 0);
    EXPECT_EQ(contact.infeasible_evaluations(), 0);
    // It landed (the barrier is active) and is at rest on the ground, within d̂ of it.
    EXPECT_LT(contact.min_distance(sim->state().q), dhat);
    EXPECT_GT(contact.active_pairs(sim->state().q).size(), 0u);
    const double kinetic = sim->model().mass().kinetic_energy(sim->state().v);
    const double drop_energy = total_mass(*sim) * GRAVITY * 0.05;
    EXPECT_LT(kinetic, 1e-6 * drop_energy) << "still moving at the end";
    // Resting on the ground: the ground carries the weight.
    const Vec3 ground_force = contact.obstacle_forces(sim->state().q)[0];
    EXPECT_NEAR(ground_force.y(), total_mass(*sim) * GRAVITY, 0.01 * total_mass(*sim) * GRAVITY);
}

// Gravity tilted by θ instead of the ground: the block slides along +x.
std::string incline_scene(double degrees, double mu)
{
    const double theta = degrees * std::numbers::pi / 180;
    return fmt::format(R"({{
        "mesh": {{"box": {{"min": [0, 0.0001, 0], "max": [0.1, 0.05, 0.1], "cells": [2, 1, 2]}}}},
        "materials": [{{"model": "stable_neo_hookean", "youngs_modulus": 1e6, "poisson_ratio": 0.3, "density": 1000}}],
        "loads": {{"gravity": [{}, {}, 0]}},
        "contact": {{"obstacles": [{{"plane": {{"point": [0, 0, 0], "normal": [0, 1, 0]}}, "friction": {}}}],
                    "epsilon_v": 1e-4}},
        "time": {{"dt": 0.005, "duration": 0.5}}
    }})",
                       GRAVITY * std::sin(theta), -GRAVITY * std::cos(theta), mu);
}

struct Slide {
    double acceleration = 0;  ///< least-squares slope of the centroid's v_x over the second half
    double distance = 0;      ///< centroid travel along x
    double max_speed_late = 0;
};

Slide slide(double degrees, double mu)
{
    auto sim = simulation_from_text(incline_scene(degrees, mu));
    const double x0 = centroid(*sim, sim->state().q).x();
    std::vector<double> t, vx;
    const ContactRun run = run_checking_every_step(*sim, [&] {
        t.push_back(sim->state().t);
        vx.push_back(centroid(*sim, sim->state().v).x());
    });
    EXPECT_EQ(run.failed_steps, 0);
    EXPECT_GT(run.min_distance_in_frames, 0);
    EXPECT_GT(sim->model().contact()->min_distance_seen(), 0);
    // Fit v_x = v0 + a t after the landing transient.
    const std::size_t from = t.size() / 2;
    double st = 0, sv = 0, stt = 0, stv = 0;
    const double n = static_cast<double>(t.size() - from);
    Slide out;
    for (std::size_t i = from; i < t.size(); ++i) {
        st += t[i], sv += vx[i], stt += t[i] * t[i], stv += t[i] * vx[i];
        out.max_speed_late = std::max(out.max_speed_late, std::abs(vx[i]));
    }
    out.acceleration = (n * stv - st * sv) / (n * stt - st * st);
    out.distance = centroid(*sim, sim->state().q).x() - x0;
    return out;
}

TEST(Contact, BlockOnAnInclineSlidesWithTheCoulombAcceleration)
{
    const double mu = 0.5, degrees = 35;  // tan 35° = 0.70 > μ
    const double theta = degrees * std::numbers::pi / 180;
    const double expected = GRAVITY * (std::sin(theta) - mu * std::cos(theta));
    const Slide s = slide(degrees, mu);
    std::printf("incline %g°, μ = %g: a = %.4f m/s², analytic %.4f\n", degrees, mu, s.acceleration, expected);
    EXPECT_NEAR(s.acceleration, expected, 0.02 * expected) << "a = g(sin θ − μ cos θ) = " << expected;
}

TEST(Contact, BlockOnAnInclineSticksBelowTheFrictionAngle)
{
    const double mu = 0.5, degrees = 20;  // tan 20° = 0.36 < μ
    const Slide stick = slide(degrees, mu);
    const Slide frictionless = slide(degrees, 0.0);
    std::printf("incline %g°, μ = %g: travel %.3g m, max late speed %.3g m/s; frictionless travel %.3g m\n",
                degrees, mu, stick.distance, stick.max_speed_late, frictionless.distance);
    // Smoothed friction lets a sticking contact creep below ε_v = 1e-4 m/s; that is all.
    EXPECT_LT(stick.max_speed_late, 1e-4);
    EXPECT_LT(std::abs(stick.distance), 1e-3 * frictionless.distance);
    EXPECT_NEAR(frictionless.acceleration, GRAVITY * std::sin(degrees * std::numbers::pi / 180), 0.02 * GRAVITY);
}

/// A ball of radius r centred at c: a cube mesh pushed out radially onto the sphere.
fs::path ball_mesh(const fs::path& dir, double r, const Vec3& c)
{
    mesh::TetMesh m = mesh::box_mesh(Vec3::Constant(-1), Vec3::Constant(1), Vec3i::Constant(5));
    for (int v = 0; v < m.num_vertices(); ++v) {
        const Vec3 p = m.X.row(v).transpose();
        const double norm = p.norm();
        const Vec3 on_ball = norm > 0 ? Vec3(p * (p.cwiseAbs().maxCoeff() / norm)) : p;
        m.X.row(v) = (c + r * on_ball).transpose();
    }
    const fs::path path = dir / "ball.mesh";
    mesh::write_medit(path, m);
    return path;
}

TEST(Contact, BallSqueezedByADescendingPlateStaysApartAndItsForcesBalance)
{
    const fs::path dir = temp_dir("contact_squeeze");
    const double r = 0.05;
    const fs::path ball = ball_mesh(dir, r, Vec3(0, r + 1e-4, 0));
    auto sim = simulation_from_text(fmt::format(R"({{
        "mesh": {{"file": "{}"}},
        "materials": [{{"model": "neo_hookean", "youngs_modulus": 5e4, "poisson_ratio": 0.4, "density": 1000}}],
        "contact": {{"obstacles": [
            {{"plane": {{"point": [0, 0, 0], "normal": [0, 1, 0]}}, "friction": 0.5}},
            {{"box": {{"min": [-0.1, 0.1003, -0.1], "max": [0.1, 0.13, 0.1]}}, "friction": 0.5,
              "keyframes": [{{"time": 0, "translation": [0, 0, 0]}}, {{"time": 0.4, "translation": [0, -0.02, 0]}}]}}
        ]}},
        "time": {{"integrator": "quasi_static", "dt": 0.02, "duration": 0.6}}
    }})",
                                                ball.generic_string()));
    const ContactRun run = run_checking_every_step(*sim);
    const contact::ContactPotential& contact = *sim->model().contact();
    EXPECT_EQ(run.failed_steps, 0);
    EXPECT_GT(run.min_distance_in_frames, 0);
    EXPECT_GT(contact.min_distance_seen(), 0);
    EXPECT_EQ(contact.infeasible_evaluations(), 0);

    // Squeezed by 20% of its diameter: the plate pushes down several times harder than the ball
    // weighs (Hertz's estimate for two contacts sharing the 2 cm is ≈ 18 N, four weights), and
    // the ground carries both. (Friction holds the ball in place: without it, a quasi-static
    // ball between two planes could slide and spin freely, a singular problem.)
    const std::vector<Vec3> forces = contact.obstacle_forces(sim->state().q);
    const double weight = total_mass(*sim) * GRAVITY;
    const double plate_push = -forces[1].y();
    std::printf("squeeze: plate push %.4g N, ground %.4g N, weight %.4g N, closest gap seen %.3g m (d̂ %.3g m)\n",
                plate_push, forces[0].y(), weight, contact.min_distance_seen(), contact.dhat());
    EXPECT_GT(plate_push, 3 * weight);
    EXPECT_NEAR(forces[0].y(), plate_push + weight, 1e-3 * plate_push);
    EXPECT_NEAR(forces[0].x() + forces[1].x(), 0, 1e-3 * plate_push);
    EXPECT_NEAR(forces[0].z() + forces[1].z(), 0, 1e-3 * plate_push);
}

// Newmark's first step needs the acceleration at the start, M⁻¹f(q₀), with the obstacles where
// they are then. Here the box descends onto the block's top by the end of the first step: at its
// end-of-step pose it touches the block at q₀, and the barrier's force there made a₀ 10¹⁴ m/s²,
// the step's energy 10²², and the step took 100 regularized Newton iterations before it was
// split in two (with one thread; 12 with two, which round differently).
TEST(Contact, NewmarksFirstAccelerationFeelsTheObstaclesWhereTheyStart)
{
    auto sim = simulation_from_text(squeezed_block_scene("newmark", {{"threads", 1}}));
    const time_integration::StepReport first = sim->step();
    ASSERT_TRUE(first.ok()) << first.message;
    EXPECT_EQ(first.substeps, 1);
    EXPECT_EQ(first.solve.solve_fallbacks, 0);
    EXPECT_LE(first.solve.iterations, 12);
    EXPECT_LT(first.solve.history.front().energy, 1.0) << "the step's objective starts at a sane energy (J)";
    for (int s = 1; s < sim->num_steps(); ++s) {
        const time_integration::StepReport report = sim->step();
        EXPECT_TRUE(report.ok()) << "step " << s + 1 << ": " << report.message;
        EXPECT_GT(sim->model().contact()->min_distance(sim->state().q), 0) << "step " << s + 1;
    }
}

// The implicit midpoint rule evaluates the elastic forces and gravity at the step's midpoint
// and contact and friction at its end, so the end stays clear of the obstacles. Before, the
// barrier kept the midpoint clear and the end, 2 x_mid − qₙ, stood on the box the block is
// squeezed by: an infinite contact energy after step 1 and no feasible start for step 2. Each
// step solves M(u − vₙ) + (h/2)∇V(x_mid) + h∇T(qₙ₊₁) = 0, u = (vₙ + vₙ₊₁)/2, T the contact and
// friction terms (friction lagged from the step's start).
TEST(Contact, ImplicitMidpointKeepsTheStepsEndsClearAndSolvesItsEquations)
{
    auto sim = simulation_from_text(squeezed_block_scene("implicit_midpoint", {{"solver", {{"tolerance", 1e-10}}}}));
    const simulation::Model& model = sim->model();
    const double h = 0.01;
    for (int s = 0; s < sim->num_steps(); ++s) {
        const VecX q0 = sim->state().q, v0 = sim->state().v;
        const time_integration::StepReport report = sim->step();
        ASSERT_TRUE(report.ok()) << "step " << s + 1 << ": " << report.message;
        const VecX& q1 = sim->state().q;
        EXPECT_GT(model.contact()->min_distance(q1), 0) << "step " << s + 1;
        EXPECT_TRUE(std::isfinite(model.contact()->value(q1))) << "step " << s + 1;

        const VecX u = 0.5 * (v0 + sim->state().v), x_mid = 0.5 * (q0 + q1);
        const VecX inertia = model.mass().multiply(u - v0);
        VecX at_midpoint = VecX::Zero(q1.size()), at_end = VecX::Zero(q1.size());
        for (const auto& term : model.potential().terms()) {
            if (term->acts_on_step_end())
                term->add_gradient(q1, h, at_end);
            else
                term->add_gradient(x_mid, h / 2, at_midpoint);
        }
        const VecX residual = model.dofs().restrict_to_free((inertia + at_midpoint + at_end).eval());
        const double scale = model.dofs().restrict_to_free(at_midpoint).lpNorm<Eigen::Infinity>();
        EXPECT_LT(residual.lpNorm<Eigen::Infinity>(), 1e-6 * scale) << "step " << s + 1;
        if (s == 4) {
            EXPECT_GT(model.dofs().restrict_to_free(at_end).lpNorm<Eigen::Infinity>(), 0.1 * scale)
                << "the box squeezes the block by step 5";
        }
    }
}

TEST(Contact, BodyComesToRestOnATriangleMeshObstacleFromASurfaceFile)
{
    // The unit cube of tests/data/surface as a static STL obstacle; a small block falls on its top.
    auto sim = simulation_from_text(fmt::format(R"({{
        "mesh": {{"box": {{"min": [0.35, 1.01, 0.35], "max": [0.65, 1.1, 0.65], "cells": [3, 1, 3]}}}},
        "materials": [{{"model": "stable_neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4, "density": 1000}}],
        "contact": {{"obstacles": [{{"mesh": {{"file": "{}"}}, "friction": 0.3}}]}},
        "time": {{"dt": 0.01, "duration": 0.6}}
    }})",
                                                test_data("surface/cube_ascii.stl").generic_string()));
    EXPECT_EQ(sim->model().contact()->obstacles()[0].obstacle->kind(), "mesh");
    const ContactRun run = run_checking_every_step(*sim);
    const contact::ContactPotential& contact = *sim->model().contact();
    EXPECT_EQ(run.failed_steps, 0);
    EXPECT_GT(contact.min_distance_seen(), 0);
    EXPECT_EQ(contact.infeasible_evaluations(), 0);
    // On top of the cube, not through it: every vertex above y = 1, the lowest within d̂.
    double lowest = std::numeric_limits<double>::infinity();
    for (int v = 0; v < sim->state().q.size() / 3; ++v) lowest = std::min(lowest, sim->state().q[3 * v + 1]);
    EXPECT_GT(lowest, 1.0);
    EXPECT_LT(lowest, 1.0 + contact.dhat());
    const Vec3 support = contact.obstacle_forces(sim->state().q)[0];
    EXPECT_NEAR(support.y(), total_mass(*sim) * GRAVITY, 0.02 * total_mass(*sim) * GRAVITY);
}

// ---- Interaction: spring handles between steps, and a scripted drag in a scene ----------------

TEST(Interaction, HandlesAttachMoveAndReleaseBetweenSteps)
{
    auto sim = simulation_from_text(R"({
        "mesh": {"box": {"min": [0, 0, 0], "max": [0.4, 0.05, 0.05], "cells": [8, 1, 1]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 1000}],
        "fixed": [{"select": {"side": "x_min"}}],
        "loads": {"gravity": [0, 0, 0]},
        "time": {"dt": 0.01, "duration": 10}
    })");
    // The free corner vertex (largest x, then y, then z).
    const VecX& rest = sim->model().rest_positions();
    int tip = 0;
    for (int v = 1; v < rest.size() / 3; ++v)
        if ((rest.segment<3>(3 * v) - rest.segment<3>(3 * tip)).dot(Vec3(1, 1e-3, 1e-6)) > 0) tip = v;
    const Vec3 start = rest.segment<3>(3 * tip);
    energies::SpringHandles& handles = sim->model().handles();
    const int id = handles.attach(tip, start, 200.0);
    // Drag the target up 5 cm over 20 steps, as a mouse would, then hold.
    for (int s = 1; s <= 60; ++s) {
        handles.move(id, start + Vec3(0, 0.05 * std::min(1.0, s / 20.0), 0));
        ASSERT_TRUE(sim->step().ok());
    }
    const double lifted = sim->state().q[3 * tip + 1] - start.y();
    EXPECT_GT(lifted, 0.01) << "the drag moved the tip";
    EXPECT_LT(lifted, 0.05) << "a spring, not a constraint: the beam resists";
    handles.release(id);
    EXPECT_TRUE(handles.handles().empty());
    EXPECT_THROW(handles.move(id, start), Error);
    for (int s = 0; s < 200; ++s) ASSERT_TRUE(sim->step().ok());
    EXPECT_LT(std::abs(sim->state().q[3 * tip + 1] - start.y()), 0.2 * lifted) << "released, it springs back";
}

TEST(Interaction, ScriptedDragFollowsItsKeyframesAndLetsGoAtTheReleaseTime)
{
    auto sim = simulation_from_text(R"({
        "mesh": {"box": {"min": [0, 0, 0], "max": [0.4, 0.05, 0.05], "cells": [8, 1, 1]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": 1000}],
        "fixed": [{"select": {"side": "x_min"}}],
        "loads": {"gravity": [0, 0, 0],
                  "springs": [{"select": {"side": "x_max"}, "target": [0, 0, 0], "relative": true, "stiffness": 100,
                               "keyframes": [{"time": 0, "target": [0, 0, 0]}, {"time": 0.3, "target": [0, 0.04, 0]}],
                               "release_time": 0.6}]},
        "time": {"dt": 0.01, "duration": 2.0}
    })");
    const energies::SpringHandles& handles = sim->model().handles();
    const std::size_t attached = handles.handles().size();
    ASSERT_EQ(attached, 4u) << "one spring per x_max vertex";
    double lifted_at_release = 0;
    for (int s = 1; s <= sim->num_steps(); ++s) {
        ASSERT_TRUE(sim->step().ok());
        const double t = sim->state().t;
        if (t < 0.6 - 1e-9) {
            EXPECT_EQ(handles.handles().size(), attached);
            // Each target moved linearly to 4 cm over 0.3 s and then held.
            for (const auto& [id, h] : handles.handles()) {
                const double expected = 0.04 * std::min(1.0, t / 0.3);
                EXPECT_NEAR(h.target.y() - sim->model().rest_positions()[3 * h.vertex + 1], expected, 1e-12);
            }
            const int v = handles.handles().begin()->second.vertex;
            lifted_at_release = sim->state().q[3 * v + 1] - sim->model().rest_positions()[3 * v + 1];
        } else {
            EXPECT_TRUE(handles.handles().empty()) << "released at t = 0.6";
        }
    }
    EXPECT_GT(lifted_at_release, 0.01);
}

}  // namespace
}  // namespace sinew::testing
