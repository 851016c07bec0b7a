#include <sinew/materials/polar_decomposition.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(RotationVariantSvd, ProperRotationsAndSignedSingularValues)
{
    for (const Sample& s : sample_deformations(true)) {
        const RotationVariantSvd svd = rotation_variant_svd(s.F);
        SCOPED_TRACE(describe(s.F));
        EXPECT_NEAR(svd.U.determinant(), 1.0, 1e-12);
        EXPECT_NEAR(svd.V.determinant(), 1.0, 1e-12);
        EXPECT_LE((svd.U.transpose() * svd.U - Mat3::Identity()).norm(), 1e-12);
        EXPECT_LE((svd.V.transpose() * svd.V - Mat3::Identity()).norm(), 1e-12);
        const Mat3 F = svd.U * svd.sigma.asDiagonal() * svd.V.transpose();
        EXPECT_LE(relative_error(F, s.F), 1e-12);
        EXPECT_GE(svd.sigma[0], svd.sigma[1]);
        EXPECT_GE(svd.sigma[1], std::abs(svd.sigma[2]));
        EXPECT_EQ(svd.sigma[2] < 0.0, s.F.determinant() < 0.0);
    }
}

TEST(PolarRotationDerivative, MatchesFiniteDifferencesOfR)
{
    const auto R = [](const VecX& x) -> VecX {
        const RotationVariantSvd svd = rotation_variant_svd(unvec(x));
        return vec(svd.U * svd.V.transpose());
    };
    for (const Sample& s : sample_deformations(true)) {
        const Mat9 dR_dF = polar_rotation_derivative(rotation_variant_svd(s.F));
        EXPECT_LE(relative_error(dR_dF, fd_jacobian(R, vec(s.F), FD_STEP)), FD_TOLERANCE)
            << describe(s.F);
        EXPECT_LE((dR_dF - dR_dF.transpose()).norm(), 1e-12 * dR_dF.norm());
    }
}

TEST(PolarRotationDerivative, AtIdentityIsTheProjectionOntoSkewMatrices)
{
    // dR = skew(dF) at F = I.
    const Mat9 dR_dF = polar_rotation_derivative(rotation_variant_svd(Mat3::Identity()));
    for (unsigned seed = 1; seed <= 3; ++seed) {
        const Mat3 dF = random_deformation_gradient(seed, 0.5) - Mat3::Identity();
        const Mat3 dR = unvec(dR_dF * vec(dF));
        EXPECT_LE(relative_error(dR, 0.5 * (dF - dF.transpose())), 1e-12);
    }
}

TEST(PolarRotationDerivative, FiniteWhereSingularValuesCancel)
{
    const Mat9 dR_dF = polar_rotation_derivative(rotation_variant_svd(Vec3(1, 1, -1).asDiagonal()));
    EXPECT_TRUE(dR_dF.allFinite());
}

}  // namespace
}  // namespace sinew::materials
