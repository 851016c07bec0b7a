// The objectives of a time step, through the whole model: the incremental potential's gradient
// and Hessian against finite differences (lumped and consistent mass, fixed DOFs, gravity,
// springs), its equality with the position form, the mass entries it starts each Hessian from, and the
// quasi-static potential likewise.

#include <algorithm>
#include <limits>
#include <numeric>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/energies/term_view.hpp>
#include <sinew/time_integration/implicit_solve.hpp>
#include <sinew/time_integration/incremental_potential.hpp>
#include <sinew/time_integration/static_potential.hpp>

#include "support/finite_difference.hpp"
#include "support/part_sums.hpp"
#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

std::unique_ptr<simulation::Simulation> body(const std::string& mass, const std::string& model,
                                             const std::string& damping = R"({"mass": 0, "stiffness": 0})")
{
    return testing::simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [0.3, 0.1, 0.1], "cells": [3, 1, 1]}}}},
      "materials": [{{"model": "{}", "youngs_modulus": 1e4, "poisson_ratio": 0.3}},
                    {{"model": "{}", "youngs_modulus": 5e4, "poisson_ratio": 0.4, "density": 2000,
                      "select": {{"box": {{"min": [0.2, -1, -1], "max": [1, 1, 1]}}}}}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}, {{"select": {{"indices": [5]}}, "axes": "y"}}],
      "loads": {{"springs": [{{"select": {{"indices": [7]}}, "target": [0.1, 0.2, 0.3], "stiffness": 30}}]}},
      "time": {{"dt": 0.02, "mass": "{}"}},
      "damping": {}
    }})", model, model, mass, damping));
}

void perturb(VecX& x, unsigned seed, double amplitude)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-amplitude, amplitude);
    for (Eigen::Index i = 0; i < x.size(); ++i) x[i] += u(rng);
}

MatX dense_symmetric(const optimization::SparseMatrix& H)
{
    return MatX(optimization::SparseMatrix(H.selfadjointView<Eigen::Upper>()));
}

TEST(IncrementalPotential, GradientAndHessianMatchFiniteDifferences)
{
    for (const std::string mass : {"lumped", "consistent"}) {
        for (const std::string model : {"neo_hookean", "stable_neo_hookean", "corotated"}) {
            auto sim = body(mass, model);
            const auto& system = sim->model().system();
            VecX q = sim->state().q, v = VecX::Zero(q.size());
            perturb(q, 1, 0.005);
            perturb(v, 2, 0.1);
            sim->model().prescribe(0.0, q);
            const VecX q_target = q;
            const time_integration::MassEntries mass_entries = time_integration::mass_hessian_entries(system);
            const double h = 0.02;
            time_integration::IncrementalPotential E(system, q, v, h, 1.0, q_target, mass_entries);

            VecX v_free = system.dofs().restrict_to_free(v);
            perturb(v_free, 3, 0.05);
            VecX g;
            E.gradient(v_free, g);
            const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return E.value(y); }, v_free, 1e-7);
            EXPECT_LT(testing::relative_error(g, g_fd), 1e-6) << mass << " " << model;

            time_integration::MechanicalSystem exact = system;
            exact.project_on_demand = true;  // first evaluation: the exact Hessian
            time_integration::IncrementalPotential E_exact(exact, q, v, h, 1.0, q_target, mass_entries);
            optimization::SparseMatrix H;
            VecX g2;
            E_exact.gradient_hessian(v_free, g2, H);
            EXPECT_LT(testing::relative_error(g2, g), 1e-12);
            const MatX H_fd = testing::fd_jacobian(
                [&](const VecX& y) {
                    VecX gy;
                    E.gradient(y, gy);
                    return gy;
                },
                v_free, 1e-7);
            EXPECT_LT(testing::relative_error(dense_symmetric(H), H_fd), 1e-6) << mass << " " << model;

            // Position form: ½‖x − x̃‖²_M / h² + V(x) with x = q + h v, x̃ = q + h q̇ has the same
            // value, and its gradient in x is the velocity-form gradient divided by h.
            const VecX v_full = E.full_velocity(v_free);
            const VecX x = q + h * v_full;
            const VecX x_tilde = q + h * v;
            const VecX dx = x - x_tilde;
            const double position_form =
                0.5 * dx.dot(sim->model().mass().multiply(dx)) / (h * h) + sim->model().potential().value(x);
            EXPECT_NEAR(E.value(v_free), position_form, 1e-12 * std::abs(position_form));
            VecX g_x = sim->model().mass().multiply(dx) / (h * h);
            sim->model().potential().add_gradient(x, 1.0, g_x);
            EXPECT_LT(testing::relative_error(system.dofs().restrict_to_free(g_x) * h, g), 1e-12);
        }
    }
}

using testing::CopiesOfOnePart;

// Where the potential is a process's part, the step's inertia is one too: the rows of the
// vertices the process counts, summed with the potential's parts in the same exchange. Three
// processes holding the whole body each (every vertex counted) make three times the whole
// objective's value, gradient, value scale and dot products, one exchange each; the Hessian stays the
// process's part (the linear solver sums the processes' matrices). With Rayleigh damping, its
// part joins the same sum.
TEST(IncrementalPotential, AProcesssPartSumsItsInertiaWithThePotentialsInOneExchange)
{
    for (const std::string mass : {"lumped", "consistent"})
    for (const bool damped : {false, true}) {
        SCOPED_TRACE(mass + (damped ? ", damped" : ""));
        auto sim = damped ? body(mass, "neo_hookean", R"({"mass": 2, "stiffness": 0.01})") : body(mass, "neo_hookean");
        const auto& system = sim->model().system();
        VecX q = sim->state().q, v = VecX::Zero(q.size());
        perturb(q, 1, 0.005);
        perturb(v, 2, 0.1);
        sim->model().prescribe(0.0, q);
        ASSERT_EQ(system.damping != nullptr, damped);
        if (damped) system.damping->begin_step(q);
        const time_integration::MassEntries mass_entries = time_integration::mass_hessian_entries(system);
        const double h = 0.02;
        time_integration::IncrementalPotential whole(system, q, v, h, 1.0, q, mass_entries);

        const CopiesOfOnePart three(3);
        energies::Potential potential;
        for (const auto& term : system.potential->terms()) potential.add(std::make_unique<energies::TermView>(*term));
        potential.sum_parts_with(&three);
        std::vector<int> every_vertex(static_cast<std::size_t>(q.size() / 3));
        std::iota(every_vertex.begin(), every_vertex.end(), 0);
        time_integration::MechanicalSystem part_system = system;
        part_system.potential = &potential;
        part_system.counted_vertices = &every_vertex;
        std::vector<int> every_free_dof(static_cast<std::size_t>(system.dofs().num_free()));
        std::iota(every_free_dof.begin(), every_free_dof.end(), 0);
        part_system.counted_free_dofs = &every_free_dof;
        time_integration::IncrementalPotential part(part_system, q, v, h, 1.0, q, mass_entries);

        VecX v_free = system.dofs().restrict_to_free(v);
        perturb(v_free, 3, 0.05);
        const double E = whole.value(v_free);
        EXPECT_NEAR(part.value(v_free), 3 * E, 1e-12 * std::abs(E)) << mass;
        EXPECT_EQ(three.exchanges, 1) << mass;
        VecX g, g_part;
        whole.gradient(v_free, g);
        part.gradient(v_free, g_part);
        EXPECT_LT((g_part - 3 * g).norm(), 1e-12 * g.norm()) << mass;
        EXPECT_EQ(three.exchanges, 2) << mass;
        optimization::SparseMatrix H, H_part;
        VecX g2, g2_part;
        whole.gradient_hessian(v_free, g2, H);
        part.gradient_hessian(v_free, g2_part, H_part);
        EXPECT_LT((g2_part - 3 * g2).norm(), 1e-12 * g2.norm()) << mass;
        EXPECT_EQ(three.exchanges, 3) << mass;
        EXPECT_LT((dense_symmetric(H_part) - dense_symmetric(H)).norm(), 1e-12 * dense_symmetric(H).norm()) << mass;
        EXPECT_NEAR(part.value_scale(v_free, 0.0), 3 * whole.value_scale(v_free, 0.0),
                    1e-12 * whole.value_scale(v_free, 0.0))
            << mass;
        EXPECT_EQ(three.exchanges, 4) << mass;
        // The minimizer's dot products and the stopping measure: three times the whole's, one
        // exchange each (the measure is a root of a sum: √3 times).
        EXPECT_NEAR(part.dot(g, g2), 3 * whole.dot(g, g2), 1e-12 * g.dot(g2));
        EXPECT_NEAR(part.stopping_measure(v_free, g), std::sqrt(3.0) * whole.stopping_measure(v_free, g),
                    1e-12 * whole.stopping_measure(v_free, g));
        EXPECT_TRUE(part.all_finite(g));
        EXPECT_EQ(three.exchanges, 7) << mass;
        VecX not_finite = g;
        not_finite[0] = std::numeric_limits<double>::quiet_NaN();
        EXPECT_FALSE(part.all_finite(not_finite));

        part_system.counted_vertices = nullptr;  // a part of the potential, but no inertia's
        time_integration::IncrementalPotential no_rows(part_system, q, v, h, 1.0, q, mass_entries);
        EXPECT_THROW(static_cast<void>(no_rows.value(v_free)), Error) << mass;
    }
}

TEST(MassEntries, HoldExactlyTheEntriesTheMassFills)
{
    for (const std::string mass : {"lumped", "consistent"}) {
        auto sim = body(mass, "neo_hookean");
        const auto& system = sim->model().system();
        const auto nonzeros = static_cast<std::size_t>(system.pattern->num_nonzeros());
        std::vector<double> whole(nonzeros, 0.0);
        system.mass->add_to_hessian(*system.pattern, 1.0, whole);

        const time_integration::MassEntries entries = time_integration::mass_hessian_entries(system);
        std::vector<double> assigned(nonzeros, -1.0);  // stale values the assignment must clear
        entries.assign_to(assigned);
        EXPECT_EQ(assigned, whole) << mass;
        ASSERT_EQ(entries.positions.size(), entries.values.size());
        EXPECT_TRUE(std::is_sorted(entries.positions.begin(), entries.positions.end()));
        for (double value : entries.values) EXPECT_NE(value, 0.0) << mass;
        // A lumped mass is diagonal: one entry per free DOF. A consistent one fills the
        // diagonals of its 3×3 blocks: a third of the elastic blocks' entries, or fewer.
        const auto num_free = static_cast<std::size_t>(system.dofs().num_free());
        if (mass == "lumped") EXPECT_EQ(entries.positions.size(), num_free);
        else EXPECT_LT(entries.positions.size(), nonzeros / 2) << "of " << nonzeros;
        EXPECT_GE(entries.positions.size(), num_free) << mass;  // every free DOF has its diagonal

        std::vector<double> too_small(static_cast<std::size_t>(entries.positions.back()));
        EXPECT_THROW(entries.assign_to(too_small), Error) << mass;
    }
}

TEST(StaticPotential, GradientAndHessianMatchFiniteDifferences)
{
    auto sim = body("lumped", "stvk");
    time_integration::MechanicalSystem system = sim->model().system();
    system.project_on_demand = true;
    VecX q = sim->state().q;
    perturb(q, 4, 0.01);
    sim->model().prescribe(0.0, q);
    time_integration::StaticPotential V(system, q);
    const VecX x_free = system.dofs().restrict_to_free(q);
    VecX g;
    optimization::SparseMatrix H;
    V.gradient_hessian(x_free, g, H);
    const VecX g_fd = testing::fd_gradient([&](const VecX& y) { return V.value(y); }, x_free, 1e-7);
    EXPECT_LT(testing::relative_error(g, g_fd), 1e-6);
    const MatX H_fd = testing::fd_jacobian(
        [&](const VecX& y) {
            VecX gy;
            V.gradient(y, gy);
            return gy;
        },
        x_free, 1e-7);
    EXPECT_LT(testing::relative_error(dense_symmetric(H), H_fd), 1e-6);
}

}  // namespace
}  // namespace sinew
