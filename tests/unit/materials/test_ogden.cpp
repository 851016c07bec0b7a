#include <sinew/materials/ogden.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(Ogden, OneTermWithAlphaTwoIsNeoHookean)
{
    // μ₁ = μ, α₁ = 2: μ/2 (Σ σ² − 3) − μ ln J + κ/2 ln² J is the Neo-Hookean with λ = κ.
    const auto ogden = make_material("ogden");
    const auto neo_hookean = make_material("neo_hookean");
    const std::vector<double> row{1.3, 2.0, 0.0, 1.0, 0.0, 1.0, 4.2};
    const std::vector<double> neo_row{1.3, 4.2};
    for (const Sample& s : sample_deformations(false)) {
        SCOPED_TRACE(describe_input(s.F, row));
        const double psi = neo_hookean->psi(s.F, neo_row);
        EXPECT_NEAR(ogden->psi(s.F, row), psi, 1e-11 * std::abs(psi) + 1e-13);
        EXPECT_LE(relative_error(ogden->P(s.F, row), neo_hookean->P(s.F, neo_row)), 1e-10);
        EXPECT_LE(relative_error(ogden->d2psi_dF2(s.F, row), neo_hookean->d2psi_dF2(s.F, neo_row)),
                  1e-9);
    }
}

TEST(Ogden, UniaxialStretchMatchesTheHandDerivedStress)
{
    // F = diag(s, t, t): P_11 = Σ μ_i s^(α_i − 1) + (κ ln J − Σ μ_i)/s.
    const auto material = make_material("ogden");
    const std::vector<double> row = material->parameters_from_lame(4e5, 2e6);
    double mu_sum = 0.0;
    for (int i = 0; i < OGDEN_TERMS; ++i) mu_sum += row[2 * i];
    for (const auto& [s, t] : {std::pair{1.3, 0.9}, std::pair{0.6, 1.1}, std::pair{2.0, 0.5}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double log_J = std::log(s * t * t);
        double psi = -mu_sum * log_J + 0.5 * row[6] * log_J * log_J;
        double P11 = (row[6] * log_J - mu_sum) / s;
        for (int i = 0; i < OGDEN_TERMS; ++i) {
            const double mu = row[2 * i], alpha = row[2 * i + 1];
            psi += mu / alpha * (std::pow(s, alpha) + 2 * std::pow(t, alpha) - 3);
            P11 += mu * std::pow(s, alpha - 1);
        }
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(material->psi(F, row), psi, 1e-11 * std::abs(psi));
        EXPECT_NEAR(material->P(F, row)(0, 0), P11, 1e-11 * std::abs(P11));
    }
}

TEST(Ogden, HessianMatchesFiniteDifferencesAtRepeatedStretches)
{
    // Equal singular values are where the eigensystem's divided differences become limits.
    const auto material = make_material("ogden");
    const std::vector<double> row = material->parameters_from_lame(1.0, 3.0);
    const Mat3 R = random_rotation(17);
    for (const Vec3& sigma : {Vec3(1.2, 1.2, 0.8), Vec3(0.9, 0.9, 0.9), Vec3(1.5, 0.7, 0.7),
                              Vec3(1.1, 1.1 + 1e-7, 0.6)}) {
        const Mat3 F = R * sigma.asDiagonal() * random_rotation(23).transpose();
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_LE(P_error(*material, F, row), FD_TOLERANCE);
        EXPECT_LE(hessian_error(*material, F, row), FD_TOLERANCE);
    }
}

TEST(Ogden, BadParametersAreNamed)
{
    const auto material = make_material("ogden");
    std::vector<double> row = material->parameters_from_lame(1.0, 3.0);
    row[3] = -row[3];  // μ₂ α₂ < 0
    EXPECT_NE(material->check_parameters(row.data()).find("mu2"), std::string::npos)
        << material->check_parameters(row.data());
    const std::vector<double> empty{0.0, 1.0, 0.0, 1.0, 0.0, 1.0, 3.0};
    EXPECT_NE(material->check_parameters(empty.data()).find("mu1"), std::string::npos);
    // Absent terms may leave α at anything, zero included.
    const std::vector<double> one_term{2.0, 1.0, 0.0, 0.0, 0.0, 0.0, 3.0};
    EXPECT_EQ(material->check_parameters(one_term.data()), "");
    EXPECT_TRUE(std::isfinite(material->psi(Vec3(1.1, 0.9, 1.0).asDiagonal(), one_term)));
}

}  // namespace
}  // namespace sinew::materials
