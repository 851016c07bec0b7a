#include <sinew/materials/psd_projection.hpp>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

// Q diag(lambda) Qᵀ with a random orthogonal Q.
Mat9 with_eigenvalues(const Vec9& lambda, unsigned seed)
{
    Mat9 A;
    for (int i = 0; i < 81; ++i) A.data()[i] = std::sin(1.7 * i + seed);
    const Eigen::HouseholderQR<Mat9> qr(A);
    const Mat9 Q = qr.householderQ();
    return Q * lambda.asDiagonal() * Q.transpose();
}

Vec9 eigenvalues(const Mat9& H) { return Eigen::SelfAdjointEigenSolver<Mat9>(H).eigenvalues(); }

TEST(ProjectPsd, ClampZeroesNegativeEigenvaluesAndKeepsTheOthers)
{
    Vec9 lambda;
    lambda << -3, -1, 0, 0.5, 1, 2, 4, 8, 16;
    Mat9 H = with_eigenvalues(lambda, 1);
    project_psd(H, PsdProjection::CLAMP);
    Vec9 expected = lambda.cwiseMax(0.0);
    EXPECT_LE(relative_error(eigenvalues(H), expected), 1e-12) << eigenvalues(H).transpose();
    EXPECT_LE(relative_error(H, with_eigenvalues(expected, 1)), 1e-12);
}

TEST(ProjectPsd, AbsFlipsNegativeEigenvalues)
{
    Vec9 lambda;
    lambda << -3, -1, 0, 0.5, 1, 2, 4, 8, 16;
    Mat9 H = with_eigenvalues(lambda, 2);
    project_psd(H, PsdProjection::ABS);
    Vec9 expected;
    expected << 0, 0.5, 1, 1, 2, 3, 4, 8, 16;
    EXPECT_LE(relative_error(eigenvalues(H), expected), 1e-12) << eigenvalues(H).transpose();
}

TEST(ProjectPsd, NoneAndAlreadyPsdAreUnchanged)
{
    Vec9 lambda;
    lambda << -3, -1, 0, 0.5, 1, 2, 4, 8, 16;
    const Mat9 indefinite = with_eigenvalues(lambda, 3);
    Mat9 H = indefinite;
    project_psd(H, PsdProjection::NONE);
    EXPECT_EQ(H, indefinite);

    const Mat9 definite = with_eigenvalues(lambda.cwiseAbs() + Vec9::Constant(0.1), 3);
    for (PsdProjection how : {PsdProjection::CLAMP, PsdProjection::ABS}) {
        H = definite;
        project_psd(H, how);
        EXPECT_EQ(H, definite);
    }
}

}  // namespace
}  // namespace sinew::materials
