#include <sinew/materials/fung.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(Fung, WithoutStiffeningItIsNeoHookean)
{
    const auto fung = make_material("fung");
    const auto neo_hookean = make_material("neo_hookean");
    const std::vector<double> neo_row{1.3, 4.2};
    for (double b : {0.0, 1e-13}) {
        const std::vector<double> row{1.3, b, 4.2};
        for (const Sample& s : sample_deformations(false)) {
            SCOPED_TRACE(describe_input(s.F, row));
            const double psi = neo_hookean->psi(s.F, neo_row);
            EXPECT_NEAR(fung->psi(s.F, row), psi, 1e-11 * std::abs(psi) + 1e-13);
            EXPECT_LE(relative_error(fung->P(s.F, row), neo_hookean->P(s.F, neo_row)), 1e-11);
            EXPECT_LE(relative_error(fung->d2psi_dF2(s.F, row), neo_hookean->d2psi_dF2(s.F, neo_row)),
                      1e-11);
        }
    }
}

TEST(Fung, UniaxialStretchMatchesTheHandDerivedStressAndStiffens)
{
    // F = diag(s, t, t), x = s² + 2t² − 3: P_11 = μ e^(bx) s − μ/s + λ ln J / s.
    const auto material = make_material("fung");
    const double mu = 1e4, b = 2.5, lambda = 1e5;
    const std::vector<double> row{mu, b, lambda};
    for (const auto& [s, t] : {std::pair{1.3, 0.9}, std::pair{0.6, 1.1}, std::pair{1.6, 0.8}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double x = s * s + 2 * t * t - 3;
        const double log_J = std::log(s * t * t);
        const double psi = mu / (2 * b) * (std::exp(b * x) - 1) - mu * log_J + 0.5 * lambda * log_J * log_J;
        const double P11 = mu * std::exp(b * x) * s - mu / s + lambda * log_J / s;
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * std::abs(psi));
        EXPECT_NEAR(material->P(F, row)(0, 0), P11, 1e-12 * std::abs(P11));
    }
    // Under pure shear-free stretch at J = 1 the stress grows faster than Neo-Hookean's.
    const auto neo_hookean = make_material("neo_hookean");
    const Mat3 F = Vec3(1.5, 1 / std::sqrt(1.5), 1 / std::sqrt(1.5)).asDiagonal();
    EXPECT_GT(material->P(F, row)(0, 0), 3.0 * neo_hookean->P(F, std::vector<double>{mu, lambda})(0, 0));
}

TEST(Fung, OverflowingExponentIsAnInfiniteEnergyNotANaN)
{
    const auto material = make_material("fung");
    const std::vector<double> row{1.0, 400.0, 3.0};
    const Mat3 F = Vec3(2.0, 1.0, 1.0).asDiagonal();  // b (I_C − 3) = 1200
    EXPECT_EQ(material->psi(F, row), std::numeric_limits<double>::infinity());
    EXPECT_TRUE(material->P(F, row).allFinite());
    EXPECT_TRUE(material->d2psi_dF2(F, row, PsdProjection::CLAMP).allFinite());
}

TEST(Fung, BadParametersAreNamed)
{
    const auto material = make_material("fung");
    EXPECT_NE(material->check_parameters(std::vector<double>{1.0, -0.5, 3.0}.data()).find("b ="),
              std::string::npos);
    EXPECT_NE(material->check_parameters(std::vector<double>{1.0, 0.5, -3.0}.data()).find("lambda"),
              std::string::npos);
}

}  // namespace
}  // namespace sinew::materials
