#pragma once
/// @file
/// Projection of a 9×9 Hessian ∂²ψ/∂F² onto the positive semi-definite cone, so that Newton's
/// method gets a descent direction (Teran et al. 2005 "Robust quasistatic finite elements and
/// flesh simulation" for the idea; here a numeric eigen-clamp of the whole 9×9 matrix).
///
/// This is the general fallback. A model with a closed-form eigensystem (Smith, de Goes, Kim
/// 2019; singular_value_eigensystem.hpp) replaces it by defining its own `project_hessian`,
/// which IsotropicMaterial::project_hessian() then calls instead (isotropic_material.hpp).

#include <sinew/common/types.hpp>

namespace sinew::materials {

/// How ∂²ψ/∂F² is made positive semi-definite for Newton's method.
enum class PsdProjection {
    NONE,   ///< exact Hessian (may be indefinite)
    CLAMP,  ///< negative eigenvalues set to zero
    ABS,    ///< negative eigenvalues replaced by their absolute value
};

/// An eigen-decomposition H = Q diag(λ) Qᵀ of a symmetric 9×9 matrix such as ∂²ψ/∂F².
struct HessianEigensystem {
    Vec9 eigenvalues;   ///< λ, in the order of the columns of `eigenvectors` (not sorted)
    Mat9 eigenvectors;  ///< Q, orthonormal columns: column i is vec(Q_i) of the i-th eigenmatrix
};

/// Projects a symmetric 9×9 matrix in place: with H = Q diag(λ) Qᵀ (Eigen's
/// SelfAdjointEigenSolver, which reads the lower triangle), CLAMP gives Q diag(max(λ, 0)) Qᵀ,
/// ABS gives Q diag(|λ|) Qᵀ, NONE leaves H unchanged. A matrix that is already PSD (every
/// λ ≥ 0) is left bit-for-bit unchanged. No heap allocation.
/// @param H    in: symmetric 9×9 matrix (e.g. ∂²ψ/∂F² in the vec(F) convention); out: projected
/// @param how  the projection
void project_psd(Mat9& H, PsdProjection how);

}  // namespace sinew::materials
