#include <sinew/fem/element_kinematics.hpp>

#include <cmath>

#include <Eigen/LU>

#include <sinew/common/error.hpp>

namespace sinew::fem {

RestShape rest_shape(const Points& X, const Tets& T)
{
    RestShape rest;
    rest.Dm_inv.resize(T.rows());
    rest.volume.resize(T.rows());
    for (Eigen::Index e = 0; e < T.rows(); ++e) {
        Mat3 Dm;
        for (int j = 0; j < 3; ++j) Dm.col(j) = (X.row(T(e, j + 1)) - X.row(T(e, 0))).transpose();
        const double det = Dm.determinant();
        if (!(det > 0) || !std::isfinite(det))
            fail("tet {} (vertices {} {} {} {}) has non-positive rest volume {}", e, T(e, 0),
                 T(e, 1), T(e, 2), T(e, 3), det / 6);
        rest.Dm_inv[e] = Dm.inverse();
        rest.volume[e] = det / 6;
    }
    return rest;
}

Eigen::Matrix<double, 9, 12> dF_dx(const Mat3& Dm_inv)
{
    // Row a of G is ∇N_a: rows 1..3 are the rows of Dm⁻¹, row 0 is minus their sum.
    Eigen::Matrix<double, 4, 3> G;
    G.bottomRows<3>() = Dm_inv;
    G.row(0) = -Dm_inv.colwise().sum();
    Eigen::Matrix<double, 9, 12> B = Eigen::Matrix<double, 9, 12>::Zero();
    for (int a = 0; a < 4; ++a)
        for (int j = 0; j < 3; ++j)
            for (int i = 0; i < 3; ++i) B(i + 3 * j, 3 * a + i) = G(a, j);
    return B;
}

Mat12 element_hessian(const Mat9& d2psi_dF2, const Mat3& Dm_inv, double W)
{
    const Eigen::Matrix<double, 9, 12> B = dF_dx(Dm_inv);
    const Eigen::Matrix<double, 9, 12> HB = d2psi_dF2 * B;
    Mat12 K = W * (B.transpose() * HB);
    return K;
}

}  // namespace sinew::fem
