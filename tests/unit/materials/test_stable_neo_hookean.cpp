#include <sinew/materials/stable_neo_hookean.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(StableNeoHookean, LameMappingIsThePapersAndMatchesLinearElasticity)
{
    // (μ', λ') = (4μ/3, λ + 5μ/6) (Smith et al. 2018); the generic small-strain test checks
    // the Hessian at rest against linear elasticity with G = μ, K = λ + 2μ/3.
    const auto material = make_material("stable_neo_hookean");
    const double mu = 3.0e4;
    const double lambda = 1.2e5;
    const std::vector<double> row = material->parameters_from_lame(mu, lambda);
    EXPECT_DOUBLE_EQ(row[0], 4 * mu / 3);
    EXPECT_DOUBLE_EQ(row[1], lambda + 5 * mu / 6);
    const Mat9 C = linear_elasticity_tensor(mu, lambda + 2 * mu / 3);
    EXPECT_LE(relative_error(material->d2psi_dF2(Mat3::Identity(), row), C), 1e-12);
    // Using the Lamé values directly as (μ', λ') would not match.
    const std::vector<double> naive{mu, lambda};
    EXPECT_GT(relative_error(material->d2psi_dF2(Mat3::Identity(), naive), C), 0.05);
}

TEST(StableNeoHookean, UniaxialStretchMatchesTheHandDerivedStress)
{
    // F = diag(s, t, t): I_C = s² + 2t², J = s t², α = 1 + 3μ'/(4λ'),
    //     P_11 = ∂ψ/∂s = μ' s + λ' (J − α) t² − μ' s / (I_C + 1).
    const auto material = make_material("stable_neo_hookean");
    const double mu = 4.0e4;
    const double lambda = 1.1e5;
    const double alpha = 1 + 3 * mu / (4 * lambda);
    const std::vector<double> row{mu, lambda};
    for (const auto& [s, t] : {std::pair{1.3, 0.9}, std::pair{0.6, 1.1}, std::pair{-0.4, 0.8}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double J = s * t * t;
        const double I_C = s * s + 2 * t * t;
        const double psi = mu / 2 * (I_C - 3) + lambda / 2 * (J - alpha) * (J - alpha) -
                           mu / 2 * std::log(I_C + 1) -
                           (lambda / 2 * (1 - alpha) * (1 - alpha) - mu / 2 * std::log(4.0));
        const double P11 = mu * s + lambda * (J - alpha) * t * t - mu * s / (I_C + 1);
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * mu);
        EXPECT_NEAR(material->P(F, row)(0, 0), P11, 1e-12 * mu);
    }
}

TEST(StableNeoHookean, FiniteAndSmoothThroughInversion)
{
    // ψ along F = diag(1, 1, z) for z from 0.5 down to −0.5: finite, and its derivative
    // P_33 continuous at z = 0 (no barrier, unlike neo_hookean).
    const auto material = make_material("stable_neo_hookean");
    const std::vector<double> row = material->parameters_from_lame(1.0, 4.0);
    const double below = material->P(Vec3(1.0, 1.0, -1e-9).asDiagonal(), row)(2, 2);
    const double above = material->P(Vec3(1.0, 1.0, 1e-9).asDiagonal(), row)(2, 2);
    EXPECT_NEAR(below, above, 1e-7);
    for (double z = 0.5; z >= -0.5; z -= 0.1)
        EXPECT_TRUE(std::isfinite(material->psi(Vec3(1.0, 1.0, z).asDiagonal(), row))) << z;
}

}  // namespace
}  // namespace sinew::materials
