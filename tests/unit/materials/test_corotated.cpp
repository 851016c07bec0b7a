#include <sinew/materials/corotated.hpp>

#include <cmath>

#include <Eigen/SVD>
#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(Corotated, EnergyIsDistanceToTheClosestRotation)
{
    // For J > 0 the polar rotation is the closest rotation to F: R = U Vᵀ of any SVD, and
    // ψ = μ ‖F − R‖² + λ/2 (tr(RᵀF) − 3)², computed here without the model's own SVD.
    const auto material = make_material("corotated");
    const double mu = 1.4;
    const double lambda = 3.3;
    const std::vector<double> row{mu, lambda};
    for (unsigned seed = 1; seed <= 10; ++seed) {
        const Mat3 F = random_deformation_gradient(seed, 0.3);
        ASSERT_GT(F.determinant(), 0.0);
        const Eigen::JacobiSVD<Mat3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
        const Mat3 R = svd.matrixU() * svd.matrixV().transpose();
        const double tr = (R.transpose() * F).trace() - 3.0;
        const double psi = mu * (F - R).squaredNorm() + 0.5 * lambda * tr * tr;
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * psi) << describe_input(F, row);
        const Mat3 P = 2 * mu * (F - R) + lambda * tr * R;
        EXPECT_LE(relative_error(material->P(F, row), P), 1e-12) << describe_input(F, row);
    }
}

TEST(Corotated, InvertedElementIsPushedBackOut)
{
    // A reflected element along z has signed σ₂ < 0; the stress along z must push it towards
    // positive stretch (P_33 < 0 at F_33 < 0 means the energy decreases as F_33 grows).
    const auto material = make_material("corotated");
    const std::vector<double> row{1.0, 1.0};
    const Mat3 F = Vec3(1.0, 1.0, -0.3).asDiagonal();
    EXPECT_NEAR(material->psi(F, row), 1.3 * 1.3 + 0.5 * 1.3 * 1.3, 1e-12);
    EXPECT_LT(material->P(F, row)(2, 2), 0.0);
}

TEST(Corotated, HessianStaysFiniteWhereThePolarRotationIsNotDifferentiable)
{
    // σ₁ + σ₂ = 0: F = diag(1, 0.5, −0.5). The derivative of R is capped, not infinite.
    const auto material = make_material("corotated");
    const std::vector<double> row{1.0, 1.0};
    const Mat3 F = Vec3(1.0, 0.5, -0.5).asDiagonal();
    EXPECT_TRUE(material->d2psi_dF2(F, row).allFinite());
    EXPECT_TRUE(material->d2psi_dF2(F, row, PsdProjection::CLAMP).allFinite());
}

}  // namespace
}  // namespace sinew::materials
