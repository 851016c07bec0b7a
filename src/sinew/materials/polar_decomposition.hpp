#pragma once
/// @file
/// Polar decomposition F = R S through the rotation-variant SVD, and the derivative ∂R/∂F,
/// for models that measure strain in the rotated frame (corotated elasticity).
///
/// The rotation-variant SVD (Irving, Teran, Fedkiw 2004, "Invertible Finite Elements for Robust
/// Simulation of Large Deformation") keeps U and V proper rotations and puts the sign of det F
/// on the smallest singular value, so R = U Vᵀ is a rotation even for inverted F (det F < 0)
/// and S = V Σ Vᵀ is symmetric but then indefinite.

#include <sinew/common/types.hpp>

namespace sinew::materials {

/// F = U diag(sigma) Vᵀ with U, V ∈ SO(3) and sigma₀ ≥ sigma₁ ≥ |sigma₂|,
/// sign(sigma₂) = sign(det F).
struct RotationVariantSvd {
    Mat3 U;      ///< left singular vectors (columns), det U = +1
    Vec3 sigma;  ///< signed singular values, decreasing in magnitude
    Mat3 V;      ///< right singular vectors (columns), det V = +1
};

/// The rotation-variant SVD of F (Eigen's two-sided Jacobi SVD, then the last columns of U and
/// V flipped where their determinant is negative). No heap allocation.
RotationVariantSvd rotation_variant_svd(const Mat3& F);

/// Smallest σ_i + σ_j used in ∂R/∂F: R is not differentiable where σ₁ + σ₂ = 0 (the
/// polar rotation jumps there), and the derivative is capped instead of dividing by zero.
inline constexpr double MIN_SINGULAR_VALUE_SUM = 1e-12;

/// ∂vec(R)/∂vec(F) (9×9, vec convention) for the polar rotation R = U Vᵀ, from its eigensystem
/// (Smith, de Goes, Kim 2019, "Analytic Eigensystems for Isotropic Distortion Energies",
/// ACM TOG 38(1), the rotation gradient): three "twist" eigenmatrices
///     T_xy = (u_x v_yᵀ − u_y v_xᵀ) / √2  with eigenvalue 2 / (σ_x + σ_y),
/// for the pairs (x, y) = (1, 2), (0, 2), (0, 1), and six zero eigenvalues, so
///     ∂R/∂F = Σ 2 / (σ_x + σ_y) vec(T_xy) vec(T_xy)ᵀ.
/// σ_x + σ_y is floored at MIN_SINGULAR_VALUE_SUM. Symmetric; no heap allocation.
Mat9 polar_rotation_derivative(const RotationVariantSvd& svd);

}  // namespace sinew::materials
