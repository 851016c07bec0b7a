// The captured, strain-dependent material (materials/captured.hpp) from a scene: per-element
// example rows, assembled forces that are the exact gradient of the total energy, a
// quasi-static stretch that Newton solves, and scene errors that name the JSON path.

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/materials/captured.hpp>
#include <sinew/simulation/model.hpp>

#include "support/finite_difference.hpp"
#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

/// Two Neo-Hookean examples, the second four times as stiff at 20% strain; `extra` is
/// appended to the parameters (or replaces them, for the error cases).
std::string captured_parameters(const std::string& extra = "")
{
    return R"~("c10_1": "1e4 * (1 + x)", "c01_1": 0, "kappa_1": 1e5, "strain_1": 0,
              "c10_2": 4e4, "c01_2": 0, "kappa_2": 4e5, "strain_2": 0.2, "strain_width": 0.08)~" + extra;
}

std::string bar_scene(const std::string& parameters, const std::string& rest = "")
{
    return fmt::format(R"~({{
      "mesh": {{"box": {{"max": [1, 0.2, 0.2], "cells": [5, 1, 1]}}}},
      "materials": [{{"model": "captured", "parameters": {{{}}}}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}]{}
    }})~", parameters, rest);
}

std::string failure(const std::string& parameters)
{
    try {
        (void)simulation::Model(testing::scene_from_text(bar_scene(parameters)));
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

const VecX& field(const simulation::Model& model, const std::string& name)
{
    for (const simulation::ParameterField& f : model.parameter_fields())
        if (f.name == name) return f.values;
    throw Error("no field " + name);
}

TEST(CapturedMaterial, SceneGivesEachTetItsExampleRowsAndLeavesUnusedExamplesAbsent)
{
    const simulation::Model model(testing::scene_from_text(bar_scene(captured_parameters())));
    const VecX& c10_1 = field(model, "parameter_c10_1");
    const VecX& c10_2 = field(model, "parameter_c10_2");
    for (int e = 0; e < model.mesh().num_tets(); ++e) {
        EXPECT_GT(c10_1[e], 1e4) << e;  // 1e4 (1 + x) at the centroid
        EXPECT_EQ(c10_2[e], 4e4) << e;
        for (const char* absent : {"parameter_c10_3", "parameter_c01_3", "parameter_kappa_3", "parameter_strain_3"})
            EXPECT_EQ(field(model, absent)[e], 0.0) << absent;
    }
    // Heterogeneous: the first example's c10 grows along the bar, and with it the
    // small-strain shear modulus (mostly example 1's at rest).
    EXPECT_GT(c10_1.maxCoeff(), 1.5 * c10_1.minCoeff());
    const VecX& shear = field(model, "shear_modulus");
    EXPECT_GT(shear.maxCoeff(), 1.3 * shear.minCoeff());
}

TEST(CapturedMaterial, AssembledForcesAreTheGradientOfTheTotalEnergy)
{
    const simulation::Model model(testing::scene_from_text(bar_scene(captured_parameters())));
    const auto& elastic = model.elastic();
    // Deform the rest positions by up to ±8% of the bar's thickness, with a stretch along x
    // that brings the strains across the sample strains (0 and 0.2).
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(-0.016, 0.016);
    VecX x(3 * model.mesh().X.rows());
    for (Eigen::Index v = 0; v < model.mesh().X.rows(); ++v)
        for (int c = 0; c < 3; ++c)
            x[3 * v + c] = model.mesh().X(v, c) * (c == 0 ? 1.15 : 1.0) + u(rng);
    VecX g = VecX::Zero(x.size());
    elastic.add_gradient(x, 1.0, g);
    const VecX fd = testing::fd_gradient([&](const VecX& y) { return elastic.value(y); }, x, 1e-7);
    EXPECT_LT(testing::relative_error(g, fd), 1e-6);
    double largest_strain = 0;
    for (const Mat3& F : elastic.deformation_gradients(x))
        largest_strain = std::max(largest_strain, std::sqrt(materials::Captured::strain_squared(F)));
    EXPECT_GT(largest_strain, 0.1);  // between the samples, where the weights change fastest
}

TEST(CapturedMaterial, NewtonSolvesAQuasiStaticStretchAcrossTheSampleStrains)
{
    // Rollers on the min faces, x_max pulled by 40%: a homogeneous stretch whose strain ‖E‖
    // passes both sample strains.
    auto sim = testing::simulation_from_text(fmt::format(R"~({{
      "mesh": {{"box": {{"max": [1, 0.2, 0.2], "cells": [5, 2, 2]}}}},
      "materials": [{{"model": "captured", "parameters": {{{}}}}}],
      "fixed": [{{"select": {{"side": "x_min"}}, "axes": "x"}},
                {{"select": {{"side": "y_min"}}, "axes": "y"}},
                {{"select": {{"side": "z_min"}}, "axes": "z"}}],
      "prescribed": [{{"select": {{"side": "x_max"}}, "axes": "x",
                      "keyframes": [{{"time": 1, "translation": [0.4, 0, 0]}}]}}],
      "loads": {{"gravity": [0, 0, 0]}},
      "time": {{"integrator": "quasi_static", "dt": 0.125, "duration": 1}},
      "solver": {{"tolerance": 1e-10}}
    }})~", R"("c10_1": 1e4, "c01_1": 2e3, "kappa_1": 1e5, "strain_1": 0,
              "c10_2": 4e4, "c01_2": 0, "kappa_2": 4e5, "strain_2": 0.2, "strain_width": 0.08)"));
    for (int step = 0; step < 8; ++step) {
        const auto report = sim->step();
        ASSERT_TRUE(report.ok()) << "step " << step << ": " << report.message;
    }
    // The stretch is homogeneous (a patch test through the weights' transition).
    const std::vector<Mat3> F = sim->model().elastic().deformation_gradients(sim->state().q);
    double worst = 0;
    for (const Mat3& f : F) worst = std::max(worst, (f - F.front()).norm());
    EXPECT_LT(worst, 1e-7);
    EXPECT_NEAR(F.front()(0, 0), 1.4, 1e-9);
    EXPECT_GT(std::sqrt(materials::Captured::strain_squared(F.front())), 0.3);
}

TEST(CapturedMaterial, BadExamplesFailNamingTheJsonPathAndTheParameter)
{
    struct Case {
        std::string parameters;
        std::vector<std::string> expected;
    };
    const std::vector<Case> cases{
        // K = 0: example 1 absent.
        {R"("c10_1": 0, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0, "strain_width": 0.1)",
         {"/materials/0", "tet 0", "c10_1 = c01_1 = 0", "at least one example"}},
        // Sample strains that do not increase.
        {R"("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0.2,
            "c10_2": 4e4, "c01_2": 0, "kappa_2": 4e5, "strain_2": 0.1, "strain_width": 0.1)",
         {"/materials/0", "strain_2 = 0.1 must be > strain_1 = 0.2"}},
        // Negative width and negative strain: the scene's bounds, at the parameter's own path.
        {R"("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0, "strain_width": -0.1)",
         {"/materials/0/parameters/strain_width", "-0.1"}},
        {R"~("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0, "strain_width": "0.1 * (x - 0.5)")~",
         {"/materials/0", "strain_width", "must be > 0"}},
        {R"("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": -0.5, "strain_width": 0.1)",
         {"/materials/0/parameters/strain_1"}},
        // A bad example row.
        {R"("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0,
            "c10_2": 4e4, "c01_2": 0, "kappa_2": -4e5, "strain_2": 0.2, "strain_width": 0.1)",
         {"/materials/0", "example 2", "kappa_2 = -400000", "bulk modulus"}},
        {R"("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0, "c01_2": -5, "strain_width": 0.1)",
         {"/materials/0/parameters/c01_2", "-5"}},
        // An example after an absent one.
        {R"("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0,
            "c10_3": 4e4, "kappa_3": 4e5, "strain_3": 0.2, "strain_width": 0.1)",
         {"/materials/0", "example 3", "follows the absent example 2"}},
        // The first example and the width are required.
        {R"("c10_1": 1e4, "c01_1": 0, "kappa_1": 1e5, "strain_1": 0)", {"/materials/0", "missing: strain_width"}},
        {R"("c10_2": 1e4, "strain_width": 0.1)", {"/materials/0", "missing: c10_1, c01_1, kappa_1, strain_1"}},
    };
    for (const Case& c : cases) {
        const std::string message = failure(c.parameters);
        for (const std::string& part : c.expected)
            EXPECT_NE(message.find(part), std::string::npos)
                << "expected '" << part << "' in: " << message << "\nfor " << c.parameters;
    }
}

}  // namespace
}  // namespace sinew
