#pragma once
/// @file
/// Corotated linear elasticity through the polar decomposition F = R S:
///     ψ = μ ‖F − R‖²_F + λ/2 (tr(RᵀF) − 3)² = μ Σ (σ_i − 1)² + λ/2 (Σ σ_i − 3)²
///     P = 2μ (F − R) + λ (tr S − 3) R
///     ∂²ψ/∂F² = 2μ I₉ + (λ (tr S − 3) − 2μ) ∂R/∂F + λ vec(R) vec(R)ᵀ
/// (the derivative of R drops out of P because (F − R) : dR = (S − I) : RᵀdR = 0, a symmetric
/// matrix against a skew one). σ_i are the signed singular values of the rotation-variant SVD,
/// so ψ is finite and smooth through inversion (Irving et al. 2004; Stomakhin et al. 2012,
/// "Energetically Consistent Invertible Elasticity"), except where σ₁ + σ₂ = 0 and R jumps.
/// ∂R/∂F from the twist eigensystem of Smith, de Goes, Kim 2019 (polar_decomposition.hpp).
/// The whole Hessian has the same eigenmatrices (singular_value_eigensystem.hpp), which gives
/// its PSD projection in closed form: with Ψ_a = 2μ(σ_a − 1) + λ(Σσ − 3),
///     twist_k = 2μ + 2(λ(Σσ − 3) − 2μ) / (σ_x + σ_y),   flip_k = 2μ,   ∂²Ψ/∂σ² = 2μ I + λ 11ᵀ,
/// with σ_x + σ_y floored at MIN_SINGULAR_VALUE_SUM as in ∂R/∂F (there is no finite limit: R
/// jumps where σ_x + σ_y = 0).
/// Parameters (mu, lambda) are the Lamé parameters.

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

#include <sinew/common/types.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/polar_decomposition.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "corotated").
struct Corotated {
    static constexpr std::string_view name = "corotated";
    static constexpr std::string_view description =
        "corotated linear: ψ = μ ‖F − R‖² + λ/2 (tr(RᵀF) − 3)², F = RS polar (rotation-variant "
        "SVD)";
    static constexpr std::array<std::string_view, 2> parameter_names{"mu", "lambda"};
    static constexpr bool tolerates_inversion = true;
    static constexpr bool normalized_at_rest = true;

    /// The row is (μ, λ) itself.
    static std::array<double, 2> parameters_from_lame(double mu, double lambda)
    {
        return {mu, lambda};
    }
    /// G = μ, K = λ + 2μ/3.
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        return {p[0], p[1] + 2.0 * p[0] / 3.0};
    }
    /// μ > 0 and λ + 2μ/3 > 0.
    static std::string check_moduli(const double* p) { return lame_problem(p[0], p[1]); }

    /// ψ, P, ∂²ψ/∂F² at F for the row p = (μ, λ); each output only if non-null.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const double mu = p[0];
        const double lambda = p[1];
        const RotationVariantSvd svd = rotation_variant_svd(F);
        const double tr_S_minus_3 = svd.sigma.sum() - 3.0;
        if (psi != nullptr) {
            *psi = mu * (svd.sigma - Vec3::Ones()).squaredNorm() +
                   0.5 * lambda * tr_S_minus_3 * tr_S_minus_3;
        }
        if (P == nullptr && H == nullptr) return;
        const Mat3 R = svd.U * svd.V.transpose();
        if (P != nullptr) *P = 2.0 * mu * (F - R) + lambda * tr_S_minus_3 * R;
        if (H != nullptr) {
            const Eigen::Map<const Vec9> r(R.data());
            *H = (lambda * tr_S_minus_3 - 2.0 * mu) * polar_rotation_derivative(svd);
            H->diagonal().array() += 2.0 * mu;
            H->noalias() += lambda * r * r.transpose();
        }
    }

    /// The eigenvalues of ∂²ψ/∂F² at signed singular values sigma, for the row p = (μ, λ).
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        const double mu = p[0];
        const double lambda = p[1];
        const double tr_S_minus_3 = sigma.sum() - 3.0;
        SingularValueSpectrum spectrum;
        spectrum.scaling = Mat3::Constant(lambda);
        spectrum.scaling.diagonal().array() += 2.0 * mu;
        spectrum.flip.setConstant(2.0 * mu);
        // The twists are ∂R/∂F's 2/(σ_x + σ_y) scaled by λ(tr S − 3) − 2μ, plus the 2μ I₉;
        // σ_x + σ_y is summed as in polar_rotation_derivative(), where it may cancel.
        for (int k = 0; k < 3; ++k) {
            const double x = sigma[SINGULAR_VALUE_PAIRS[k][0]];
            const double y = sigma[SINGULAR_VALUE_PAIRS[k][1]];
            const double sigma_sum = std::max(x + y, MIN_SINGULAR_VALUE_SUM);
            spectrum.twist[k] = 2.0 * mu + 2.0 * (lambda * tr_S_minus_3 - 2.0 * mu) / sigma_sum;
        }
        return spectrum;
    }

    /// ∂²ψ/∂F² at F (as evaluate() gave it) projected in place with the analytic eigensystem.
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_isotropic_hessian<Corotated>(F, p, H, how);
    }
};

}  // namespace sinew::materials
