// The captured, strain-dependent material (captured.hpp): its weights, its exact derivatives
// where the weights change fastest, its reduction to one example, its strain dependence, and
// why the energies and not the stresses are blended (the loop work of a stress blend is not 0).
// The generic checks of every model (test_material.cpp) run on it too.

#include <sinew/materials/captured.hpp>

#include <array>
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include <sinew/materials/isotropic_material.hpp>
#include <sinew/materials/neo_hookean.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

using Row = std::array<double, Captured::WIDTH + 1>;

/// A Mooney–Rivlin example (c10, c01, kappa) at a sample strain.
struct Example {
    double c10, c01, kappa, strain;
};

Row captured_row(const std::vector<Example>& examples, double width)
{
    Row row{};
    for (std::size_t k = 0; k < examples.size(); ++k) {
        row[k * Captured::STRIDE + 0] = examples[k].c10;
        row[k * Captured::STRIDE + 1] = examples[k].c01;
        row[k * Captured::STRIDE + 2] = examples[k].kappa;
        row[k * Captured::STRIDE + 3] = examples[k].strain;
    }
    row[Captured::WIDTH] = width;
    return row;
}

/// Three examples stiffening with strain, narrow weights (width = 0.4 × spacing): the weights
/// change fast between the samples.
Row stiffening_row()
{
    return captured_row({{1.0, 0.2, 5.0, 0.0}, {3.0, 0.5, 12.0, 0.2}, {9.0, 0.0, 30.0, 0.4}}, 0.08);
}

/// U diag(σ) Vᵀ with σ chosen so that ‖E‖ = e, for random rotations U, V (seeded).
Mat3 deformation_with_strain(double e, unsigned seed)
{
    // Principal Green strains e·n for a fixed unit n: σ_a² = 1 + 2 e n_a.
    const Vec3 n = Vec3(0.8, -0.36, 0.48).normalized();
    Vec3 sigma;
    for (int a = 0; a < 3; ++a) sigma[a] = std::sqrt(1.0 + 2.0 * e * n[a]);
    return random_rotation(seed) * sigma.asDiagonal() * random_rotation(seed + 77).transpose();
}

TEST(Captured, WeightsAreAPartitionOfUnityWithExactDerivatives)
{
    const Row row = stiffening_row();
    for (double s = 0.0; s <= 0.5; s += 0.01) {
        const CapturedWeights w = Captured::weights(s, row.data());
        ASSERT_EQ(w.count, 3);
        double sum = 0.0;
        double dsum = 0.0;
        for (int k = 0; k < w.count; ++k) {
            EXPECT_GE(w.w[k], 0.0);
            sum += w.w[k];
            dsum += w.dw[k];
            const double h = 1e-7;
            const CapturedWeights plus = Captured::weights(s + h, row.data());
            const CapturedWeights minus = Captured::weights(std::max(s - h, 0.0), row.data());
            const double step = s + h - std::max(s - h, 0.0);
            EXPECT_NEAR(w.dw[k], (plus.w[k] - minus.w[k]) / step, 1e-5 * (1.0 + std::abs(w.dw[k])))
                << "s = " << s << ", example " << k;
            EXPECT_NEAR(w.d2w[k], (plus.dw[k] - minus.dw[k]) / step, 1e-4 * (1.0 + std::abs(w.d2w[k])))
                << "s = " << s << ", example " << k;
        }
        EXPECT_NEAR(sum, 1.0, 1e-14);
        EXPECT_NEAR(dsum, 0.0, 1e-10);
    }
    // Each example dominates at its own sample strain, and the last one beyond.
    for (int k = 0; k < 3; ++k) {
        const double e_k = row[k * Captured::STRIDE + 3];
        const CapturedWeights w = Captured::weights(e_k * e_k, row.data());
        EXPECT_GT(w.w[k], 0.8) << "example " << k;
    }
    EXPECT_GT(Captured::weights(1.0, row.data()).w[2], 1.0 - 1e-8);  // ‖E‖ = 1
}

TEST(Captured, TheTaylorBranchOfTheWeightsMatchesTheClosedForm)
{
    // Just outside the series branch the two forms must agree (the cut is at |x| = 0.01).
    for (double x : {0.0099999, 0.01, 0.0100001}) {
        const double t = std::tanh(x);
        const double closed = (x * (1.0 - t * t) - t) / (x * x * x);
        EXPECT_NEAR(Captured::tanh_derivative_term(x), closed, 2e-11);
    }
    EXPECT_DOUBLE_EQ(Captured::tanh_derivative_term(0.0), -2.0 / 3.0);
    EXPECT_DOUBLE_EQ(Captured::tanh_over_x(0.0), 1.0);
}

TEST(Captured, StressAndHessianAreExactAtStrainsBetweenAndBeyondTheSamples)
{
    const IsotropicMaterial<Captured> material;
    const Row row = stiffening_row();
    int fast = 0;  // samples where the weights change fast
    for (double e = 0.01; e <= 0.8; e += 0.02) {  // (at e = 0, P = 0: nothing to compare)
        for (unsigned seed : {3u, 9u}) {
            const Mat3 F = deformation_with_strain(e, seed);
            const CapturedWeights w = Captured::weights(e * e, row.data());
            double largest = 0.0;
            for (int k = 0; k < w.count; ++k) largest = std::max(largest, std::abs(w.dw[k]));
            if (largest > 5.0) ++fast;
            EXPECT_LE(P_error(material, F, row), FD_TOLERANCE) << "e = " << e << "\n"
                                                                << describe_input(F, row);
            EXPECT_LE(hessian_error(material, F, row), FD_TOLERANCE) << "e = " << e << "\n"
                                                                     << describe_input(F, row);
        }
    }
    EXPECT_GE(fast, 10);
}

TEST(Captured, OneExampleIsThatExample)
{
    const IsotropicMaterial<Captured> captured;
    const IsotropicMaterial<MooneyRivlin> mooney_rivlin;
    const IsotropicMaterial<NeoHookean> neo_hookean;
    const Row row = captured_row({{0.7, 0.3, 4.0, 0.1}}, 0.05);
    const std::vector<double> mr{0.7, 0.3, 4.0};
    const Row neo_row = captured_row({{0.7, 0.0, 4.0, 0.0}}, 0.05);
    const std::vector<double> neo{1.4, 4.0};  // μ = 2 c10, λ = κ
    for (const Sample& s : sample_deformations(false)) {
        EXPECT_NEAR(captured.psi(s.F, row), mooney_rivlin.psi(s.F, mr),
                    1e-12 * std::abs(mooney_rivlin.psi(s.F, mr)));
        EXPECT_LE(relative_error(captured.P(s.F, row), mooney_rivlin.P(s.F, mr)), 1e-12);
        EXPECT_LE(relative_error(captured.d2psi_dF2(s.F, row), mooney_rivlin.d2psi_dF2(s.F, mr)), 1e-12);
        EXPECT_NEAR(captured.psi(s.F, neo_row), neo_hookean.psi(s.F, neo),
                    1e-12 * std::abs(neo_hookean.psi(s.F, neo)));
        EXPECT_LE(relative_error(captured.P(s.F, neo_row), neo_hookean.P(s.F, neo)), 1e-12);
        EXPECT_LE(relative_error(captured.d2psi_dF2(s.F, neo_row), neo_hookean.d2psi_dF2(s.F, neo)),
                  1e-12);
    }
}

TEST(Captured, EqualExamplesAreThatExample)
{
    const IsotropicMaterial<Captured> captured;
    const IsotropicMaterial<MooneyRivlin> mooney_rivlin;
    const Row row = captured_row({{0.7, 0.3, 4.0, 0.0}, {0.7, 0.3, 4.0, 0.1}, {0.7, 0.3, 4.0, 0.2}}, 0.04);
    const std::vector<double> mr{0.7, 0.3, 4.0};
    for (const Sample& s : sample_deformations(false)) {
        EXPECT_NEAR(captured.psi(s.F, row), mooney_rivlin.psi(s.F, mr),
                    1e-12 * std::abs(mooney_rivlin.psi(s.F, mr)));
        EXPECT_LE(relative_error(captured.P(s.F, row), mooney_rivlin.P(s.F, mr)), 1e-11);
        EXPECT_LE(relative_error(captured.d2psi_dF2(s.F, row), mooney_rivlin.d2psi_dF2(s.F, mr)), 1e-11);
    }
}

TEST(Captured, SmallStrainModuliAreTheExamplesBlendedByTheRestWeights)
{
    const IsotropicMaterial<Captured> material;
    const Row row = stiffening_row();
    const CapturedWeights rest = Captured::weights(0.0, row.data());
    double shear = 0.0;
    double bulk = 0.0;
    for (int k = 0; k < 3; ++k) {
        const SmallStrainModuli m = MooneyRivlin::small_strain_moduli(row.data() + k * Captured::STRIDE);
        shear += rest.w[k] * m.shear;
        bulk += rest.w[k] * m.bulk;
    }
    const SmallStrainModuli moduli = material.small_strain_moduli(row.data());
    EXPECT_NEAR(moduli.shear, shear, 1e-14 * shear);
    EXPECT_NEAR(moduli.bulk, bulk, 1e-14 * bulk);
    // The rest weights are the normalized Gaussians exp(−e_k²/(2r²)) (the mirror doubles each).
    double expected_shear = 0.0;
    double total = 0.0;
    for (int k = 0; k < 3; ++k) {
        const double e_k = row[k * Captured::STRIDE + 3];
        const double phi = std::exp(-e_k * e_k / (2.0 * 0.08 * 0.08));
        expected_shear += phi * 2.0 * (row[k * Captured::STRIDE] + row[k * Captured::STRIDE + 1]);
        total += phi;
    }
    EXPECT_NEAR(moduli.shear, expected_shear / total, 1e-12 * moduli.shear);
    EXPECT_LE(relative_error(material.d2psi_dF2(Mat3::Identity(), row),
                             linear_elasticity_tensor(moduli.shear, moduli.bulk)),
              1e-12);
}

TEST(Captured, UniaxialStiffnessMovesFromTheFirstExampleToTheSecondAcrossTheSampleStrains)
{
    // Uniaxial strain F = diag(λ, 1, 1): ‖E‖ = (λ² − 1)/2. Example 2 is four times as stiff.
    const double e1 = 0.0;
    const double e2 = 0.2;
    const Row row = captured_row({{1.0, 0.0, 4.0, e1}, {4.0, 0.0, 16.0, e2}}, 0.08);
    const auto stiffness = [](const Mat3& F, const double* p, bool captured) {
        Mat9 H;
        if (captured) {
            Captured::evaluate(F, p, nullptr, nullptr, &H);
        } else {
            MooneyRivlin::evaluate(F, p, nullptr, nullptr, &H);
        }
        return H(0, 0);  // ∂P₀₀/∂F₀₀ = d²ψ/dλ²
    };
    double crossing = -1.0;
    for (double e = 0.0; e <= 0.5; e += 0.005) {
        const Mat3 F = Vec3(std::sqrt(1.0 + 2.0 * e), 1.0, 1.0).asDiagonal();
        const double k = stiffness(F, row.data(), true);
        const double k1 = stiffness(F, row.data(), false);
        const double k2 = stiffness(F, row.data() + Captured::STRIDE, false);
        const double t = (k - k1) / (k2 - k1);  // 0: example 1's stiffness, 1: example 2's
        EXPECT_GT(k, 0.5 * k1) << "e = " << e;  // the tangent stays positive in the transition
        if (e <= 0.01) {
            EXPECT_LT(std::abs(t), 0.06) << "e = " << e;  // w₂(0) ≈ 0.04
        }
        if (e >= 0.4) {
            EXPECT_LT(std::abs(t - 1.0), 0.02) << "e = " << e;
        }
        if (crossing < 0.0 && t > 0.5) crossing = e;
    }
    EXPECT_GT(crossing, e1);
    EXPECT_LT(crossing, e2);
}

TEST(Captured, StressIsIntegrableWhileABickelStressBlendIsNot)
{
    // Work ∮ P : dF around the closed loop F(t) = diag(1.15 + 0.1 cos t, 1 + 0.1 sin t, 1), which
    // crosses the transition between the examples. For P = ∂ψ/∂F it is 0; Bickel et al.'s
    // blend of stresses Σ w_k P_k does work around it. The periodic trapezoid rule converges
    // spectrally, so 256 points leave only round-off.
    const Row row = captured_row({{1.0, 0.0, 4.0, 0.05}, {5.0, 0.0, 20.0, 0.25}}, 0.05);
    const int n = 256;
    double work = 0.0;
    double blend_work = 0.0;
    double scale = 0.0;  // ∮ |P : dF|
    for (int i = 0; i < n; ++i) {
        const double t = 2.0 * std::numbers::pi * i / n;
        const Mat3 F = Vec3(1.15 + 0.1 * std::cos(t), 1.0 + 0.1 * std::sin(t), 1.0).asDiagonal();
        const Mat3 dF = Vec3(-0.1 * std::sin(t), 0.1 * std::cos(t), 0.0).asDiagonal();
        Mat3 P;
        Captured::evaluate(F, row.data(), nullptr, &P, nullptr);
        const CapturedWeights w = Captured::weights(Captured::strain_squared(F), row.data());
        Mat3 P_blend = Mat3::Zero();
        for (int k = 0; k < w.count; ++k) {
            Mat3 P_k;
            MooneyRivlin::evaluate(F, row.data() + k * Captured::STRIDE, nullptr, &P_k, nullptr);
            P_blend += w.w[k] * P_k;
        }
        const double dt = 2.0 * std::numbers::pi / n;
        work += P.cwiseProduct(dF).sum() * dt;
        blend_work += P_blend.cwiseProduct(dF).sum() * dt;
        scale += std::abs(P.cwiseProduct(dF).sum()) * dt;
    }
    EXPECT_LT(std::abs(work), 1e-12 * scale) << "work " << work << ", scale " << scale;
    EXPECT_GT(std::abs(blend_work), 0.05 * scale) << "work " << blend_work << ", scale " << scale;
}

TEST(Captured, CheckParametersNamesTheBadEntry)
{
    const IsotropicMaterial<Captured> material;
    const auto problem = [&](const Row& row) { return material.check_parameters(row.data()); };
    const auto expect = [&](const Row& row, std::vector<std::string> parts) {
        const std::string message = problem(row);
        for (const std::string& part : parts)
            EXPECT_NE(message.find(part), std::string::npos) << "'" << part << "' not in: " << message;
    };
    EXPECT_EQ(problem(stiffening_row()), "");
    EXPECT_EQ(problem(captured_row({{1.0, 0.0, 4.0, 0.3}}, 0.1)), "");
    expect(captured_row({}, 0.1), {"c10_1 = c01_1 = 0", "at least one example"});
    expect(captured_row({{1.0, 0.0, 4.0, 0.2}, {2.0, 0.0, 4.0, 0.2}}, 0.1),
           {"strain_2 = 0.2", "strain_1 = 0.2", "increase strictly"});
    expect(captured_row({{1.0, 0.0, 4.0, 0.3}, {2.0, 0.0, 4.0, 0.2}}, 0.1), {"strain_2", "increase"});
    expect(captured_row({{1.0, 0.0, 4.0, -0.1}}, 0.1), {"strain_1 = -0.1", "≥ 0"});
    expect(captured_row({{1.0, 0.0, 4.0, 0.0}}, -0.1), {"strain_width = -0.1", "> 0"});
    expect(captured_row({{1.0, 0.0, 4.0, 0.0}}, 0.0), {"strain_width = 0"});
    expect(captured_row({{1.0, 0.0, 4.0, 0.0}, {2.0, -1.0, 4.0, 0.1}}, 0.1),
           {"example 2", "c01_2 = -1", "c01 = -1 must be ≥ 0"});
    expect(captured_row({{1.0, 0.0, 4.0, 0.0}, {2.0, 0.0, -9.0, 0.1}}, 0.1), {"example 2", "kappa_2 = -9"});
    Row gap = captured_row({{1.0, 0.0, 4.0, 0.0}, {0.0, 0.0, 0.0, 0.0}, {2.0, 0.0, 4.0, 0.2}}, 0.1);
    expect(gap, {"example 3", "follows the absent example 2", "last"});
}

TEST(Captured, OnlyTheFirstExampleAndTheWidthMustBeGiven)
{
    const IsotropicMaterial<Captured> material;
    const auto names = material.parameter_names();
    for (std::size_t i = 0; i < names.size(); ++i) {
        const bool required = i < 4 || names[i] == "strain_width";
        EXPECT_EQ(material.parameter_default(i).has_value(), !required) << names[i];
        if (!required) {
            EXPECT_EQ(*material.parameter_default(i), 0.0) << names[i];
        }
    }
}

}  // namespace
}  // namespace sinew::materials
