#include <sinew/materials/neo_hookean_isochoric.hpp>

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(NeoHookeanIsochoric, CourseMappingHasBulkModulusLambdaNotLambdaPlusTwoThirdsMu)
{
    // The documented exception: C = μ/2, D = λ/2 gives shear μ, but bulk 2D = λ.
    const auto material = make_material("neo_hookean_isochoric");
    const double mu = 3.0e4;
    const double lambda = 1.2e5;
    const std::vector<double> row = material->parameters_from_lame(mu, lambda);
    EXPECT_EQ(row, (std::vector<double>{mu / 2, lambda / 2}));
    const SmallStrainModuli moduli = material->small_strain_moduli(row.data());
    EXPECT_DOUBLE_EQ(moduli.shear, mu);
    EXPECT_DOUBLE_EQ(moduli.bulk, lambda);
    EXPECT_NE(moduli.bulk, lambda + 2 * mu / 3);
    // and the Hessian at rest agrees: a volumetric strain e costs ½ K (3e)² with K = λ.
    const Vec9 v = vec(Mat3::Identity());
    const double e = 1.0;
    EXPECT_NEAR(0.5 * e * e * v.dot(material->d2psi_dF2(Mat3::Identity(), row) * v),
                0.5 * lambda * 9 * e * e, 1e-9 * lambda);
}

TEST(NeoHookeanIsochoric, UniaxialStretchMatchesTheHandDerivedStress)
{
    // F = diag(s, t, t): J = s t², J^(−2/3) I_C = (s² + 2t²) (s t²)^(−2/3), so
    //     ψ = C ((s² + 2t²)(s t²)^(−2/3) − 3) + D (s t² − 1)²
    //     P_11 = ∂ψ/∂s = C (s t²)^(−2/3) (2s − 2/3 (s² + 2t²)/s) + 2D (s t² − 1) t².
    const auto material = make_material("neo_hookean_isochoric");
    const double C = 1.5e4;
    const double D = 6.0e4;
    const std::vector<double> row{C, D};
    for (const auto& [s, t] : {std::pair{1.3, 0.9}, std::pair{0.6, 1.1}, std::pair{2.0, 0.5}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double J = s * t * t;
        const double I_C = s * s + 2 * t * t;
        const double psi = C * (I_C * std::pow(J, -2.0 / 3.0) - 3) + D * (J - 1) * (J - 1);
        const double P11 = C * std::pow(J, -2.0 / 3.0) * (2 * s - 2.0 / 3.0 * I_C / s) +
                           2 * D * (J - 1) * t * t;
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * std::abs(psi));
        EXPECT_NEAR(material->P(F, row)(0, 0), P11, 1e-12 * std::abs(P11));
    }
}

TEST(NeoHookeanIsochoric, ShearTermIsBlindToVolumeChange)
{
    // Pure dilation F = aI changes only the D (J − 1)² term.
    const auto material = make_material("neo_hookean_isochoric");
    const std::vector<double> row{2.0, 5.0};
    for (double a : {0.7, 1.2, 1.9}) {
        const double J = a * a * a;
        EXPECT_NEAR(material->psi(a * Mat3::Identity(), row), 5.0 * (J - 1) * (J - 1), 1e-12 * J);
    }
}

TEST(NeoHookeanIsochoric, InfiniteForNonPositiveJ)
{
    const auto material = make_material("neo_hookean_isochoric");
    const std::vector<double> row{2.0, 5.0};
    const double inf = std::numeric_limits<double>::infinity();
    EXPECT_EQ(material->psi(Vec3(1.0, 1.0, -0.1).asDiagonal(), row), inf);
    EXPECT_EQ(material->psi(Vec3(1.0, 1.0, 0.0).asDiagonal(), row), inf);
    EXPECT_EQ(material->P(Vec3(1.0, 1.0, -0.1).asDiagonal(), row), Mat3::Zero());
    EXPECT_TRUE(std::isfinite(material->psi(Vec3(1.0, 1.0, 1e-6).asDiagonal(), row)));
}

}  // namespace
}  // namespace sinew::materials
