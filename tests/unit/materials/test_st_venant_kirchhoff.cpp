#include <sinew/materials/st_venant_kirchhoff.hpp>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(StVenantKirchhoff, UniaxialStretchMatchesTheHandDerivedStress)
{
    // F = diag(s, t, t): E = ½ diag(s² − 1, t² − 1, t² − 1),
    //     P_11 = s S_11 = s (μ (s² − 1) + λ/2 (s² + 2t² − 3)).
    const auto material = make_material("stvk");
    const double mu = 1.2;
    const double lambda = 2.9;
    const std::vector<double> row{mu, lambda};
    for (const auto& [s, t] : {std::pair{1.3, 0.9}, std::pair{0.6, 1.1}, std::pair{-0.5, 1.0}}) {
        const Mat3 F = Vec3(s, t, t).asDiagonal();
        const double E11 = 0.5 * (s * s - 1);
        const double E22 = 0.5 * (t * t - 1);
        const double tr_E = E11 + 2 * E22;
        const double psi = mu * (E11 * E11 + 2 * E22 * E22) + 0.5 * lambda * tr_E * tr_E;
        const double P11 = s * (2 * mu * E11 + lambda * tr_E);
        SCOPED_TRACE(describe_input(F, row));
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * std::abs(psi));
        EXPECT_NEAR(material->P(F, row)(0, 0), P11, 1e-12 * std::abs(P11) + 1e-15);
    }
}

TEST(StVenantKirchhoff, CollapsedElementFeelsNoRestoringStress)
{
    // The well-known weakness: at F = diag(1, 1, 0), P_33 = 0 and nothing restores the volume.
    const auto material = make_material("stvk");
    const std::vector<double> row{1.0, 1.0};
    EXPECT_NEAR(material->P(Vec3(1.0, 1.0, 0.0).asDiagonal(), row)(2, 2), 0.0, 1e-15);
}

}  // namespace
}  // namespace sinew::materials
