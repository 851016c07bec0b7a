#include <sinew/materials/mooney_rivlin.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(MooneyRivlin, WithoutTheSecondInvariantItIsNeoHookean)
{
    // c01 = 0: ψ = c10 (I_C − 3) − 2 c10 ln J + κ/2 ln² J, the Neo-Hookean with μ = 2 c10, λ = κ.
    const auto mooney_rivlin = make_material("mooney_rivlin");
    const auto neo_hookean = make_material("neo_hookean");
    const std::vector<double> row{0.7, 0.0, 3.1};
    const std::vector<double> neo_row{1.4, 3.1};
    for (const Sample& s : sample_deformations(false)) {
        SCOPED_TRACE(describe_input(s.F, row));
        EXPECT_NEAR(mooney_rivlin->psi(s.F, row), neo_hookean->psi(s.F, neo_row),
                    1e-12 * std::abs(neo_hookean->psi(s.F, neo_row)) + 1e-14);
        EXPECT_LE(relative_error(mooney_rivlin->P(s.F, row), neo_hookean->P(s.F, neo_row)), 1e-12);
        EXPECT_LE(relative_error(mooney_rivlin->d2psi_dF2(s.F, row),
                                 neo_hookean->d2psi_dF2(s.F, neo_row)),
                  1e-12);
    }
}

TEST(MooneyRivlin, UniaxialStretchMatchesTheHandDerivedStress)
{
    // F = diag(s, t, t): I_C = s² + 2t², II_C = 2 s² t² + t⁴, J = s t², c = c10 + 2 c01:
    //     P_11 = ∂ψ/∂s = 2 c10 s + 4 c01 s t² − 2c/s + κ ln J / s
    //     P_22 = ½ ∂ψ/∂t = 2 c10 t + c01 (2 s² t + 2 t³) − 2c/t + κ ln J / t.
    const auto material = make_material("mooney_rivlin");
    const double c10 = 3e3, c01 = 1.2e3, kappa = 5e4;
    const std::vector<double> row{c10, c01, kappa};
    const double c = c10 + 2 * c01;
    for (const auto& [s, t] : {std::pair{1.3, 0.9}, std::pair{0.6, 1.1}, std::pair{2.0, 0.5}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double log_J = std::log(s * t * t);
        const double psi = c10 * (s * s + 2 * t * t - 3) + c01 * (2 * s * s * t * t + t * t * t * t - 3) -
                           2 * c * log_J + 0.5 * kappa * log_J * log_J;
        const double P11 = 2 * c10 * s + 4 * c01 * s * t * t - 2 * c / s + kappa * log_J / s;
        const double P22 = 2 * c10 * t + c01 * (2 * s * s * t + 2 * t * t * t) - 2 * c / t + kappa * log_J / t;
        const Mat3 P = material->P(F, row);
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * std::abs(psi));
        EXPECT_NEAR(P(0, 0), P11, 1e-12 * std::abs(P11));
        EXPECT_NEAR(P(1, 1), P22, 1e-12 * std::abs(P22));
        EXPECT_NEAR(P(2, 2), P22, 1e-12 * std::abs(P22));
    }
}

TEST(MooneyRivlin, BadParametersAreNamed)
{
    const auto material = make_material("mooney_rivlin");
    EXPECT_NE(material->check_parameters(std::vector<double>{1.0, -0.5, 3.0}.data()).find("c01"),
              std::string::npos);
    EXPECT_NE(material->check_parameters(std::vector<double>{0.0, 0.0, 3.0}.data()).find("c10 + c01"),
              std::string::npos);
    EXPECT_NE(material->check_parameters(std::vector<double>{1.0, 1.0, -20.0}.data()).find("kappa"),
              std::string::npos);
    EXPECT_EQ(material->check_parameters(std::vector<double>{0.0, 1.0, 3.0}.data()), "");
}

TEST(MooneyRivlin, InvertedElementsAreForbidden)
{
    const auto material = make_material("mooney_rivlin");
    const std::vector<double> row{1.0, 0.5, 3.0};
    const Mat3 F = Vec3(1.0, 1.0, -0.5).asDiagonal();
    EXPECT_EQ(material->psi(F, row), std::numeric_limits<double>::infinity());
    EXPECT_EQ(material->P(F, row), Mat3::Zero());
    EXPECT_EQ(material->d2psi_dF2(F, row), Mat9::Zero());
}

}  // namespace
}  // namespace sinew::materials
