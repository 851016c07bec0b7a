#pragma once
/// @file
/// The closed-form eigensystem of ∂²ψ/∂F² for an isotropic energy density, and the PSD
/// projection built from it (Smith, de Goes, Kim 2019, "Analytic Eigensystems for Isotropic
/// Distortion Energies", ACM TOG 38(1): its twist, flip and scaling eigenmatrices).
///
/// Write ψ(F) = Ψ(σ) with the rotation-variant SVD F = U diag(σ) Vᵀ (polar_decomposition.hpp:
/// U, V ∈ SO(3), σ₂ carries the sign of det F), Ψ_a = ∂Ψ/∂σ_a, Ψ_ab = ∂²Ψ/∂σ_a∂σ_b. For each
/// k = 0, 1, 2 let (x, y) be the other two indices in increasing order, i.e. the pairs
/// (1, 2), (0, 2), (0, 1) of polar_rotation_derivative(). The nine eigenmatrices are
///     twist_k    T_k = (u_x v_yᵀ − u_y v_xᵀ) / √2,   eigenvalue (Ψ_x + Ψ_y) / (σ_x + σ_y)
///     flip_k     L_k = (u_x v_yᵀ + u_y v_xᵀ) / √2,   eigenvalue (Ψ_x − Ψ_y) / (σ_x − σ_y)
///     scaling_i  Σ_a e_i[a] u_a v_aᵀ,                 eigenvalue α_i
/// with (α_i, e_i) the eigenpairs of the 3×3 matrix ∂²Ψ/∂σ². (In the frame of the SVD the
/// second variation of ψ at F decouples: for δ = Uᵀ dF V, the diagonal of δ meets ∂²Ψ/∂σ², and
/// each pair (δ_xy, δ_yx) meets a 2×2 block [[a, b], [b, a]] whose eigenvectors (1, ∓1)/√2 are
/// the twist and the flip, with eigenvalues a ∓ b as above.)
///
/// The divided differences are 0/0 where σ_x = σ_y (and for the twist where σ_x + σ_y = 0),
/// yet ∂²ψ/∂F² is smooth there. The models in Sinew therefore give their twist and flip
/// eigenvalues with the factor σ_x ∓ σ_y divided out by hand (e.g. invariant_spectrum()), which
/// is exact at repeated singular values; singular_value_spectrum() is the guarded generic form
/// for a model known only through Ψ's derivatives.
///
/// A model opts in by giving its spectrum and forwarding its PSD projection (the extension
/// point of isotropic_material.hpp), e.g.
///     static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p);
///     static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
///     {
///         project_isotropic_hessian<MyModel>(F, p, H, how);
///     }

#include <sinew/common/types.hpp>
#include <sinew/materials/invariants.hpp>
#include <sinew/materials/polar_decomposition.hpp>
#include <sinew/materials/psd_projection.hpp>

namespace sinew::materials {

/// The pair (x, y) of twist_k and flip_k: SINGULAR_VALUE_PAIRS[k] = the two indices other
/// than k, in increasing order.
inline constexpr int SINGULAR_VALUE_PAIRS[3][2] = {{1, 2}, {0, 2}, {0, 1}};

/// The nine eigenvalues of ∂²ψ/∂F² of an isotropic ψ, grouped by eigenmatrix family (see the
/// file comment for the eigenmatrices they belong to).
struct SingularValueSpectrum {
    Mat3 scaling;  ///< ∂²Ψ/∂σ² (symmetric): its eigenvalues are those of the scaling modes
    Vec3 twist;    ///< twist_k eigenvalue, k = 0, 1, 2 for the pairs (1, 2), (0, 2), (0, 1)
    Vec3 flip;     ///< flip_k eigenvalue, same order
};

/// The spectrum of an energy density ψ(I_C, J), I_C = Σ σ_a², J = σ₀σ₁σ₂. With
/// Ψ_a = 2ψ_I σ_a + ψ_J J/σ_a the factors divide out exactly:
///     twist_k = 2ψ_I + σ_k ψ_J,   flip_k = 2ψ_I − σ_k ψ_J,
///     ∂²Ψ/∂σ_a∂σ_b = 4ψ_II σ_a σ_b + 2ψ_IJ (σ_a h_b + h_a σ_b) + ψ_JJ h_a h_b
///                    + 2ψ_I δ_ab + ψ_J (1 − δ_ab) σ_c,    h_a = ∂J/∂σ_a = J/σ_a,
/// (c the index other than a, b), finite at repeated and zero singular values.
/// @param sigma  signed singular values of F (rotation-variant SVD)
/// @param d      ∂ψ/∂(I_C, J) and its second derivatives at F
SingularValueSpectrum invariant_spectrum(const Vec3& sigma, const InvariantDerivatives& d);

/// Relative width |σ_x ∓ σ_y| / (|σ_x| + |σ_y|) below which singular_value_spectrum() replaces a
/// divided difference by its limit: the difference quotient loses ~ε/width to cancellation, the
/// limit is off by ~width²; widths near ε^(1/3) ≈ 6e-6 balance the two (each ≲ 1e-10 relative).
inline constexpr double DIVIDED_DIFFERENCE_WIDTH = 1e-5;

/// The spectrum of Ψ from its derivatives in σ, for models without hand-divided forms:
///     flip_k  = (Ψ_x − Ψ_y) / (σ_x − σ_y), limit ½(Ψ_xx + Ψ_yy) − Ψ_xy as σ_x → σ_y,
///     twist_k = (Ψ_x + Ψ_y) / (σ_x + σ_y), limit ½(Ψ_xx + Ψ_yy) + Ψ_xy as σ_x → −σ_y,
/// switching to the limit when the pair is within DIVIDED_DIFFERENCE_WIDTH. The limits are
/// exact to second order because Ψ is symmetric under swapping σ_x and σ_y and under
/// (σ_x, σ_y) → (−σ_x, −σ_y) (two sign flips are a rotation), which every isotropic ψ(F) that
/// is smooth there satisfies (corotated elasticity is not, at σ_x + σ_y = 0).
/// @param sigma          signed singular values of F (rotation-variant SVD)
/// @param dpsi_dsigma    ∇Ψ(σ)
/// @param d2psi_dsigma2  ∇²Ψ(σ), symmetric
SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const Vec3& dpsi_dsigma,
                                              const Mat3& d2psi_dsigma2);

/// The eigensystem of ∂²ψ/∂F² from the SVD of F and ψ's spectrum there: columns 0–2 are the
/// scaling modes (eigenvalues of spectrum.scaling), 3–5 twist_0..2, 6–8 flip_0..2, each vec(Q)
/// of unit Frobenius norm (vec convention of docs/conventions.md). Σ λ_i q_i q_iᵀ = ∂²ψ/∂F².
/// No heap allocation.
HessianEigensystem hessian_eigensystem(const RotationVariantSvd& svd,
                                       const SingularValueSpectrum& spectrum);

/// Projects ∂²ψ/∂F² in place with its analytic eigensystem: CLAMP gives Σ max(λ_i, 0) q_i q_iᵀ,
/// ABS gives Σ |λ_i| q_i q_iᵀ, NONE leaves H unchanged. Where every λ_i ≥ 0, H is left
/// bit-for-bit unchanged, as by the numeric project_psd(H, how); otherwise it is rebuilt from
/// the modes, exactly symmetric. No heap allocation.
/// @param svd       rotation-variant SVD of F
/// @param spectrum  ψ's spectrum at F, consistent with H
/// @param H         in: ∂²ψ/∂F² at F (vec convention; read only to be kept when PSD);
///                  out: projected
/// @param how       the projection
void project_psd(const RotationVariantSvd& svd, const SingularValueSpectrum& spectrum, Mat9& H,
                 PsdProjection how);

/// project_psd() of ∂²ψ/∂F² at F with Model::singular_value_spectrum(sigma, p) (see the file
/// comment): the PSD projection of an isotropic model that is smooth for every F.
/// @param F    deformation gradient
/// @param p    the model's parameter row
/// @param H    in: ∂²ψ/∂F² at F, unprojected; out: projected
/// @param how  the projection
template <class Model>
void project_isotropic_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
{
    if (how == PsdProjection::NONE) return;
    const RotationVariantSvd svd = rotation_variant_svd(F);
    project_psd(svd, Model::singular_value_spectrum(svd.sigma, p), H, how);
}

/// project_isotropic_hessian() for a model whose domain is J = det F > 0 and whose evaluate()
/// sets ∂²ψ/∂F² to zero elsewhere (the barrier Neo-Hookeans). J is computed as f₀ · (f₁ × f₂),
/// the expression of their evaluate(), so both agree on which F are outside.
template <class Model>
void project_barrier_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
{
    if (how == PsdProjection::NONE) return;
    if (!(F.col(0).dot(F.col(1).cross(F.col(2))) > 0.0)) return;  // H = 0: PSD already
    const RotationVariantSvd svd = rotation_variant_svd(F);
    if (!(svd.sigma.prod() > 0.0)) {
        // The SVD puts J's sign on σ₂ and may disagree with the cofactor when |J| is at
        // round-off level; the spectrum would then be zero while H is not.
        project_psd(H, how);
        return;
    }
    project_psd(svd, Model::singular_value_spectrum(svd.sigma, p), H, how);
}

}  // namespace sinew::materials
