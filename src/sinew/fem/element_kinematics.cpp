#include <sinew/fem/element_kinematics.hpp>

#include <cmath>

#include <Eigen/LU>

#include <sinew/common/error.hpp>

namespace sinew::fem {

namespace {

/// Dm = [X1−X0, X2−X0, X3−X0] of tet e, checked to have a positive, finite determinant.
Mat3 checked_rest_edges(const Points& X, const Tets& T, Eigen::Index e, double& det)
{
    Mat3 Dm;
    for (int j = 0; j < 3; ++j) Dm.col(j) = (X.row(T(e, j + 1)) - X.row(T(e, 0))).transpose();
    det = Dm.determinant();
    if (!(det > 0) || !std::isfinite(det))
        fail("tet {} (vertices {} {} {} {}) has non-positive rest volume {}", e, T(e, 0), T(e, 1), T(e, 2), T(e, 3),
             det / 6);
    return Dm;
}

}  // namespace

RestShape rest_shape(const Points& X, const Tets& T, std::span<const int> elements)
{
    RestShape rest;
    rest.Dm_inv.resize(elements.size());
    rest.volume.resize(static_cast<Eigen::Index>(elements.size()));
    for (std::size_t k = 0; k < elements.size(); ++k) {
        double det = 0;
        rest.Dm_inv[k] = checked_rest_edges(X, T, elements[k], det).inverse();
        rest.volume[static_cast<Eigen::Index>(k)] = det / 6;
    }
    return rest;
}

RestShape rest_shape(const Points& X, const Tets& T)
{
    std::vector<int> every(static_cast<std::size_t>(T.rows()));
    for (std::size_t e = 0; e < every.size(); ++e) every[e] = static_cast<int>(e);
    return rest_shape(X, T, every);
}

VecX rest_volumes(const Points& X, const Tets& T)
{
    VecX volume(T.rows());
    for (Eigen::Index e = 0; e < T.rows(); ++e) {
        double det = 0;
        checked_rest_edges(X, T, e, det);
        volume[e] = det / 6;
    }
    return volume;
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
    // K = W Bᵀ H B without forming B: with G the shape-function gradients (row a = ∇N_a;
    // rows 1..3 are the rows of Dm⁻¹), block (a, b) of K is
    //     K_ab = W Σ_{j,l} G_aj G_bl H_jl,   H_jl = H.block(3j, 3l) (rows: i of F_ij, cols: k of F_kl).
    // Compute it for a, b ∈ {1, 2, 3} in two passes of 3×3 blocks (M_al = Σ_j G_aj H_jl, then
    // K_ab = Σ_l G_bl M_al) and get vertex 0's blocks from G_0 = −(G_1 + G_2 + G_3): about a
    // fifth of the flops of the dense 12×9×12 product.
    const Mat3& D = Dm_inv;
    Mat3 M[3][3];
    for (int a = 0; a < 3; ++a)
        for (int l = 0; l < 3; ++l)
            M[a][l] = D(a, 0) * d2psi_dF2.block<3, 3>(0, 3 * l) + D(a, 1) * d2psi_dF2.block<3, 3>(3, 3 * l) +
                      D(a, 2) * d2psi_dF2.block<3, 3>(6, 3 * l);
    Mat12 K;
    for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) {
            const Mat3 block = W * (D(b, 0) * M[a][0] + D(b, 1) * M[a][1] + D(b, 2) * M[a][2]);
            K.block<3, 3>(3 * (a + 1), 3 * (b + 1)) = block;
            if (b != a) K.block<3, 3>(3 * (b + 1), 3 * (a + 1)) = block.transpose();
        }
    for (int b = 1; b < 4; ++b) {
        const Mat3 block = -(K.block<3, 3>(3, 3 * b) + K.block<3, 3>(6, 3 * b) + K.block<3, 3>(9, 3 * b));
        K.block<3, 3>(0, 3 * b) = block;
        K.block<3, 3>(3 * b, 0) = block.transpose();
    }
    K.block<3, 3>(0, 0) = -(K.block<3, 3>(0, 3) + K.block<3, 3>(0, 6) + K.block<3, 3>(0, 9));
    return K;
}

}  // namespace sinew::fem
