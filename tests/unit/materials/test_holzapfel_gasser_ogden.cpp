#include <sinew/materials/holzapfel_gasser_ogden.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

/// (μ, λ, k1, k2, κ, a, a₂) as a row.
std::vector<double> hgo_row(double mu, double lambda, double k1, double k2, double kappa,
                            const Vec3& a, const Vec3& a2 = Vec3::Zero())
{
    return {mu, lambda, k1, k2, kappa, a[0], a[1], a[2], a2[0], a2[1], a2[2]};
}

TEST(HolzapfelGasserOgden, FibresAreSlackInCompressionSoTheMatrixAloneResponds)
{
    const auto hgo = make_material("holzapfel_gasser_ogden");
    const auto neo_hookean = make_material("neo_hookean");
    const std::vector<double> row = hgo_row(1.0, 4.0, 5.0, 2.0, 0.0, Vec3::UnitX());
    const std::vector<double> neo_row{1.0, 4.0};
    const Mat3 F = Vec3(0.9, 1.05, 1.02).asDiagonal();  // the fibre (x) shortens
    EXPECT_EQ(hgo->psi(F, row), neo_hookean->psi(F, neo_row));
    EXPECT_EQ(hgo->P(F, row), neo_hookean->P(F, neo_row));
    EXPECT_EQ(hgo->d2psi_dF2(F, row), neo_hookean->d2psi_dF2(F, neo_row));
}

TEST(HolzapfelGasserOgden, StretchAlongTheFibreMatchesTheHandDerivedStress)
{
    // a = x, κ = 0, F = diag(s, t, t): E = s² − 1, P_11 = P_11^NH + 2 k1 E exp(k2 E²) s.
    const auto hgo = make_material("holzapfel_gasser_ogden");
    const auto neo_hookean = make_material("neo_hookean");
    const double k1 = 3.0, k2 = 1.5;
    const std::vector<double> row = hgo_row(1.0, 4.0, k1, k2, 0.0, Vec3(2.0, 0.0, 0.0));
    for (const auto& [s, t] : {std::pair{1.1, 0.95}, std::pair{1.3, 0.9}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double E = s * s - 1;
        const double psi = neo_hookean->psi(F, std::vector<double>{1.0, 4.0}) +
                           k1 / (2 * k2) * (std::exp(k2 * E * E) - 1);
        const double P11 = neo_hookean->P(F, std::vector<double>{1.0, 4.0})(0, 0) +
                           2 * k1 * E * std::exp(k2 * E * E) * s;
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(hgo->psi(F, row), psi, 1e-12 * std::abs(psi));
        EXPECT_NEAR(hgo->P(F, row)(0, 0), P11, 1e-12 * std::abs(P11));
    }
}

TEST(HolzapfelGasserOgden, StiffAlongItsFibresSoftAcross)
{
    const auto hgo = make_material("holzapfel_gasser_ogden");
    const std::vector<double> row = hgo_row(1.0, 4.0, 20.0, 1.0, 0.05, Vec3::UnitX());
    const double along = hgo->psi(Vec3(1.2, 1.0, 1.0).asDiagonal(), row);
    const double across = hgo->psi(Vec3(1.0, 1.2, 1.0).asDiagonal(), row);
    EXPECT_GT(along, 5.0 * across);
}

TEST(HolzapfelGasserOgden, RotatingBodyAndFibresTogetherChangesNothing)
{
    // Material frame consistency: ψ(Q F Qᵀ; Q a) = ψ(F; a).
    const auto hgo = make_material("holzapfel_gasser_ogden");
    const Vec3 a(0.3, 0.8, -0.2);
    const Vec3 a2(-0.5, 0.1, 0.9);
    for (const Sample& s : sample_deformations(false)) {
        const Mat3 Q = random_rotation(300 + s.seed);
        const std::vector<double> row = hgo_row(1.0, 4.0, 2.0, 0.7, 0.1, a, a2);
        const std::vector<double> rotated = hgo_row(1.0, 4.0, 2.0, 0.7, 0.1, Q * a, Q * a2);
        const double psi = hgo->psi(s.F, row);
        EXPECT_NEAR(hgo->psi(Q * s.F * Q.transpose(), rotated), psi, 1e-11 * std::abs(psi))
            << describe_input(s.F, row);
    }
}

TEST(HolzapfelGasserOgden, TwoFamiliesAddUp)
{
    const auto hgo = make_material("holzapfel_gasser_ogden");
    const auto neo_hookean = make_material("neo_hookean");
    const Mat3 F = random_deformation_gradient(5, 0.3);
    const Vec3 a(1, 1, 0), b(1, -1, 0);
    const double matrix = neo_hookean->psi(F, std::vector<double>{1.0, 4.0});
    const double first = hgo->psi(F, hgo_row(1.0, 4.0, 2.0, 0.7, 0.0, a)) - matrix;
    const double second = hgo->psi(F, hgo_row(1.0, 4.0, 2.0, 0.7, 0.0, b)) - matrix;
    EXPECT_NEAR(hgo->psi(F, hgo_row(1.0, 4.0, 2.0, 0.7, 0.0, a, b)), matrix + first + second,
                1e-12 * (matrix + first + second));
}

TEST(HolzapfelGasserOgden, BadParametersAreNamed)
{
    const auto hgo = make_material("holzapfel_gasser_ogden");
    const auto problem = [&](const std::vector<double>& row) { return hgo->check_parameters(row.data()); };
    EXPECT_NE(problem(hgo_row(1, 4, 2, 1, 0.5, Vec3::UnitX())).find("dispersion"), std::string::npos);
    EXPECT_NE(problem(hgo_row(1, 4, -2, 1, 0, Vec3::UnitX())).find("k1"), std::string::npos);
    EXPECT_NE(problem(hgo_row(1, 4, 2, -1, 0, Vec3::UnitX())).find("k2"), std::string::npos);
    EXPECT_NE(problem(hgo_row(1, 4, 2, 1, 0, Vec3::Zero())).find("fibre"), std::string::npos);
    EXPECT_EQ(problem(hgo_row(1, 4, 2, 1, 0, Vec3::UnitZ())), "");
}

}  // namespace
}  // namespace sinew::materials
