#pragma once
/// @file
/// Compressible Mooney–Rivlin in the unsplit invariants (e.g. Bonet & Wood, "Nonlinear Continuum
/// Mechanics for Finite Element Analysis", Sec. 6.4, written with the offset that makes the rest
/// shape stress-free):
///     ψ = c10 (I_C − 3) + c01 (II_C − 3) − 2 (c10 + 2 c01) ln J + κ/2 (ln J)²,  +∞ for J ≤ 0
/// with I_C = tr C, II_C = ½ ((tr C)² − tr C²) = ‖cof F‖²_F, C = FᵀF, J = det F.
///     ∂II_C/∂F = 2 (I_C F − F C),   ∂²II_C/∂F² = 2 (∂²J/∂F²(F))² + 2 ∂²J/∂F²(cof F)
/// (cof F is quadratic in F with Jacobian ∂²J/∂F²(F), which is linear in F and symmetric; the
/// second term is Σ_k cof_k ∂²cof_k/∂F², a bilinear form that ∂²J/∂F² evaluated at cof F
/// writes out). The ln J terms go through the (I_C, J) chain rule of invariants.hpp with
///     ψ_I = c10,  ψ_J = (κ ln J − 2c)/J,  ψ_JJ = (κ + 2c − κ ln J)/J²,  c = c10 + 2 c01.
/// P(I) = 2c10 + 4c01 − 2c = 0. For principal strains e_a at small strain
/// ψ ≈ 2(c10 + c01) Σ e_a² + (2c01 + κ/2)(Σ e_a)², so G = 2(c10 + c01) and
/// K = κ + 4c01 + 2G/3. c01 = 0 is the Neo-Hookean of neo_hookean.hpp with μ = 2c10, λ = κ.
/// PSD projection: the numeric eigen-clamp (II_C is not a function of (I_C, J)).
/// Parameters (c10, c01, kappa), in Pa.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <sinew/common/types.hpp>
#include <sinew/materials/invariants.hpp>
#include <sinew/materials/material.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "mooney_rivlin").
struct MooneyRivlin {
    static constexpr std::string_view name = "mooney_rivlin";
    static constexpr std::string_view description =
        "compressible Mooney-Rivlin: ψ = c10 (I_C − 3) + c01 (II_C − 3) − 2 (c10 + 2 c01) ln J "
        "+ κ/2 (ln J)², +∞ for J ≤ 0";
    static constexpr std::array<std::string_view, 3> parameter_names{"c10", "c01", "kappa"};
    static constexpr bool tolerates_inversion = false;
    static constexpr bool normalized_at_rest = true;

    /// c01 = min(μ, max(λ, 0))/4 (an even split of the shear modulus where λ ≥ μ, less where
    /// that would make κ negative), c10 = μ/2 − c01, κ = λ − 4 c01: small-strain G = μ,
    /// K = λ + 2μ/3.
    static std::array<double, 3> parameters_from_lame(double mu, double lambda)
    {
        const double c01 = std::min(mu, std::max(lambda, 0.0)) / 4.0;
        return {mu / 2.0 - c01, c01, lambda - 4.0 * c01};
    }
    /// G = 2(c10 + c01), K = κ + 4 c01 + 2G/3.
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        const double shear = 2.0 * (p[0] + p[1]);
        return {shear, p[2] + 4.0 * p[1] + 2.0 * shear / 3.0};
    }
    /// c10 ≥ 0, c01 ≥ 0, c10 + c01 > 0 and K > 0.
    static std::string check_moduli(const double* p)
    {
        if (!(p[0] >= 0.0)) return fmt::format("c10 = {} must be ≥ 0", p[0]);
        if (!(p[1] >= 0.0)) return fmt::format("c01 = {} must be ≥ 0", p[1]);
        if (!(p[0] + p[1] > 0.0))
            return fmt::format("c10 + c01 = {} must be > 0 (the shear modulus is 2 (c10 + c01))",
                               p[0] + p[1]);
        const SmallStrainModuli moduli = small_strain_moduli(p);
        if (!(moduli.bulk > 0.0))
            return fmt::format("kappa = {} must be > −4 c01 − 4 (c10 + c01)/3 = {} (the bulk "
                               "modulus κ + 4 c01 + 4 (c10 + c01)/3 must be > 0)",
                               p[2], p[2] - moduli.bulk);
        return {};
    }

    /// ψ, P, ∂²ψ/∂F² at F for the row p = (c10, c01, κ); each output only if non-null.
    /// For J ≤ 0: ψ = +∞, P = 0, ∂²ψ/∂F² = 0.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const double c10 = p[0];
        const double c01 = p[1];
        const double kappa = p[2];
        const Mat3 G = cofactor(F);
        const double J = F.col(0).dot(G.col(0));
        if (!(J > 0.0)) {
            if (psi != nullptr) *psi = std::numeric_limits<double>::infinity();
            if (P != nullptr) P->setZero();
            if (H != nullptr) H->setZero();
            return;
        }
        const double log_J = std::log(J);
        const double c = c10 + 2.0 * c01;
        if (psi != nullptr) {
            *psi = c10 * (invariant_I_C(F) - 3.0) + c01 * (G.squaredNorm() - 3.0) -
                   2.0 * c * log_J + 0.5 * kappa * log_J * log_J;
        }
        if (P == nullptr && H == nullptr) return;
        InvariantDerivatives d;
        d.psi_I = c10;
        d.psi_J = (kappa * log_J - 2.0 * c) / J;
        d.psi_JJ = (kappa + 2.0 * c - kappa * log_J) / (J * J);
        invariant_chain_rule(F, G, d, P, H);
        if (P != nullptr) *P += (2.0 * c01) * (invariant_I_C(F) * F - F * (F.transpose() * F));
        if (H != nullptr) {
            const Mat9 dcof_dF = d2J_dF2(F);
            H->noalias() += (2.0 * c01) * (dcof_dF * dcof_dF);
            H->noalias() += (2.0 * c01) * d2J_dF2(G);
        }
    }
};

}  // namespace sinew::materials
