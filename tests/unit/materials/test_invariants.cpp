#include <sinew/materials/invariants.hpp>

#include <cmath>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(Invariants, CofactorIsTheGradientOfJ)
{
    for (const Sample& s : sample_deformations(true)) {
        const auto J = [](const VecX& x) { return unvec(x).determinant(); };
        const Mat3 G = cofactor(s.F);
        EXPECT_LE(relative_error(vec(G), fd_gradient(J, vec(s.F))), 1e-8) << describe(s.F);
        EXPECT_LE(relative_error(G, s.F.determinant() * s.F.inverse().transpose()), 1e-12)
            << describe(s.F);
    }
}

TEST(Invariants, SecondDerivativeOfJIsTheGradientOfTheCofactor)
{
    for (const Sample& s : sample_deformations(true)) {
        const auto G = [](const VecX& x) -> VecX { return vec(cofactor(unvec(x))); };
        const Mat9 H = d2J_dF2(s.F);
        EXPECT_LE(relative_error(H, fd_jacobian(G, vec(s.F))), 1e-8) << describe(s.F);
        EXPECT_EQ(H, H.transpose());
    }
}

TEST(Invariants, ChainRuleMatchesFiniteDifferences)
{
    // A made-up ψ(I_C, J) = sin(I_C) J + I_C² + exp(J): every derivative slot is non-zero.
    const auto psi = [](const Mat3& F) {
        const double I = invariant_I_C(F);
        const double J = F.determinant();
        return std::sin(I) * J + I * I + std::exp(J);
    };
    const auto P_of = [](const Mat3& F) {
        const double I = invariant_I_C(F);
        const Mat3 G = cofactor(F);
        const double J = F.col(0).dot(G.col(0));
        InvariantDerivatives d;
        d.psi_I = std::cos(I) * J + 2 * I;
        d.psi_J = std::sin(I) + std::exp(J);
        d.psi_II = -std::sin(I) * J + 2;
        d.psi_IJ = std::cos(I);
        d.psi_JJ = std::exp(J);
        Mat3 P;
        Mat9 H;
        invariant_chain_rule(F, G, d, &P, &H);
        return std::pair{P, H};
    };
    for (const Sample& s : sample_deformations(true)) {
        const auto [P, H] = P_of(s.F);
        const VecX P_fd = fd_gradient([&](const VecX& x) { return psi(unvec(x)); }, vec(s.F));
        const MatX H_fd =
            fd_jacobian([&](const VecX& x) -> VecX { return vec(P_of(unvec(x)).first); }, vec(s.F));
        EXPECT_LE(relative_error(vec(P), P_fd), FD_TOLERANCE) << describe(s.F);
        EXPECT_LE(relative_error(H, H_fd), FD_TOLERANCE) << describe(s.F);
    }
}

}  // namespace
}  // namespace sinew::materials
