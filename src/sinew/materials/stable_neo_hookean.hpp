#pragma once
/// @file
/// Stable Neo-Hookean (Smith, de Goes, Kim 2018, "Stable Neo-Hookean Flesh Simulation",
/// ACM TOG 37(2), the energy with the log term and rest-stability offset α of their Sec. 3):
///     ψ = μ'/2 (I_C − 3) + λ'/2 (J − α)² − μ'/2 ln(I_C + 1) + c,   α = 1 + 3μ'/(4λ')
/// with I_C = tr(FᵀF), J = det F, and the constant c = μ'/2 ln 4 − λ'/2 (1 − α)² that makes
/// ψ(I) = 0. α makes the rest shape stress-free: P(I) = (μ' − μ'/4 + λ'(1 − α)) I = 0.
///     P = μ' (1 − 1/(I_C + 1)) F + λ' (J − α) cof(F)
///     ∂²ψ/∂F² by the chain rule over (I_C, J) (invariants.hpp) with
///         ψ_I = μ'/2 (1 − 1/(I_C + 1)),  ψ_II = μ' / (2 (I_C + 1)²),
///         ψ_J = λ' (J − α),  ψ_JJ = λ'
/// Finite and smooth for every F, inverted ones included. PSD projection from the analytic
/// eigensystem of ψ(I_C, J) (invariant_spectrum() of singular_value_eigensystem.hpp):
///     twist_k = 2ψ_I + λ'(J − α) σ_k,  flip_k = 2ψ_I − λ'(J − α) σ_k,  scaling from ∂²Ψ/∂σ².
///
/// Parameters (mu_prime, lambda_prime) = (μ', λ'), not the Lamé parameters. At F = I,
///     ∂²ψ/∂F² = (3μ'/4)(δ_ik δ_jl + δ_il δ_jk) + (λ' − 5μ'/8) δ_ij δ_kl,
/// so the small-strain shear modulus is G = 3μ'/4 and the bulk modulus K = λ' − μ'/8;
/// parameters_from_lame(μ, λ) inverts this: μ' = 4μ/3, λ' = λ + 5μ/6 (the paper's mapping),
/// which matches linear elasticity with (μ, λ) exactly.

#include <array>
#include <cmath>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <sinew/common/types.hpp>
#include <sinew/materials/invariants.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "stable_neo_hookean").
struct StableNeoHookean {
    static constexpr std::string_view name = "stable_neo_hookean";
    static constexpr std::string_view description =
        "stable Neo-Hookean (Smith et al. 2018): ψ = μ'/2 (tr FᵀF − 3) + λ'/2 (J − α)² "
        "− μ'/2 ln(tr FᵀF + 1) + c, α = 1 + 3μ'/(4λ'), ψ(I) = 0";
    static constexpr std::array<std::string_view, 2> parameter_names{"mu_prime",
                                                                     "lambda_prime"};
    static constexpr bool tolerates_inversion = true;
    static constexpr bool normalized_at_rest = true;

    /// (μ', λ') = (4μ/3, λ + 5μ/6): small-strain G = μ, K = λ + 2μ/3.
    static std::array<double, 2> parameters_from_lame(double mu, double lambda)
    {
        return {4.0 * mu / 3.0, lambda + 5.0 * mu / 6.0};
    }
    /// G = 3μ'/4, K = λ' − μ'/8.
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        return {0.75 * p[0], p[1] - p[0] / 8.0};
    }
    /// μ' > 0 and λ' > μ'/8 (positive small-strain moduli; λ' > 0 also keeps α finite).
    static std::string check_moduli(const double* p)
    {
        if (!(p[0] > 0.0))
            return fmt::format("mu_prime = {} must be > 0 (the shear modulus is 3 mu_prime / 4)",
                               p[0]);
        if (!(p[1] > p[0] / 8.0))
            return fmt::format("lambda_prime = {} must be > mu_prime / 8 = {} (the bulk modulus "
                               "lambda_prime - mu_prime / 8 must be > 0)",
                               p[1], p[0] / 8.0);
        return {};
    }

    /// ψ, P, ∂²ψ/∂F² at F for the row p = (μ', λ'); each output only if non-null.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const double mu = p[0];      // μ'
        const double lambda = p[1];  // λ'
        const double alpha = 1.0 + 0.75 * mu / lambda;
        const double I_C = invariant_I_C(F);
        const Mat3 G = cofactor(F);
        const double J = F.col(0).dot(G.col(0));
        if (psi != nullptr) {
            // c = μ'/2 ln 4 − λ'/2 (1 − α)², with λ'/2 (1 − α)² = 9μ'²/(32λ').
            const double c = 0.5 * mu * std::log(4.0) - 9.0 * mu * mu / (32.0 * lambda);
            *psi = 0.5 * mu * (I_C - 3.0) + 0.5 * lambda * (J - alpha) * (J - alpha) -
                   0.5 * mu * std::log(I_C + 1.0) + c;
        }
        if (P == nullptr && H == nullptr) return;
        invariant_chain_rule(F, G, invariant_derivatives(I_C, J, p), P, H);
    }

    /// ψ_I, ψ_II, ψ_J, ψ_JJ at (I_C, J) for the row p = (μ', λ').
    static InvariantDerivatives invariant_derivatives(double I_C, double J, const double* p)
    {
        const double mu = p[0];      // μ'
        const double lambda = p[1];  // λ'
        const double alpha = 1.0 + 0.75 * mu / lambda;
        InvariantDerivatives d;
        d.psi_I = 0.5 * mu * (1.0 - 1.0 / (I_C + 1.0));
        d.psi_II = 0.5 * mu / ((I_C + 1.0) * (I_C + 1.0));
        d.psi_J = lambda * (J - alpha);
        d.psi_JJ = lambda;
        return d;
    }

    /// The eigenvalues of ∂²ψ/∂F² at signed singular values sigma, for the row p.
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        const InvariantDerivatives d = invariant_derivatives(sigma.squaredNorm(), sigma.prod(), p);
        return invariant_spectrum(sigma, d);
    }

    /// ∂²ψ/∂F² at F (as evaluate() gave it) projected in place with the analytic eigensystem.
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_isotropic_hessian<StableNeoHookean>(F, p, H, how);
    }
};

}  // namespace sinew::materials
