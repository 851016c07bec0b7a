#pragma once
/// @file
/// Small-strain linear elasticity written as a function of F:
///     ψ = μ ε:ε + λ/2 (tr ε)²,   ε = ½(F + Fᵀ) − I
///     P = 2μ ε + λ (tr ε) I
///     ∂²P_ij/∂F_kl = μ (δ_ik δ_jl + δ_il δ_jk) + λ δ_ij δ_kl   (constant)
/// Not rotation invariant: a rigid rotation of a large angle stores energy. Finite for any F.
/// Parameters (mu, lambda) are the Lamé parameters themselves.

#include <array>
#include <string>
#include <string_view>

#include <sinew/common/types.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/materials/material.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "linear").
struct LinearElasticity {
    static constexpr std::string_view name = "linear";
    static constexpr std::string_view description =
        "small-strain linear elasticity: ψ = μ ε:ε + λ/2 (tr ε)², ε = ½(F + Fᵀ) − I";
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
        if (psi != nullptr || P != nullptr) {
            const Mat3 eps = 0.5 * (F + F.transpose()) - Mat3::Identity();
            const double tr_eps = eps.trace();
            if (psi != nullptr) *psi = mu * eps.squaredNorm() + 0.5 * lambda * tr_eps * tr_eps;
            if (P != nullptr) *P = 2.0 * mu * eps + lambda * tr_eps * Mat3::Identity();
        }
        if (H != nullptr) {
            // μ I₉ + μ K (K the commutation matrix: vec(Aᵀ) = K vec(A)) + λ vec(I) vec(I)ᵀ.
            *H = mu * Mat9::Identity();
            for (int i = 0; i < 3; ++i) {
                for (int j = 0; j < 3; ++j) {
                    (*H)(i + 3 * j, j + 3 * i) += mu;
                    (*H)(4 * i, 4 * j) += lambda;
                }
            }
        }
    }
};

}  // namespace sinew::materials
