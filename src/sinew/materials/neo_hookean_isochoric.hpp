#pragma once
/// @file
/// The Neo-Hookean form of many physics-based animation course notes, with an isochoric
/// (volume-free) shear term (the W = C₁(Ī₁ − 3) + D₁(J − 1)², Ī₁ = J^(−2/3) I₁ of continuum
/// mechanics texts):
///     ψ = C (J^(−2/3) I_C − 3) + D (J − 1)²,   I_C = tr(FᵀF), J = det F
///     ∂²ψ/∂F² by the chain rule over (I_C, J) (invariants.hpp) with
///         ψ_I = C J^(−2/3),  ψ_IJ = −(2/3) C J^(−5/3),
///         ψ_J = −(2/3) C J^(−5/3) I_C + 2D (J − 1),  ψ_JJ = (10/9) C J^(−8/3) I_C + 2D
/// ψ = +∞ for J ≤ 0 (J^(−2/3) is undefined there); P and ∂²ψ/∂F² are then set to zero.
/// ψ is a function of (I_C, J) like the other Neo-Hookeans, so its PSD projection comes from the
/// same analytic eigensystem (invariant_spectrum() of singular_value_eigensystem.hpp, with the
/// mixed ψ_IJ term in the scaling block): twist_k = 2ψ_I + σ_k ψ_J, flip_k = 2ψ_I − σ_k ψ_J.
///
/// Parameters (C, D). Small-strain limit: shear modulus G = 2C, bulk modulus K = 2D — the
/// shear term is volume-free, so the whole bulk stiffness comes from D (J − 1)².
/// parameters_from_lame(μ, λ) follows the course: C = μ/2, D = λ/2. That gives G = μ but
/// K = λ, not the λ + 2μ/3 of linear elasticity with (μ, λ): the material is softer in
/// compression than the Lamé parameters say (by 2μ/3), and small_strain_moduli() reports the
/// true K = 2D. Use D = (λ + 2μ/3)/2 for a row that matches linear elasticity exactly.

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <sinew/common/types.hpp>
#include <sinew/materials/invariants.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "neo_hookean_isochoric").
struct NeoHookeanIsochoric {
    static constexpr std::string_view name = "neo_hookean_isochoric";
    static constexpr std::string_view description =
        "isochoric Neo-Hookean (animation courses): ψ = C (J^(−2/3) tr FᵀF − 3) + D (J − 1)², "
        "+∞ for J ≤ 0";
    static constexpr std::array<std::string_view, 2> parameter_names{"C", "D"};
    static constexpr bool tolerates_inversion = false;
    static constexpr bool normalized_at_rest = true;

    /// (C, D) = (μ/2, λ/2), the course's mapping: small-strain G = μ but K = λ (see the file
    /// comment).
    static std::array<double, 2> parameters_from_lame(double mu, double lambda)
    {
        return {0.5 * mu, 0.5 * lambda};
    }
    /// G = 2C, K = 2D.
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        return {2.0 * p[0], 2.0 * p[1]};
    }
    /// C > 0 and D > 0.
    static std::string check_moduli(const double* p)
    {
        if (!(p[0] > 0.0))
            return fmt::format("C = {} must be > 0 (the shear modulus is 2C)", p[0]);
        if (!(p[1] > 0.0))
            return fmt::format("D = {} must be > 0 (the bulk modulus is 2D)", p[1]);
        return {};
    }

    /// ψ, P, ∂²ψ/∂F² at F for the row p = (C, D); each output only if non-null.
    /// For J ≤ 0: ψ = +∞, P = 0, ∂²ψ/∂F² = 0.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const double C = p[0];
        const double D = p[1];
        const Mat3 G = cofactor(F);
        const double J = F.col(0).dot(G.col(0));
        if (!(J > 0.0)) {
            if (psi != nullptr) *psi = std::numeric_limits<double>::infinity();
            if (P != nullptr) P->setZero();
            if (H != nullptr) H->setZero();
            return;
        }
        const double I_C = invariant_I_C(F);
        const double J_m23 = inverse_cbrt_squared(J);
        if (psi != nullptr) *psi = C * (J_m23 * I_C - 3.0) + D * (J - 1.0) * (J - 1.0);
        if (P == nullptr && H == nullptr) return;
        invariant_chain_rule(F, G, invariant_derivatives(I_C, J, J_m23, p), P, H);
    }

    /// J^(−2/3) for J > 0.
    static double inverse_cbrt_squared(double J)
    {
        const double cbrt_J = std::cbrt(J);
        return 1.0 / (cbrt_J * cbrt_J);
    }

    /// ψ_I, ψ_IJ, ψ_J, ψ_JJ at (I_C, J), J > 0 (J_m23 = J^(−2/3)), for the row p = (C, D).
    static InvariantDerivatives invariant_derivatives(double I_C, double J, double J_m23,
                                                      const double* p)
    {
        const double C = p[0];
        const double D = p[1];
        InvariantDerivatives d;
        d.psi_I = C * J_m23;
        d.psi_IJ = -(2.0 / 3.0) * C * J_m23 / J;
        d.psi_J = d.psi_IJ * I_C + 2.0 * D * (J - 1.0);
        d.psi_JJ = (10.0 / 9.0) * C * J_m23 * I_C / (J * J) + 2.0 * D;
        return d;
    }

    /// The eigenvalues of ∂²ψ/∂F² at signed singular values sigma, for the row p; all zero
    /// where σ₀σ₁σ₂ ≤ 0 (∂²ψ/∂F² is set to zero there).
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        const double J = sigma.prod();
        if (!(J > 0.0)) return {Mat3::Zero(), Vec3::Zero(), Vec3::Zero()};
        const InvariantDerivatives d =
            invariant_derivatives(sigma.squaredNorm(), J, inverse_cbrt_squared(J), p);
        return invariant_spectrum(sigma, d);
    }

    /// ∂²ψ/∂F² at F (as evaluate() gave it) projected in place with the analytic eigensystem.
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_barrier_hessian<NeoHookeanIsochoric>(F, p, H, how);
    }
};

}  // namespace sinew::materials
