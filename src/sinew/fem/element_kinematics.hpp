#pragma once
/// @file
/// Kinematics of linear (P1) tetrahedra: rest-shape inverses, volumes, the deformation gradient
/// F = Ds Dm⁻¹ and its derivative with respect to the element's 12 vertex coordinates.
/// See docs/conventions.md for the vec(F) order and the element DOF order.

#include <span>
#include <vector>

#include <sinew/common/types.hpp>

namespace sinew::fem {

/// Per-element rest-shape data.
struct RestShape {
    std::vector<Mat3> Dm_inv;  ///< #T inverses of Dm = [X1−X0, X2−X0, X3−X0]
    VecX volume;               ///< #T rest volumes W = det(Dm)/6 (positive)
};

/// Rest-shape inverses and volumes of every tet.
/// @param X  #V×3 rest positions
/// @param T  #T×4 tets, positively oriented (mesh::validate_mesh guarantees it)
/// Throws Error naming the tet when one is degenerate or inverted.
RestShape rest_shape(const Points& X, const Tets& T);

/// The same for the tets `elements` of T alone, in that order (a rank of a distributed run
/// keeps its own elements' only). Throws Error as rest_shape(X, T) for those tets.
RestShape rest_shape(const Points& X, const Tets& T, std::span<const int> elements);

/// Every tet's rest volume W = det(Dm)/6, without the inverses. Throws Error as rest_shape().
VecX rest_volumes(const Points& X, const Tets& T);

/// Deformation gradient of tet `tet` at deformed positions x (3#V interleaved).
inline Mat3 deformation_gradient(const VecX& x, const Eigen::Vector4i& tet, const Mat3& Dm_inv)
{
    const Vec3 x0 = x.segment<3>(3 * tet[0]);
    Mat3 Ds;
    Ds.col(0) = x.segment<3>(3 * tet[1]) - x0;
    Ds.col(1) = x.segment<3>(3 * tet[2]) - x0;
    Ds.col(2) = x.segment<3>(3 * tet[3]) - x0;
    return Ds * Dm_inv;
}

/// dF/dx: the 9×12 matrix B with vec(F) = B·x_e + const, x_e = (x0, x1, x2, x3).
/// B(i + 3j, 3a + i) = ∂N_a/∂X_j, the gradient of the linear shape function of vertex a.
Eigen::Matrix<double, 9, 12> dF_dx(const Mat3& Dm_inv);

/// Element gradient W·Bᵀ vec(P): the 12 entries of ∂(W ψ)/∂x_e.
/// Uses the structure of B (forces on vertices 1..3 are the columns of W·P·Dm⁻ᵀ, vertex 0
/// balances them), 27 multiplies instead of a dense 12×9 product.
inline Vec12 element_gradient(const Mat3& P, const Mat3& Dm_inv, double W)
{
    const Mat3 H = W * P * Dm_inv.transpose();
    Vec12 g;
    g.segment<3>(3) = H.col(0);
    g.segment<3>(6) = H.col(1);
    g.segment<3>(9) = H.col(2);
    g.segment<3>(0) = -(H.col(0) + H.col(1) + H.col(2));
    return g;
}

/// Element Hessian W·Bᵀ (∂²ψ/∂F²) B (12×12, symmetric when the 9×9 input is).
Mat12 element_hessian(const Mat9& d2psi_dF2, const Mat3& Dm_inv, double W);

}  // namespace sinew::fem
