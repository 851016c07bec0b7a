#include <sinew/materials/neo_hookean.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(NeoHookean, UniaxialStretchMatchesTheHandDerivedStress)
{
    // F = diag(s, t, t): I_C = s² + 2t², J = s t², and
    //     ψ(s, t) = μ/2 (s² + 2t² − 3) − μ ln(s t²) + λ/2 ln²(s t²)
    //     P_11 = ∂ψ/∂s = μ s − μ/s + λ ln(s t²)/s,  P_22 = ½ ∂ψ/∂t = μ t − μ/t + λ ln(s t²)/t.
    const auto material = make_material("neo_hookean");
    const double mu = 2.0e4;
    const double lambda = 9.0e4;
    const std::vector<double> row = material->parameters_from_lame(mu, lambda);
    for (const auto& [s, t] : {std::pair{1.3, 0.9}, std::pair{0.6, 1.1}, std::pair{2.0, 0.5}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double log_J = std::log(s * t * t);
        const double psi = 0.5 * mu * (s * s + 2 * t * t - 3) - mu * log_J +
                           0.5 * lambda * log_J * log_J;
        const double P11 = mu * s - mu / s + lambda * log_J / s;
        const double P22 = mu * t - mu / t + lambda * log_J / t;
        const Mat3 P = material->P(F, row);
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * std::abs(psi));
        EXPECT_NEAR(P(0, 0), P11, 1e-12 * std::abs(P11));
        EXPECT_NEAR(P(1, 1), P22, 1e-12 * std::abs(P22));
        EXPECT_NEAR(P(2, 2), P22, 1e-12 * std::abs(P22));
        EXPECT_LE((P - Mat3(P.diagonal().asDiagonal())).norm(), 1e-12 * P.norm());
    }
}

TEST(NeoHookean, OutsideItsDomainStressAndHessianAreZero)
{
    const auto material = make_material("neo_hookean");
    const std::vector<double> row{1.0, 3.0};
    const Mat3 F = Vec3(1.0, 1.0, -0.5).asDiagonal();
    EXPECT_EQ(material->psi(F, row), std::numeric_limits<double>::infinity());
    EXPECT_EQ(material->P(F, row), Mat3::Zero());
    EXPECT_EQ(material->d2psi_dF2(F, row), Mat9::Zero());
}

TEST(NeoHookean, EnergyGrowsWithoutBoundTowardsInversion)
{
    // The −μ ln J barrier: ψ → +∞ as J → 0⁺, which is what makes +∞ at J ≤ 0 consistent.
    const auto material = make_material("neo_hookean");
    const std::vector<double> row{1.0, 3.0};
    double previous = 0.0;
    for (double J : {1e-1, 1e-3, 1e-6, 1e-9}) {
        const double psi = material->psi(Vec3(1.0, 1.0, J).asDiagonal(), row);
        EXPECT_GT(psi, previous);
        previous = psi;
    }
    EXPECT_GT(previous, 100.0);
}

}  // namespace
}  // namespace sinew::materials
