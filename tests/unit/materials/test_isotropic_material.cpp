// The batched evaluate() of IsotropicMaterial, for every registered model.

#include <sinew/materials/isotropic_material.hpp>

#include <vector>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/neo_hookean.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

constexpr std::size_t N = 9;

struct BatchInput {
    std::vector<Mat3> F;
    std::vector<double> parameters;  // N × 2, row-major, a different row per element
};

BatchInput heterogeneous_batch(const Material& material)
{
    BatchInput input;
    for (unsigned e = 0; e < N; ++e) {
        input.F.push_back(random_deformation_gradient(200 + e, 0.25, e % 3 == 2));
        if (!material.tolerates_inversion() && input.F.back().determinant() <= 0.0)
            input.F.back() = random_deformation_gradient(300 + e, 0.25, false);
        const std::vector<double> row = sample_row(material, e + 1);
        input.parameters.insert(input.parameters.end(), row.begin(), row.end());
    }
    return input;
}

class EveryMaterialBatch : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryMaterialBatch, HeterogeneousRowsEqualSinglePointCalls)
{
    const auto material = make_material(GetParam());
    const BatchInput input = heterogeneous_batch(*material);
    const std::size_t np = material->num_parameters();
    for (PsdProjection projection : {PsdProjection::NONE, PsdProjection::CLAMP}) {
        std::vector<double> psi(N);
        std::vector<Mat3> P(N);
        std::vector<Mat9> H(N);
        material->evaluate({.F = input.F,
                            .parameters = input.parameters.data(),
                            .psi = psi,
                            .P = P,
                            .d2psi_dF2 = H,
                            .projection = projection});
        for (std::size_t e = 0; e < N; ++e) {
            const std::span<const double> row(input.parameters.data() + e * np, np);
            SCOPED_TRACE("element " + std::to_string(e) + "\n" + describe_input(input.F[e], row));
            EXPECT_EQ(psi[e], material->psi(input.F[e], row));
            EXPECT_EQ(P[e], material->P(input.F[e], row));
            EXPECT_EQ(H[e], material->d2psi_dF2(input.F[e], row, projection));
        }
    }
    // The rows really differ: element 0 with element 1's row gives another stress.
    const std::span<const double> row1(input.parameters.data() + np, np);
    std::vector<Mat3> P0(1);
    material->evaluate({.F = {input.F.data(), 1}, .parameters = input.parameters.data(), .P = P0});
    EXPECT_GT((P0[0] - material->P(input.F[0], row1)).norm(), 1e-6 * P0[0].norm());
}

TEST_P(EveryMaterialBatch, OnlyRequestedOutputsAreWritten)
{
    const auto material = make_material(GetParam());
    const BatchInput input = heterogeneous_batch(*material);
    const Mat3 P_sentinel = Mat3::Constant(42.0);
    const Mat9 H_sentinel = Mat9::Constant(-7.0);
    std::vector<double> psi(N, -1.0);
    std::vector<Mat3> P(N, P_sentinel);
    std::vector<Mat9> H(N, H_sentinel);
    // Empty spans that still point at storage: "requested" means non-empty, not non-null.
    material->evaluate({.F = input.F,
                        .parameters = input.parameters.data(),
                        .psi = psi,
                        .P = {P.data(), 0},
                        .d2psi_dF2 = {H.data(), 0},
                        .projection = PsdProjection::CLAMP});
    for (std::size_t e = 0; e < N; ++e) {
        EXPECT_EQ(P[e], P_sentinel);
        EXPECT_EQ(H[e], H_sentinel);
        const std::size_t k = material->num_parameters();
        const std::span<const double> row(input.parameters.data() + e * k, k);
        EXPECT_EQ(psi[e], material->psi(input.F[e], row));
    }
    // Only the Hessian: ψ and P stay as they were.
    std::fill(psi.begin(), psi.end(), -1.0);
    material->evaluate({.F = input.F,
                        .parameters = input.parameters.data(),
                        .psi = {psi.data(), 0},
                        .P = {P.data(), 0},
                        .d2psi_dF2 = H});
    for (std::size_t e = 0; e < N; ++e) {
        EXPECT_EQ(psi[e], -1.0);
        EXPECT_EQ(P[e], P_sentinel);
        EXPECT_NE(H[e], H_sentinel);
    }
}

TEST_P(EveryMaterialBatch, WrongOutputSizeThrows)
{
    const auto material = make_material(GetParam());
    const BatchInput input = heterogeneous_batch(*material);
    std::vector<double> psi(N - 1);
    std::vector<Mat3> P(N + 1);
    EXPECT_THROW(material->evaluate(
                     {.F = input.F, .parameters = input.parameters.data(), .psi = psi}),
                 Error);
    EXPECT_THROW(
        material->evaluate({.F = input.F, .parameters = input.parameters.data(), .P = P}), Error);
    EXPECT_THROW(material->evaluate({.F = input.F, .parameters = nullptr, .P = {P.data(), N}}),
                 Error);
    // An empty batch is fine, and so is one that requests nothing.
    material->evaluate({});
    material->evaluate({.F = input.F, .parameters = input.parameters.data()});
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMaterialBatch, ::testing::ValuesIn(available_materials()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                             return param_info.param;
                         });

// A model with one deliberate sign error in P and one in ∂²ψ/∂F²: the FD checks of
// test_material.cpp must catch both, or they could not catch a real one.
struct NeoHookeanWithSignErrors : NeoHookean {
    static void evaluate(const Mat3& F, const double* p, double* psi, Mat3* P, Mat9* H)
    {
        NeoHookean::evaluate(F, p, psi, P, H);
        const double mu = p[0];
        const double lambda = p[1];
        const double J = F.determinant();
        if (J <= 0.0) return;
        const Mat3 G = cofactor(F);
        const double psi_J = (lambda * std::log(J) - mu) / J;
        if (P != nullptr) *P -= 2.0 * psi_J * G;           // ψ_J cof(F) with the wrong sign
        if (H != nullptr) *H -= 2.0 * psi_J * d2J_dF2(F);  // ψ_J ∂²J/∂F² with the wrong sign
    }
};

TEST(FiniteDifferenceChecks, CatchAWrongSign)
{
    const IsotropicMaterial<NeoHookeanWithSignErrors> broken;
    const IsotropicMaterial<NeoHookean> correct;
    const std::vector<double> row{1.3, 4.2};
    for (const Sample& s : sample_deformations(false)) {
        SCOPED_TRACE(describe_input(s.F, row));
        EXPECT_LE(P_error(correct, s.F, row), FD_TOLERANCE);
        EXPECT_GT(P_error(broken, s.F, row), 100 * FD_TOLERANCE);
        EXPECT_GT(hessian_error(broken, s.F, row), 100 * FD_TOLERANCE);
    }
}

}  // namespace
}  // namespace sinew::materials
