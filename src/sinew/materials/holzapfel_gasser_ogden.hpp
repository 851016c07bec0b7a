#pragma once
/// @file
/// Holzapfel–Gasser–Ogden fibre-reinforced material with dispersed fibres (Gasser, Ogden,
/// Holzapfel 2006, "Hyperelastic modelling of arterial layers with distributed collagen fibre
/// orientations", J. R. Soc. Interface 3, Eq. 2.6): a Neo-Hookean ground matrix (neo_hookean.hpp)
/// and up to two fibre families with unit directions a_f in the rest shape,
///     ψ = μ/2 (I_C − 3) − μ ln J + λ/2 (ln J)² + Σ_f k1/(2 k2) (exp(k2 ⟨E_f⟩²) − 1)
///     E_f = κ (I_C − 3) + (1 − 3κ)(I₄_f − 1),   I₄_f = a_f · C a_f = |F a_f|²
/// +∞ for J ≤ 0. ⟨E⟩ = max(E, 0): fibres carry load only when stretched (they buckle in
/// compression), so ψ is C¹ but not C² where E_f = 0, and at the rest shape the fibres are slack
/// (the small-strain limit is the matrix's: G = μ, K = λ + 2μ/3). κ ∈ [0, ⅓] disperses the
/// fibres (0: all along a_f; ⅓: isotropic). k2 = 0 is the limit k1/2 ⟨E_f⟩².
/// The invariants are the unsplit ones: the isochoric split of the fibre term gives non-physical
/// responses of compressible fibre models (Helfenstein et al. 2010, "On non-physical response in
/// models for fiber-reinforced hyperelastic materials", Int. J. Solids Struct. 47).
///     with g(E) = k1/(2k2)(exp(k2 E²) − 1):  g' = k1 E exp(k2 E²),  g'' = k1 (1 + 2 k2 E²) exp(k2 E²)
///     ∂E/∂F = 2κ F + 2(1 − 3κ) (F a) aᵀ,   ∂²E/∂F² = 2κ I₉ + 2(1 − 3κ) (a aᵀ ⊗ I₃)
///     P_f = g' ∂E/∂F,   ∂²ψ_f/∂F² = g'' vec(∂E/∂F) vec(∂E/∂F)ᵀ + g' ∂²E/∂F²
/// The directions are normalized when evaluated (only the direction of a row's vector counts);
/// a zero second direction means one family. Frame-indifferent (ψ(QF) = ψ(F)) but anisotropic,
/// so the PSD projection is the numeric eigen-clamp. Where k2 E_f² > MAX_EXPONENT, ψ = +∞ and
/// P, ∂²ψ/∂F² are zero (finite, never NaN), as for J ≤ 0.
/// Parameters (mu, lambda, k1, k2, dispersion, fibre_x, fibre_y, fibre_z, fibre2_x, fibre2_y,
/// fibre2_z): μ, λ, k1 in Pa; k2, κ = dispersion and the directions dimensionless. Per-element
/// fibre directions are per-element rows, like every other parameter.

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
#include <sinew/materials/neo_hookean.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "holzapfel_gasser_ogden").
struct HolzapfelGasserOgden {
    static constexpr std::string_view name = "holzapfel_gasser_ogden";
    static constexpr std::string_view description =
        "Holzapfel-Gasser-Ogden fibres in a Neo-Hookean matrix: ψ = ψ_neo_hookean + Σ_f k1/(2 k2) "
        "(exp(k2 ⟨κ (I_C − 3) + (1 − 3κ)(a_f·C a_f − 1)⟩²) − 1), up to 2 families";
    static constexpr std::array<std::string_view, 11> parameter_names{
        "mu",      "lambda",   "k1",       "k2",       "dispersion", "fibre_x",
        "fibre_y", "fibre_z", "fibre2_x", "fibre2_y", "fibre2_z"};
    static constexpr bool tolerates_inversion = false;
    static constexpr bool normalized_at_rest = true;
    /// Largest k2 E² evaluated; beyond it ψ = +∞ (exp(700) ≈ 1e304).
    static constexpr double MAX_EXPONENT = 700.0;
    /// Index of the first direction component in a row (the second family follows at +3).
    static constexpr int FIBRE = 5;

    /// The matrix (μ, λ) with slack fibres: k1 = k2 = κ = 0, a₁ = x, no second family.
    /// Small-strain G = μ, K = λ + 2μ/3.
    static std::array<double, 11> parameters_from_lame(double mu, double lambda)
    {
        return {mu, lambda, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    }
    /// The matrix's: G = μ, K = λ + 2μ/3 (the fibres are slack at rest).
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        return {p[0], p[1] + 2.0 * p[0] / 3.0};
    }
    /// The matrix as in neo_hookean; k1 ≥ 0, k2 ≥ 0, 0 ≤ dispersion ≤ ⅓, a first direction ≠ 0.
    static std::string check_moduli(const double* p)
    {
        std::string problem = lame_problem(p[0], p[1]);
        if (!problem.empty()) return problem;
        if (!(p[2] >= 0.0)) return fmt::format("k1 = {} must be ≥ 0", p[2]);
        if (!(p[3] >= 0.0)) return fmt::format("k2 = {} must be ≥ 0", p[3]);
        if (!(p[4] >= 0.0 && p[4] <= 1.0 / 3.0))
            return fmt::format("dispersion = {} must be in [0, 1/3] (0: aligned fibres, 1/3: "
                               "isotropic)",
                               p[4]);
        if (!(direction(p, 0).squaredNorm() > 0.0))
            return "fibre_x, fibre_y, fibre_z = (0, 0, 0): the fibre direction must be non-zero";
        return {};
    }

    /// Family f's direction vector (f = 0, 1) as stored in the row, not normalized.
    static Vec3 direction(const double* p, int f)
    {
        return {p[FIBRE + 3 * f], p[FIBRE + 3 * f + 1], p[FIBRE + 3 * f + 2]};
    }

    /// ψ, P, ∂²ψ/∂F² at F for the row p; each output only if non-null.
    /// For J ≤ 0 or an exponent beyond MAX_EXPONENT: ψ = +∞, P = 0, ∂²ψ/∂F² = 0.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const auto outside = [&] {
            if (psi != nullptr) *psi = std::numeric_limits<double>::infinity();
            if (P != nullptr) P->setZero();
            if (H != nullptr) H->setZero();
        };
        const double mu = p[0];
        const double lambda = p[1];
        const double k1 = p[2];
        const double k2 = p[3];
        const double kappa = p[4];
        const Mat3 G = cofactor(F);
        const double J = F.col(0).dot(G.col(0));
        if (!(J > 0.0)) return outside();
        // C − I rather than C, so that I_C − 3 and I₄ − 1 are exactly zero at F = I.
        const Mat3 C_minus_I = F.transpose() * F - Mat3::Identity();
        const double I_C_minus_3 = C_minus_I.trace();

        // The fibre families that are stretched: E_f > 0.
        std::array<Vec3, 2> a{};
        std::array<double, 2> E{};
        int active = 0;
        for (int f = 0; f < 2; ++f) {
            const Vec3 v = direction(p, f);
            const double length_squared = v.squaredNorm();
            if (!(length_squared > 0.0)) continue;
            const Vec3 unit = v / std::sqrt(length_squared);
            const double E_f = kappa * I_C_minus_3 + (1.0 - 3.0 * kappa) * unit.dot(C_minus_I * unit);
            if (!(E_f > 0.0)) continue;
            if (!(k2 * E_f * E_f <= MAX_EXPONENT)) return outside();
            a[active] = unit;
            E[active] = E_f;
            ++active;
        }

        const double log_J = std::log(J);
        if (psi != nullptr) {
            double value = 0.5 * mu * I_C_minus_3 - mu * log_J + 0.5 * lambda * log_J * log_J;
            for (int f = 0; f < active; ++f) {
                const double s = E[f] * E[f];
                // expm1(k2 s)/k2 keeps precision for small k2 s and tends to s as k2 → 0.
                value += 0.5 * k1 * (k2 > 0.0 ? std::expm1(k2 * s) / k2 : s);
            }
            *psi = value;
        }
        if (P == nullptr && H == nullptr) return;
        NeoHookean::evaluate(F, p, nullptr, P, H);  // the matrix: (mu, lambda) lead the row
        for (int f = 0; f < active; ++f) {
            const double e = std::exp(k2 * E[f] * E[f]);
            const double g1 = k1 * E[f] * e;
            const double g2 = k1 * (1.0 + 2.0 * k2 * E[f] * E[f]) * e;
            const Vec3 Fa = F * a[f];
            const Mat3 dE_dF = 2.0 * kappa * F + 2.0 * (1.0 - 3.0 * kappa) * Fa * a[f].transpose();
            if (P != nullptr) *P += g1 * dE_dF;
            if (H != nullptr) {
                const Eigen::Map<const Vec9> dE(dE_dF.data());
                H->noalias() += g2 * dE * dE.transpose();
                H->diagonal().array() += 2.0 * kappa * g1;
                const Mat3 aa = a[f] * a[f].transpose();
                const double w = 2.0 * (1.0 - 3.0 * kappa) * g1;
                // (a aᵀ ⊗ I₃): entry (i + 3j, k + 3l) = (a aᵀ)_jl δ_ik.
                for (int j = 0; j < 3; ++j)
                    for (int l = 0; l < 3; ++l)
                        H->block<3, 3>(3 * j, 3 * l).diagonal().array() += w * aa(j, l);
            }
        }
    }
};

}  // namespace sinew::materials
