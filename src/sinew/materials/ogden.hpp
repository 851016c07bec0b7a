#pragma once
/// @file
/// Compressible Ogden (Ogden 1972, "Large deformation isotropic elasticity – on the correlation
/// of theory and experiment for incompressible rubberlike solids", Proc. R. Soc. A 326), up to
/// OGDEN_TERMS terms in the principal stretches σ_a (the singular values of F), unsplit, with
/// the volumetric terms of neo_hookean.hpp:
///     ψ = Σ_i μ_i/α_i (σ₀^α_i + σ₁^α_i + σ₂^α_i − 3) − μ_s ln J + κ/2 (ln J)²,  μ_s = Σ_i μ_i
/// +∞ for J ≤ 0. A term with μ_i = 0 is absent (its α_i is ignored), so N < OGDEN_TERMS terms are
/// written with zeros. In the singular values (Ψ(σ) = ψ(F)):
///     Ψ_a  = Σ_i μ_i σ_a^(α_i − 1) + (κ ln J − μ_s)/σ_a
///     Ψ_aa = Σ_i μ_i (α_i − 1) σ_a^(α_i − 2) + (κ + μ_s − κ ln J)/σ_a²,  Ψ_ab = κ/(σ_a σ_b)
/// P = U diag(Ψ_a) Vᵀ and ∂²ψ/∂F² = Σ λ_k q_k q_kᵀ from the closed-form eigensystem of
/// singular_value_eigensystem.hpp (its guarded divided differences at repeated stretches), which
/// also gives the analytic PSD projection. P(I) = μ_s − μ_s = 0. At small strain each term adds
/// μ_i α_i/2 Σ e_a²: G = ½ Σ_i μ_i α_i, K = κ + 2G/3. Stability needs μ_i α_i > 0 per term.
/// Parameters (mu1, alpha1, mu2, alpha2, mu3, alpha3, kappa): μ_i, κ in Pa, α_i dimensionless.

#include <array>
#include <cmath>
#include <limits>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <sinew/common/types.hpp>
#include <sinew/materials/invariants.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/polar_decomposition.hpp>
#include <sinew/materials/psd_projection.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>

namespace sinew::materials {

/// The most terms an Ogden parameter row holds.
inline constexpr int OGDEN_TERMS = 3;

/// Model struct for IsotropicMaterial (registry name "ogden").
struct Ogden {
    static constexpr std::string_view name = "ogden";
    static constexpr std::string_view description =
        "compressible Ogden, up to 3 terms: ψ = Σ μ_i/α_i (σ₀^α_i + σ₁^α_i + σ₂^α_i − 3) "
        "− (Σ μ_i) ln J + κ/2 (ln J)², +∞ for J ≤ 0";
    static constexpr std::array<std::string_view, 7> parameter_names{
        "mu1", "alpha1", "mu2", "alpha2", "mu3", "alpha3", "kappa"};
    static constexpr bool tolerates_inversion = false;
    static constexpr bool normalized_at_rest = true;

    /// Treloar's rubber as fitted by Ogden (1972): (μ_i, α_i) = (0.63, 1.3), (0.0012, 5.0),
    /// (−0.01, −2.0) MPa, shear modulus 0.4225 MPa; parameters_from_lame() scales it.
    static constexpr std::array<double, 6> TRELOAR_RUBBER{0.63e6, 1.3, 0.0012e6, 5.0, -0.01e6, -2.0};
    static constexpr double TRELOAR_SHEAR_MODULUS = 0.4225e6;

    /// Treloar's three-term rubber with its μ_i scaled to shear modulus μ, and κ = λ:
    /// small-strain G = μ, K = λ + 2μ/3.
    static std::array<double, 7> parameters_from_lame(double mu, double lambda)
    {
        const double s = mu / TRELOAR_SHEAR_MODULUS;
        const auto& t = TRELOAR_RUBBER;
        return {s * t[0], t[1], s * t[2], t[3], s * t[4], t[5], lambda};
    }
    /// G = ½ Σ μ_i α_i, K = κ + 2G/3.
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        double shear = 0.0;
        for (int i = 0; i < OGDEN_TERMS; ++i)
            if (p[2 * i] != 0.0) shear += 0.5 * p[2 * i] * p[2 * i + 1];
        return {shear, p[6] + 2.0 * shear / 3.0};
    }
    /// Each present term (μ_i ≠ 0) has μ_i α_i > 0; at least one term; K > 0.
    static std::string check_moduli(const double* p)
    {
        int present = 0;
        for (int i = 0; i < OGDEN_TERMS; ++i) {
            const double mu = p[2 * i];
            const double alpha = p[2 * i + 1];
            if (mu == 0.0) continue;
            ++present;
            if (!(mu * alpha > 0.0))
                return fmt::format("mu{} = {} and alpha{} = {}: their product must be > 0 (each "
                                   "term must stiffen, Ogden's stability condition)",
                                   i + 1, mu, i + 1, alpha);
        }
        if (present == 0) return "mu1 = 0: at least one term needs μ_i ≠ 0";
        const double bulk = small_strain_moduli(p).bulk;
        if (!(bulk > 0.0))
            return fmt::format("kappa = {} must be > −2G/3 = {} (the bulk modulus κ + 2G/3, "
                               "G = ½ Σ μ_i α_i, must be > 0)",
                               p[6], p[6] - bulk);
        return {};
    }

    /// ψ, P, ∂²ψ/∂F² at F for the row p; each output only if non-null.
    /// For J ≤ 0: ψ = +∞, P = 0, ∂²ψ/∂F² = 0.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const auto outside = [&] {
            if (psi != nullptr) *psi = std::numeric_limits<double>::infinity();
            if (P != nullptr) P->setZero();
            if (H != nullptr) H->setZero();
        };
        // J from the cofactor, as project_barrier_hessian() decides what is outside.
        const double J = F.col(0).dot(F.col(1).cross(F.col(2)));
        if (!(J > 0.0)) return outside();
        if (psi != nullptr && P == nullptr && H == nullptr) {
            // The energy alone needs only the singular values (the line search's path).
            const Vec3 sigma = rotation_variant_svd(F).sigma;
            if (!(sigma.minCoeff() > 0.0)) return outside();
            *psi = energy(sigma, p);
            return;
        }
        const RotationVariantSvd svd = rotation_variant_svd(F);
        if (!(svd.sigma.minCoeff() > 0.0)) return outside();  // |J| at round-off level
        if (psi != nullptr) *psi = energy(svd.sigma, p);
        Vec3 dpsi_dsigma;
        Mat3 d2psi_dsigma2;
        sigma_derivatives(svd.sigma, p, dpsi_dsigma, d2psi_dsigma2);
        if (P != nullptr) *P = svd.U * dpsi_dsigma.asDiagonal() * svd.V.transpose();
        if (H != nullptr) {
            const HessianEigensystem system = hessian_eigensystem(
                svd, materials::singular_value_spectrum(svd.sigma, dpsi_dsigma, d2psi_dsigma2));
            const Mat9 scaled = system.eigenvectors * system.eigenvalues.asDiagonal();
            H->noalias() = scaled * system.eigenvectors.transpose();
            *H = 0.5 * (*H + H->transpose()).eval();  // exactly symmetric
        }
    }

    /// Ψ(σ) for positive σ.
    static double energy(const Vec3& sigma, const double* p)
    {
        const double log_J = std::log(sigma[0]) + std::log(sigma[1]) + std::log(sigma[2]);
        double value = 0.0;
        double mu_sum = 0.0;
        for (int i = 0; i < OGDEN_TERMS; ++i) {
            const double mu = p[2 * i];
            const double alpha = p[2 * i + 1];
            if (mu == 0.0) continue;
            mu_sum += mu;
            // σ^α − 1 = expm1(α ln σ) keeps the small-strain energy accurate.
            double stretch_sum = 0.0;
            for (int a = 0; a < 3; ++a) stretch_sum += std::expm1(alpha * std::log(sigma[a]));
            value += mu / alpha * stretch_sum;
        }
        return value - mu_sum * log_J + 0.5 * p[6] * log_J * log_J;
    }

    /// ∇Ψ(σ) and ∇²Ψ(σ) for positive σ (the formulas of the file comment).
    static void sigma_derivatives(const Vec3& sigma, const double* p, Vec3& dpsi_dsigma,
                                  Mat3& d2psi_dsigma2)
    {
        const double kappa = p[6];
        const double log_J = std::log(sigma.prod());
        double mu_sum = 0.0;
        dpsi_dsigma.setZero();
        d2psi_dsigma2.setZero();
        for (int i = 0; i < OGDEN_TERMS; ++i) {
            const double mu = p[2 * i];
            const double alpha = p[2 * i + 1];
            if (mu == 0.0) continue;
            mu_sum += mu;
            for (int a = 0; a < 3; ++a) {
                const double power = std::pow(sigma[a], alpha - 2.0);  // σ^(α−2)
                dpsi_dsigma[a] += mu * power * sigma[a];
                d2psi_dsigma2(a, a) += mu * (alpha - 1.0) * power;
            }
        }
        const double h = kappa * log_J - mu_sum;  // J ∂/∂J of the volumetric terms
        for (int a = 0; a < 3; ++a) {
            dpsi_dsigma[a] += h / sigma[a];
            d2psi_dsigma2(a, a) += (kappa - h) / (sigma[a] * sigma[a]);
            for (int b = 0; b < 3; ++b)
                if (b != a) d2psi_dsigma2(a, b) = kappa / (sigma[a] * sigma[b]);
        }
    }

    /// The eigenvalues of ∂²ψ/∂F² at signed singular values sigma, for the row p; all zero
    /// where some σ ≤ 0 (∂²ψ/∂F² is set to zero there).
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        if (!(sigma.minCoeff() > 0.0)) return {Mat3::Zero(), Vec3::Zero(), Vec3::Zero()};
        Vec3 dpsi_dsigma;
        Mat3 d2psi_dsigma2;
        sigma_derivatives(sigma, p, dpsi_dsigma, d2psi_dsigma2);
        return materials::singular_value_spectrum(sigma, dpsi_dsigma, d2psi_dsigma2);
    }

    /// ∂²ψ/∂F² at F (as evaluate() gave it) projected in place with the analytic eigensystem.
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_barrier_hessian<Ogden>(F, p, H, how);
    }
};

}  // namespace sinew::materials
