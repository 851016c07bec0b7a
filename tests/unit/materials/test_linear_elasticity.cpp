#include <sinew/materials/linear_elasticity.hpp>

#include <gtest/gtest.h>

#include <sinew/materials/material.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(LinearElasticity, HessianIsTheConstantElasticityTensor)
{
    const auto material = make_material("linear");
    const double mu = 2.5;
    const double lambda = 7.0;
    const std::vector<double> row{mu, lambda};
    const Mat9 C = linear_elasticity_tensor(mu, lambda + 2 * mu / 3);
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const Mat3 F = random_deformation_gradient(seed, 0.5, seed % 2 == 1);
        EXPECT_LE(relative_error(material->d2psi_dF2(F, row), C), 1e-15)
            << describe_input(F, row);
    }
}

TEST(LinearElasticity, EnergyIsQuadraticInTheSymmetricStrain)
{
    // ψ(F) = ½ vec(F − I)ᵀ C vec(F − I), and the skew part of F − I costs nothing.
    const auto material = make_material("linear");
    const std::vector<double> row{1.5, 4.0};
    const Mat9 C = linear_elasticity_tensor(1.5, 4.0 + 1.0);
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const Mat3 F = random_deformation_gradient(seed, 0.4);
        const Vec9 u = vec(F - Mat3::Identity());
        const double psi = 0.5 * u.dot(C * u);
        EXPECT_NEAR(material->psi(F, row), psi, 1e-12 * psi) << describe_input(F, row);
        const Mat3 W = 0.5 * (F - F.transpose());
        EXPECT_NEAR(material->psi(Mat3::Identity() + W, row), 0.0, 1e-14);
    }
}

}  // namespace
}  // namespace sinew::materials
