#pragma once
/// @file
/// A captured, strain-dependent material in the spirit of Bickel et al. 2009 ("Capture and
/// Modeling of Non-Linear Heterogeneous Soft Tissue", ACM TOG 28(3)): K ≤ CAPTURED_EXAMPLES
/// example materials, each a compressible Mooney–Rivlin row of mooney_rivlin.hpp (c01 = 0 is the
/// Neo-Hookean of neo_hookean.hpp with μ = 2 c10, λ = κ) measured at a sample strain e_k, blended
/// by smooth radial-basis weights of the current strain.
///
/// Bickel et al. interpolate a linear stress law between the examples, Σ w_k(E) P_k. That
/// stress is not the gradient of any energy (its work around a closed loop of deformations is
/// not zero), so a solver that minimizes an energy has nothing to minimize. Here the examples'
/// energies are blended instead, and the force is the exact gradient of the blend:
///     ψ(F) = Σ_k w_k(s) ψ_k(F),   s = ‖E‖²_F,  E = ½ (FᵀF − I) (the Green strain)
///     P    = Σ_k w_k P_k + (Σ_k w_k' ψ_k) ∂s/∂F
///     ∂²ψ/∂F² = Σ_k w_k ∂²ψ_k/∂F² + ∂s/∂F ⊗ p' + p' ⊗ ∂s/∂F + (Σ_k w_k'' ψ_k) ∂s/∂F ⊗ ∂s/∂F
///               + (Σ_k w_k' ψ_k) ∂²s/∂F²,   p' = Σ_k w_k' P_k,  (·)' = d/ds
/// with ∂s/∂F = 2 F E and ∂²s/∂F²(i + 3j, k + 3l) = δ_ik (2E)_lj + F_il F_kj + δ_jl (FFᵀ)_ik.
///
/// Weights: a partition of unity w_k = φ_k / Σ_j φ_j of Gaussians of width r in the strain
/// magnitude e = ‖E‖_F (rotation invariant, zero exactly at rest, the size of the 6-vector
/// of strain that Bickel et al. sample), mirrored about e = 0:
///     φ_k(e) = exp(−(e − e_k)²/(2r²)) + exp(−(e + e_k)²/(2r²))
/// The mirror makes φ_k even in e, hence a smooth function of s = e² and of F; a plain Gaussian
/// in e has a kink at the rest shape (e = ‖E‖ is not differentiable at E = 0). After the common
/// factor exp(−e²/(2r²)) cancels, w = softmax(ℓ) with
///     ℓ_k = −e_k²/(2r²) + ln(2 cosh(c_k e)),   c_k = e_k / r²
///     ℓ_k' = (c_k²/2) tanh(x)/x,   ℓ_k'' = (c_k⁴/4) (x sech²x − tanh x)/x³,   x = c_k e
/// (both smooth and even in x; the second by its Taylor series near 0), and
///     w_k' = w_k (ℓ_k' − Σ_j w_j ℓ_j'),   w_k'' = w_k' (ℓ_k' − m) + w_k (ℓ_k'' − m'),
///     m = Σ_j w_j ℓ_j',  m' = Σ_j (w_j' ℓ_j' + w_j ℓ_j'').
/// Far beyond the last sample strain the last example takes over (w_K → 1); below the first,
/// the first does.
///
/// ψ(I) = 0 and P(I) = 0 since every example is normalized at rest. At small strain the terms
/// with w' and w'' vanish (ψ_k, P_k are O(‖E‖²), O(‖E‖)), so the blend is linear elasticity with
/// the moduli of the examples blended by the rest weights w_k(0) ∝ exp(−e_k²/(2r²)):
/// G = Σ w_k(0) G_k, K = Σ w_k(0) K_k (G_k = 2(c10_k + c01_k), K_k = κ_k + 4c01_k + 2G_k/3).
/// ψ = +∞ for J ≤ 0 (the examples' log barrier). PSD projection: the numeric eigen-clamp.
///
/// Parameter row (13 entries): per example k = 1…3, (c10_k, c01_k, kappa_k, strain_k), then
/// strain_width = r. An example with c10_k = c01_k = 0 is absent (its kappa_k and strain_k are
/// ignored); absent examples must come last, so K is the number of present ones (K ≥ 1), and
/// a scene may leave examples 2–3 out (they default to absent). The present sample strains must
/// be ≥ 0 and strictly increasing, r > 0. With K = 1, or K equal examples, ψ is that example.

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <optional>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include <sinew/common/types.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/mooney_rivlin.hpp>

namespace sinew::materials {

/// The most examples a captured parameter row holds.
inline constexpr int CAPTURED_EXAMPLES = 3;

/// The blend weights of the captured material at one strain, and their derivatives with
/// respect to s = ‖E‖²_F. Entries at and beyond `count` are zero.
struct CapturedWeights {
    int count = 0;                                ///< K, the number of present examples
    std::array<double, CAPTURED_EXAMPLES> w{};    ///< w_k (Σ w_k = 1)
    std::array<double, CAPTURED_EXAMPLES> dw{};   ///< dw_k/ds
    std::array<double, CAPTURED_EXAMPLES> d2w{};  ///< d²w_k/ds²
};

/// Model struct for IsotropicMaterial (registry name "captured").
struct Captured {
    static constexpr std::string_view name = "captured";
    static constexpr std::string_view description =
        "captured strain-dependent blend (after Bickel et al. 2009): ψ = Σ_k w_k(‖E‖) ψ_k, "
        "ψ_k Mooney-Rivlin examples at sample strains, w_k normalized Gaussians";
    /// Entries of one example in the row: c10, c01, kappa, strain.
    static constexpr int STRIDE = 4;
    /// Position of strain_width in the row.
    static constexpr int WIDTH = CAPTURED_EXAMPLES * STRIDE;
    static constexpr std::array<std::string_view, WIDTH + 1> parameter_names{
        "c10_1", "c01_1", "kappa_1", "strain_1", "c10_2", "c01_2", "kappa_2", "strain_2",
        "c10_3", "c01_3", "kappa_3", "strain_3", "strain_width"};
    static constexpr bool tolerates_inversion = false;
    static constexpr bool normalized_at_rest = true;

    /// The strain-stiffening curve parameters_from_lame() builds (a Lamé pair cannot fix it):
    /// three examples at these sample strains whose moduli grow in these ratios, with this
    /// width.
    static constexpr std::array<double, 3> DEFAULT_STRAINS{0.0, 0.15, 0.3};
    static constexpr std::array<double, 3> DEFAULT_STIFFENING{1.0, 2.0, 4.0};
    static constexpr double DEFAULT_WIDTH = 0.1;

    /// Three Mooney–Rivlin examples (mooney_rivlin.hpp's mapping of scaled Lamé pairs) at
    /// DEFAULT_STRAINS, stiffer in the ratios DEFAULT_STIFFENING, scaled so that the blend at
    /// rest has small-strain G = μ, K = λ + 2μ/3.
    static std::array<double, WIDTH + 1> parameters_from_lame(double mu, double lambda)
    {
        std::array<double, WIDTH + 1> row{};
        row[WIDTH] = DEFAULT_WIDTH;
        for (std::size_t k = 0; k < DEFAULT_STRAINS.size(); ++k) {
            row[k * STRIDE] = 1.0;  // present, so that the rest weights count it
            row[k * STRIDE + 3] = DEFAULT_STRAINS[k];
        }
        const CapturedWeights rest = weights(0.0, row.data());
        double scale = 0.0;
        for (std::size_t k = 0; k < DEFAULT_STRAINS.size(); ++k)
            scale += rest.w[k] * DEFAULT_STIFFENING[k];
        for (std::size_t k = 0; k < DEFAULT_STRAINS.size(); ++k) {
            const double factor = DEFAULT_STIFFENING[k] / scale;
            const auto example = MooneyRivlin::parameters_from_lame(factor * mu, factor * lambda);
            std::copy(example.begin(), example.end(), row.begin() + static_cast<long>(k * STRIDE));
        }
        return row;
    }

    /// G = Σ w_k(0) G_k, K = Σ w_k(0) K_k over the present examples.
    static SmallStrainModuli small_strain_moduli(const double* p)
    {
        const CapturedWeights rest = weights(0.0, p);
        SmallStrainModuli blend{0.0, 0.0};
        for (int k = 0; k < rest.count; ++k) {
            const SmallStrainModuli example = MooneyRivlin::small_strain_moduli(p + k * STRIDE);
            blend.shear += rest.w[k] * example.shear;
            blend.bulk += rest.w[k] * example.bulk;
        }
        return blend;
    }

    /// At least one example; present examples first, each an admissible Mooney–Rivlin row;
    /// sample strains ≥ 0 and strictly increasing; strain_width > 0.
    static std::string check_moduli(const double* p)
    {
        const int count = example_count(p);
        if (count == 0)
            return "c10_1 = c01_1 = 0: example 1 is absent, but at least one example is needed";
        for (int k = 0; k < count; ++k) {
            const double* example = p + k * STRIDE;
            const std::string problem = MooneyRivlin::check_moduli(example);
            if (!problem.empty())
                return fmt::format("example {} (c10_{} = {}, c01_{} = {}, kappa_{} = {}): {}", k + 1,
                                   k + 1, example[0], k + 1, example[1], k + 1, example[2], problem);
            if (!(example[3] >= 0.0))
                return fmt::format("strain_{} = {} must be ≥ 0 (a strain magnitude ‖E‖)", k + 1,
                                   example[3]);
            if (k > 0 && !(example[3] > example[3 - STRIDE]))
                return fmt::format("strain_{} = {} must be > strain_{} = {} (sample strains must "
                                   "increase strictly)",
                                   k + 1, example[3], k, example[3 - STRIDE]);
        }
        for (int k = count; k < CAPTURED_EXAMPLES; ++k) {
            if (present(p + k * STRIDE))
                return fmt::format("example {} (c10_{} = {}, c01_{} = {}) follows the absent "
                                   "example {} (c10_{} = c01_{} = 0): absent examples must come "
                                   "last",
                                   k + 1, k + 1, p[k * STRIDE], k + 1, p[k * STRIDE + 1],
                                   count + 1, count + 1, count + 1);
        }
        if (!(p[WIDTH] > 0.0))
            return fmt::format("strain_width = {} must be > 0 (the width of the Gaussian weights)",
                               p[WIDTH]);
        return {};
    }

    /// Examples 2–3 may be left out of a scene: they default to absent (all zero).
    static std::optional<double> parameter_default(std::size_t index)
    {
        if (index >= static_cast<std::size_t>(STRIDE) && index < static_cast<std::size_t>(WIDTH))
            return 0.0;
        return std::nullopt;
    }

    /// True if the example whose four entries start at `example` is present.
    static bool present(const double* example) { return example[0] != 0.0 || example[1] != 0.0; }

    /// K: the number of leading present examples of the row p.
    static int example_count(const double* p)
    {
        int count = 0;
        while (count < CAPTURED_EXAMPLES && present(p + count * STRIDE)) ++count;
        return count;
    }

    /// s = ‖E‖²_F = ¼ ‖FᵀF − I‖²_F, the squared Green strain magnitude the weights depend on.
    static double strain_squared(const Mat3& F)
    {
        return 0.25 * (F.transpose() * F - Mat3::Identity()).squaredNorm();
    }

    /// The weights and their s-derivatives at s = ‖E‖²_F ≥ 0 for the row p (formulas in the
    /// file comment). Exact at s = 0 and for any width; no overflow (the softmax is shifted).
    static CapturedWeights weights(double s, const double* p)
    {
        CapturedWeights out;
        out.count = example_count(p);
        const double e = std::sqrt(std::max(s, 0.0));
        const double r2 = p[WIDTH] * p[WIDTH];
        std::array<double, CAPTURED_EXAMPLES> l{}, dl{}, d2l{};
        double l_max = -std::numeric_limits<double>::infinity();
        for (int k = 0; k < out.count; ++k) {
            const double e_k = p[k * STRIDE + 3];
            const double c = e_k / r2;
            const double x = c * e;
            const double ax = std::abs(x);
            // ln(2 cosh x) without overflow.
            l[k] = -e_k * e_k / (2.0 * r2) + ax + std::log1p(std::exp(-2.0 * ax));
            dl[k] = 0.5 * c * c * tanh_over_x(x);
            d2l[k] = 0.25 * c * c * c * c * tanh_derivative_term(x);
            l_max = std::max(l_max, l[k]);
        }
        double total = 0.0;
        for (int k = 0; k < out.count; ++k) {
            out.w[k] = std::exp(l[k] - l_max);
            total += out.w[k];
        }
        double mean_dl = 0.0;
        for (int k = 0; k < out.count; ++k) {
            out.w[k] /= total;
            mean_dl += out.w[k] * dl[k];
        }
        double mean_dl_derivative = 0.0;
        for (int k = 0; k < out.count; ++k) {
            out.dw[k] = out.w[k] * (dl[k] - mean_dl);
            mean_dl_derivative += out.dw[k] * dl[k] + out.w[k] * d2l[k];
        }
        for (int k = 0; k < out.count; ++k)
            out.d2w[k] = out.dw[k] * (dl[k] - mean_dl) + out.w[k] * (d2l[k] - mean_dl_derivative);
        return out;
    }

    /// tanh(x)/x, 1 at x = 0.
    static double tanh_over_x(double x) { return x == 0.0 ? 1.0 : std::tanh(x) / x; }

    /// (x sech²x − tanh x)/x³ = d/dx (tanh(x)/x) / x, −2/3 at x = 0; its Taylor series
    /// −2/3 + 8x²/15 − 34x⁴/105 where the closed form cancels (|x| < 0.01: error < 1e-12).
    static double tanh_derivative_term(double x)
    {
        const double x2 = x * x;
        if (std::abs(x) < 0.01) return -2.0 / 3.0 + x2 * (8.0 / 15.0 - x2 * 34.0 / 105.0);
        const double t = std::tanh(x);
        return (x * (1.0 - t * t) - t) / (x2 * x);
    }

    /// ψ, P, ∂²ψ/∂F² at F for the row p; each output only if non-null.
    /// For J ≤ 0: ψ = +∞, P = 0, ∂²ψ/∂F² = 0.
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        const double J = F.col(0).dot(F.col(1).cross(F.col(2)));
        if (!(J > 0.0)) {
            if (psi != nullptr) *psi = std::numeric_limits<double>::infinity();
            if (P != nullptr) P->setZero();
            if (H != nullptr) H->setZero();
            return;
        }
        const Mat3 C = F.transpose() * F;
        const Mat3 two_E = C - Mat3::Identity();
        const double s = 0.25 * two_E.squaredNorm();
        const CapturedWeights w = weights(s, p);

        double psi_blend = 0.0;  // Σ w_k ψ_k
        double alpha = 0.0;      // Σ w_k' ψ_k
        double beta = 0.0;       // Σ w_k'' ψ_k
        Mat3 P_blend = Mat3::Zero();
        Mat3 P_prime = Mat3::Zero();  // Σ w_k' P_k
        if (H != nullptr) H->setZero();
        for (int k = 0; k < w.count; ++k) {
            double psi_k = 0.0;
            Mat3 P_k;
            Mat9 H_k;
            MooneyRivlin::evaluate(F, p + k * STRIDE, &psi_k,
                                   (P != nullptr || H != nullptr) ? &P_k : nullptr,
                                   H != nullptr ? &H_k : nullptr);
            psi_blend += w.w[k] * psi_k;
            alpha += w.dw[k] * psi_k;
            beta += w.d2w[k] * psi_k;
            if (P != nullptr || H != nullptr) {
                P_blend += w.w[k] * P_k;
                P_prime += w.dw[k] * P_k;
            }
            if (H != nullptr) *H += w.w[k] * H_k;
        }
        if (psi != nullptr) *psi = psi_blend;
        if (P == nullptr && H == nullptr) return;
        const Mat3 ds_dF = F * two_E;
        if (P != nullptr) *P = P_blend + alpha * ds_dF;
        if (H != nullptr) {
            const Eigen::Map<const Vec9> g(ds_dF.data());
            const Eigen::Map<const Vec9> q(P_prime.data());
            H->noalias() += g * q.transpose();
            H->noalias() += q * g.transpose();
            H->noalias() += beta * g * g.transpose();
            if (alpha != 0.0) {
                const Mat3 B = F * F.transpose();
                for (int j = 0; j < 3; ++j)
                    for (int i = 0; i < 3; ++i)
                        for (int l = 0; l < 3; ++l)
                            for (int k = 0; k < 3; ++k) {
                                double d2s = F(i, l) * F(k, j);
                                if (i == k) d2s += two_E(l, j);
                                if (j == l) d2s += B(i, k);
                                (*H)(i + 3 * j, k + 3 * l) += alpha * d2s;
                            }
            }
            *H = 0.5 * (*H + H->transpose()).eval();  // exactly symmetric
        }
    }
};

}  // namespace sinew::materials
