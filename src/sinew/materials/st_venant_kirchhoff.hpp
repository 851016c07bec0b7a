#pragma once
/// @file
/// St. Venant–Kirchhoff: linear elasticity in the Green strain,
///     ψ = μ E:E + λ/2 (tr E)²,   E = ½(FᵀF − I)
///     P = F S,   S = 2μ E + λ (tr E) I   (second Piola–Kirchhoff stress)
///     ∂²ψ/∂F_ij∂F_kl = δ_ik S_lj + μ F_il F_kj + μ (FFᵀ)_ik δ_lj + λ F_ij F_kl
/// Finite for any F, but it softens under compression and resists inversion only weakly.
/// PSD projection from the analytic eigensystem (singular_value_eigensystem.hpp): with principal
/// Green strains E_a = (σ_a² − 1)/2 and stresses s_a = 2μ E_a + λ tr E, Ψ_a = σ_a s_a and
///     twist_k = μ(σ_x² − σ_x σ_y + σ_y²) + λ tr E − μ,
///     flip_k  = μ(σ_x² + σ_x σ_y + σ_y²) + λ tr E − μ,
///     ∂²Ψ/∂σ_a∂σ_b = δ_ab (s_a + 2μ σ_a²) + λ σ_a σ_b
/// (σ_x³ ± σ_y³ = (σ_x ± σ_y)(σ_x² ∓ σ_x σ_y + σ_y²) divides the differences out exactly).
/// Parameters (mu, lambda) are the Lamé parameters.

#include <array>
#include <string>
#include <string_view>

#include <sinew/common/types.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// Model struct for IsotropicMaterial (registry name "stvk").
struct StVenantKirchhoff {
    static constexpr std::string_view name = "stvk";
    static constexpr std::string_view description =
        "St. Venant–Kirchhoff: ψ = μ E:E + λ/2 (tr E)², E = ½(FᵀF − I)";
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
        const Mat3 E = 0.5 * (F.transpose() * F - Mat3::Identity());
        const double tr_E = E.trace();
        if (psi != nullptr) *psi = mu * E.squaredNorm() + 0.5 * lambda * tr_E * tr_E;
        if (P == nullptr && H == nullptr) return;
        const Mat3 S = 2.0 * mu * E + lambda * tr_E * Mat3::Identity();
        if (P != nullptr) *P = F * S;
        if (H != nullptr) {
            // Block (j, l) holds ∂P_·j/∂F_·l: S_lj I + μ f_l f_jᵀ + δ_jl μ FFᵀ (f_j = column j).
            const Mat3 FFt = F * F.transpose();
            for (int j = 0; j < 3; ++j) {
                for (int l = 0; l < 3; ++l) {
                    Mat3 block = mu * F.col(l) * F.col(j).transpose();
                    block.diagonal().array() += S(l, j);
                    if (j == l) block += mu * FFt;
                    H->block<3, 3>(3 * j, 3 * l) = block;
                }
            }
            const Eigen::Map<const Vec9> f(F.data());
            H->noalias() += lambda * f * f.transpose();
        }
    }

    /// The eigenvalues of ∂²ψ/∂F² at signed singular values sigma, for the row p = (μ, λ).
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        const double mu = p[0];
        const double lambda = p[1];
        const Vec3 sigma2 = sigma.cwiseAbs2();
        const double tr_E = 0.5 * (sigma2.sum() - 3.0);
        const Vec3 s = mu * (sigma2 - Vec3::Ones()) + Vec3::Constant(lambda * tr_E);
        SingularValueSpectrum spectrum;
        spectrum.scaling.noalias() = lambda * sigma * sigma.transpose();
        spectrum.scaling.diagonal() += s + 2.0 * mu * sigma2;
        for (int k = 0; k < 3; ++k) {
            const double x = sigma[SINGULAR_VALUE_PAIRS[k][0]];
            const double y = sigma[SINGULAR_VALUE_PAIRS[k][1]];
            const double common = mu * (x * x + y * y) + lambda * tr_E - mu;
            spectrum.twist[k] = common - mu * x * y;
            spectrum.flip[k] = common + mu * x * y;
        }
        return spectrum;
    }

    /// ∂²ψ/∂F² at F (as evaluate() gave it) projected in place with the analytic eigensystem.
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_isotropic_hessian<StVenantKirchhoff>(F, p, H, how);
    }
};

}  // namespace sinew::materials
