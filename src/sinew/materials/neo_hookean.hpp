#pragma once
/// @file
/// Compressible Neo-Hookean (e.g. Bonet & Wood, "Nonlinear Continuum Mechanics for Finite
/// Element Analysis", Sec. 6.4.3):
///     ψ = μ/2 (I_C − 3) − μ ln J + λ/2 (ln J)²,   I_C = tr(FᵀF), J = det F
///     P = μ F + (λ ln J − μ) F⁻ᵀ
///     ∂²ψ/∂F² by the chain rule over (I_C, J) (invariants.hpp) with
///         ψ_I = μ/2,  ψ_J = (λ ln J − μ)/J,  ψ_JJ = (λ + μ − λ ln J)/J²
/// ψ = +∞ for J ≤ 0, so a line search rejects any step that inverts an element; there P and
/// ∂²ψ/∂F² are outside the model's domain and are set to zero (finite, never NaN).
/// PSD projection from the analytic eigensystem of ψ(I_C, J) (singular_value_eigensystem.hpp):
///     twist_k = μ + σ_k ψ_J,  flip_k = μ − σ_k ψ_J,  scaling from ∂²Ψ/∂σ².
/// Parameters (mu, lambda) are the Lamé parameters.

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include <sinew/common/types.hpp>
#include <sinew/materials/invariants.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "neo_hookean").
struct NeoHookean {
    static constexpr std::string_view name = "neo_hookean";
    static constexpr std::string_view description =
        "compressible Neo-Hookean: ψ = μ/2 (tr FᵀF − 3) − μ ln J + λ/2 (ln J)², +∞ for J ≤ 0";
    static constexpr std::array<std::string_view, 2> parameter_names{"mu", "lambda"};
    static constexpr bool tolerates_inversion = false;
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
    /// For J ≤ 0: ψ = +∞, P = 0, ∂²ψ/∂F² = 0.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const double mu = p[0];
        const double lambda = p[1];
        const Mat3 G = cofactor(F);
        const double J = F.col(0).dot(G.col(0));
        if (!(J > 0.0)) {
            if (psi != nullptr) *psi = std::numeric_limits<double>::infinity();
            if (P != nullptr) P->setZero();
            if (H != nullptr) H->setZero();
            return;
        }
        const double log_J = std::log(J);
        if (psi != nullptr) {
            *psi = 0.5 * mu * (invariant_I_C(F) - 3.0) - mu * log_J +
                   0.5 * lambda * log_J * log_J;
        }
        if (P == nullptr && H == nullptr) return;
        invariant_chain_rule(F, G, invariant_derivatives(J, log_J, p), P, H);
    }

    /// ψ_I, ψ_J, ψ_JJ at J > 0 (log_J = ln J) for the row p = (μ, λ).
    static InvariantDerivatives invariant_derivatives(double J, double log_J, const double* p)
    {
        const double mu = p[0];
        const double lambda = p[1];
        InvariantDerivatives d;
        d.psi_I = 0.5 * mu;
        d.psi_J = (lambda * log_J - mu) / J;
        d.psi_JJ = (lambda + mu - lambda * log_J) / (J * J);
        return d;
    }

    /// The eigenvalues of ∂²ψ/∂F² at signed singular values sigma, for the row p; all zero
    /// where σ₀σ₁σ₂ ≤ 0 (∂²ψ/∂F² is set to zero there).
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        const double J = sigma.prod();
        if (!(J > 0.0)) return {Mat3::Zero(), Vec3::Zero(), Vec3::Zero()};
        return invariant_spectrum(sigma, invariant_derivatives(J, std::log(J), p));
    }

    /// ∂²ψ/∂F² at F (as evaluate() gave it) projected in place with the analytic eigensystem.
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_barrier_hessian<NeoHookean>(F, p, H, how);
    }
};

}  // namespace sinew::materials
