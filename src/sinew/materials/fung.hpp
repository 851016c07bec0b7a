#pragma once
/// @file
/// Isotropic Fung-type exponential (Demiray 1972, "A note on the elasticity of soft biological
/// tissues", J. Biomech. 5; the isotropic form of Fung's exponential strain energy), made
/// compressible with the volumetric terms of neo_hookean.hpp:
///     ψ = μ/(2b) (exp(b (I_C − 3)) − 1) − μ ln J + λ/2 (ln J)²,   +∞ for J ≤ 0
/// b ≥ 0 is the dimensionless stiffening rate: the tangent shear stiffness grows like
/// exp(b (I_C − 3)); b = 0 is the Neo-Hookean limit (the first term becomes μ/2 (I_C − 3)).
///     ψ_I = μ/2 e,  ψ_II = μb/2 e,  e = exp(b (I_C − 3)),
///     ψ_J = (λ ln J − μ)/J,  ψ_JJ = (λ + μ − λ ln J)/J²
/// through the (I_C, J) chain rule of invariants.hpp. At small strain I_C − 3 ≈ 2 tr ε, so the
/// exponential adds μb (tr ε)²: G = μ, K = λ + 2μb + 2μ/3.
/// Where b (I_C − 3) > MAX_EXPONENT the energy would overflow: ψ = +∞ there (a line search
/// backs off) and P, ∂²ψ/∂F² are set to zero, as for J ≤ 0 (finite, never NaN).
/// PSD projection from the analytic eigensystem of ψ(I_C, J) (singular_value_eigensystem.hpp).
/// Parameters (mu, b, lambda): μ and λ in Pa, b dimensionless.

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <sinew/common/types.hpp>
#include <sinew/materials/invariants.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "fung").
struct Fung {
    static constexpr std::string_view name = "fung";
    static constexpr std::string_view description =
        "Fung-type exponential (Demiray): ψ = μ/(2b) (exp(b (tr FᵀF − 3)) − 1) − μ ln J "
        "+ λ/2 (ln J)², +∞ for J ≤ 0";
    static constexpr std::array<std::string_view, 3> parameter_names{"mu", "b", "lambda"};
    static constexpr bool tolerates_inversion = false;
    static constexpr bool normalized_at_rest = true;
    /// Largest b (I_C − 3) evaluated; beyond it ψ = +∞ (exp(700) ≈ 1e304).
    static constexpr double MAX_EXPONENT = 700.0;
    /// The stiffening rate parameters_from_lame() chooses (the Lamé pair cannot fix it).
    static constexpr double DEFAULT_B = 1.0;

    /// (μ, DEFAULT_B, λ − 2μ DEFAULT_B): small-strain G = μ, K = λ + 2μ/3.
    static std::array<double, 3> parameters_from_lame(double mu, double lambda)
    {
        return {mu, DEFAULT_B, lambda - 2.0 * mu * DEFAULT_B};
    }
    /// G = μ, K = λ + 2μb + 2μ/3.
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        return {p[0], p[2] + 2.0 * p[0] * p[1] + 2.0 * p[0] / 3.0};
    }
    /// μ > 0, b ≥ 0, K > 0.
    static std::string check_moduli(const double* p)
    {
        if (!(p[0] > 0.0)) return fmt::format("mu = {} must be > 0 (it is the shear modulus)", p[0]);
        if (!(p[1] >= 0.0)) return fmt::format("b = {} must be ≥ 0 (0 is Neo-Hookean)", p[1]);
        const double bulk = small_strain_moduli(p).bulk;
        if (!(bulk > 0.0))
            return fmt::format("lambda = {} must be > −2 mu b − 2 mu/3 = {} (the bulk modulus "
                               "λ + 2μb + 2μ/3 must be > 0)",
                               p[2], p[2] - bulk);
        return {};
    }

    /// ψ, P, ∂²ψ/∂F² at F for the row p = (μ, b, λ); each output only if non-null.
    /// For J ≤ 0 or b (I_C − 3) > MAX_EXPONENT: ψ = +∞, P = 0, ∂²ψ/∂F² = 0.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const double mu = p[0];
        const double b = p[1];
        const double lambda = p[2];
        const Mat3 G = cofactor(F);
        const double J = F.col(0).dot(G.col(0));
        const double x = invariant_I_C(F) - 3.0;
        if (!(J > 0.0) || !(b * x <= MAX_EXPONENT)) {
            if (psi != nullptr) *psi = std::numeric_limits<double>::infinity();
            if (P != nullptr) P->setZero();
            if (H != nullptr) H->setZero();
            return;
        }
        const double log_J = std::log(J);
        if (psi != nullptr) {
            // expm1(bx)/b keeps full precision for small bx and tends to x as b → 0.
            const double shape = b > 0.0 ? std::expm1(b * x) / b : x;
            *psi = 0.5 * mu * shape - mu * log_J + 0.5 * lambda * log_J * log_J;
        }
        if (P == nullptr && H == nullptr) return;
        invariant_chain_rule(F, G, invariant_derivatives(x, J, log_J, p), P, H);
    }

    /// ψ_I, ψ_II, ψ_J, ψ_JJ at x = I_C − 3 and J > 0 (log_J = ln J) for the row p.
    static InvariantDerivatives invariant_derivatives(double x, double J, double log_J,
                                                      const double* p)
    {
        const double mu = p[0];
        const double b = p[1];
        const double lambda = p[2];
        const double e = std::exp(b * x);
        InvariantDerivatives d;
        d.psi_I = 0.5 * mu * e;
        d.psi_II = 0.5 * mu * b * e;
        d.psi_J = (lambda * log_J - mu) / J;
        d.psi_JJ = (lambda + mu - lambda * log_J) / (J * J);
        return d;
    }

    /// The eigenvalues of ∂²ψ/∂F² at signed singular values sigma, for the row p; all zero
    /// where ∂²ψ/∂F² is set to zero (σ₀σ₁σ₂ ≤ 0 or the exponent beyond MAX_EXPONENT).
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        const double J = sigma.prod();
        const double x = sigma.squaredNorm() - 3.0;
        if (!(J > 0.0) || !(p[1] * x <= MAX_EXPONENT))
            return {Mat3::Zero(), Vec3::Zero(), Vec3::Zero()};
        return invariant_spectrum(sigma, invariant_derivatives(x, J, std::log(J), p));
    }

    /// ∂²ψ/∂F² at F (as evaluate() gave it) projected in place with the analytic eigensystem.
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_barrier_hessian<Fung>(F, p, H, how);
    }
};

}  // namespace sinew::materials
