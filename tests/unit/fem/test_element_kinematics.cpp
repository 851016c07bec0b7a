#include <sinew/fem/element_kinematics.hpp>

#include <gtest/gtest.h>

#include "support/finite_difference.hpp"
#include "unit/fem/fem_fixtures.hpp"

namespace sinew::fem {
namespace {

TEST(ElementKinematics, RestShapeVolumesSumToTheBlock)
{
    const auto mesh = testing::jittered_block(3, 2, 2, 0.0, 1);
    const RestShape rest = rest_shape(mesh.X, mesh.T);
    EXPECT_NEAR(rest.volume.sum(), 0.3 * 0.2 * 0.2, 1e-14);
    EXPECT_GT(rest.volume.minCoeff(), 0);
}

TEST(ElementKinematics, DeformationGradientOfAnAffineMapIsItsMatrix)
{
    const auto mesh = testing::jittered_block(2, 2, 2, 0.2, 2);
    const RestShape rest = rest_shape(mesh.X, mesh.T);
    Mat3 A;
    A << 1.1, 0.2, -0.1, 0.05, 0.9, 0.3, -0.2, 0.1, 1.3;
    const Vec3 b(0.3, -1, 2);
    Points x = (mesh.X * A.transpose()).rowwise() + b.transpose();
    for (Eigen::Index e = 0; e < mesh.T.rows(); ++e) {
        const Mat3 F = deformation_gradient(flatten(x), mesh.T.row(e).transpose(), rest.Dm_inv[e]);
        EXPECT_LT((F - A).norm(), 1e-12) << "tet " << e;
    }
}

TEST(ElementKinematics, DFdxMatchesFiniteDifferencesAndGradientMatchesBtP)
{
    const auto mesh = testing::jittered_block(1, 1, 1, 0.2, 3);
    const RestShape rest = rest_shape(mesh.X, mesh.T);
    const Eigen::Vector4i tet = mesh.T.row(0).transpose();
    const Mat3& Dm_inv = rest.Dm_inv[0];
    VecX x_e(12);
    for (int a = 0; a < 4; ++a) x_e.segment<3>(3 * a) = mesh.X.row(tet[a]).transpose() + Vec3(0.01 * a, -0.02, 0.03);
    auto F_of = [&](const VecX& xe) {
        VecX x = VecX::Zero(3 * mesh.X.rows());
        for (int a = 0; a < 4; ++a) x.segment<3>(3 * tet[a]) = xe.segment<3>(3 * a);
        return VecX(vec(deformation_gradient(x, tet, Dm_inv)));
    };
    const MatX B_fd = testing::fd_jacobian(F_of, x_e);
    const Eigen::Matrix<double, 9, 12> B = dF_dx(Dm_inv);
    EXPECT_LT(testing::relative_error(B, B_fd), 1e-8) << testing::describe(B - B_fd);

    Mat3 P;
    P << 1, 2, 3, -4, 5, 0.5, 0.25, -1, 2;
    const Vec12 g = element_gradient(P, Dm_inv, 0.7);
    const Vec12 g_dense = 0.7 * B.transpose() * vec(P);
    EXPECT_LT(testing::relative_error(g, g_dense), 1e-14);

    Mat9 H = Mat9::Random();
    H = (H + H.transpose()).eval();
    const Mat12 K = element_hessian(H, Dm_inv, 0.7);
    EXPECT_LT(testing::relative_error(K, 0.7 * B.transpose() * H * B), 1e-14);
}

TEST(ElementKinematics, DegenerateTetIsRejectedWithItsIndex)
{
    Points X(4, 3);
    X << 0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0;  // flat
    Tets T(1, 4);
    T << 0, 1, 2, 3;
    try {
        rest_shape(X, T);
        FAIL();
    } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find("tet 0"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sinew::fem
