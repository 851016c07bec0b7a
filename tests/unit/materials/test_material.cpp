// Properties every registered model must have, checked for each name of available_materials().

#include <sinew/materials/material.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

TEST(MaterialRegistry, ListsTheModelsInTheirStableOrder)
{
    const std::vector<std::string> expected{"linear",      "corotated",
                                            "stvk",        "neo_hookean",
                                            "neo_hookean_isochoric",
                                            "stable_neo_hookean",
                                            "mooney_rivlin", "ogden",
                                            "fung",        "holzapfel_gasser_ogden",
                                            "captured"};
    EXPECT_EQ(available_materials(), expected);
}

TEST(MaterialRegistry, UnknownNameThrowsListingTheAvailableNames)
{
    try {
        (void)make_material("blatz_ko");
        FAIL() << "expected sinew::Error";
    } catch (const Error& error) {
        const std::string message = error.what();
        EXPECT_NE(message.find("blatz_ko"), std::string::npos) << message;
        for (const std::string& name : available_materials())
            EXPECT_NE(message.find(name), std::string::npos) << name << " missing: " << message;
    }
}

TEST(MaterialRegistry, OnlyTheModelsWithALogBarrierRejectInversion)
{
    std::set<std::string> rejecting;
    for (const std::string& name : available_materials()) {
        if (!make_material(name)->tolerates_inversion()) rejecting.insert(name);
    }
    EXPECT_EQ(rejecting, (std::set<std::string>{"neo_hookean", "neo_hookean_isochoric",
                                                "mooney_rivlin", "ogden", "fung",
                                                "holzapfel_gasser_ogden", "captured"}));
}

TEST(MaterialRegistry, SinglePointCallsCheckTheRowLength)
{
    const auto material = make_material("neo_hookean");
    const std::vector<double> short_row{1.0};
    EXPECT_THROW((void)material->psi(Mat3::Identity(), short_row), Error);
    EXPECT_THROW((void)material->P(Mat3::Identity(), short_row), Error);
    EXPECT_THROW((void)material->d2psi_dF2(Mat3::Identity(), short_row), Error);
}

class EveryMaterial : public ::testing::TestWithParam<std::string> {
protected:
    void SetUp() override { m_material = make_material(GetParam()); }
    const Material& material() const { return *m_material; }
    std::vector<Sample> samples() const
    {
        return sample_deformations(m_material->tolerates_inversion());
    }

private:
    std::unique_ptr<Material> m_material;
};

TEST_P(EveryMaterial, DescribesItself)
{
    EXPECT_EQ(material().name(), GetParam());
    EXPECT_NE(material().description().find("ψ ="), std::string_view::npos)
        << material().description();
    EXPECT_EQ(material().description().find('\n'), std::string_view::npos);
    EXPECT_GE(material().num_parameters(), 2u);
    EXPECT_EQ(material().parameters_from_lame(1.0, 2.0).size(), material().num_parameters());
}

TEST_P(EveryMaterial, SamplesCoverNearInvertedDeformations)
{
    // The FD tests below are only as good as their samples: make sure both kinds are there.
    int small_positive_J = 0;
    int negative_J = 0;
    for (const Sample& s : samples()) {
        const double J = s.F.determinant();
        if (s.near_inverted && J > 0.0 && J < 0.2) ++small_positive_J;
        if (J < 0.0) ++negative_J;
    }
    EXPECT_GE(small_positive_J, 10);
    if (material().tolerates_inversion()) {
        EXPECT_GE(negative_J, 10);
    } else {
        EXPECT_EQ(negative_J, 0);
    }
}

TEST_P(EveryMaterial, StressMatchesFiniteDifferencesOfEnergy)
{
    for (const Sample& s : samples()) {
        const std::vector<double> row = sample_row(material(), s.seed);
        EXPECT_LE(P_error(material(), s.F, row), FD_TOLERANCE)
            << "seed " << s.seed << "\n" << describe_input(s.F, row);
    }
}

TEST_P(EveryMaterial, HessianMatchesFiniteDifferencesOfStress)
{
    for (const Sample& s : samples()) {
        const std::vector<double> row = sample_row(material(), s.seed);
        EXPECT_LE(hessian_error(material(), s.F, row), FD_TOLERANCE)
            << "seed " << s.seed << "\n" << describe_input(s.F, row);
    }
}

TEST_P(EveryMaterial, RestShapeIsStressFreeAndEnergyFree)
{
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const std::vector<double> row = sample_row(material(), seed);
        const Mat3 P = material().P(Mat3::Identity(), row);
        EXPECT_LE(P.norm(), 1e-12 * row[0]) << describe(P) << "\n"
                                             << describe_input(Mat3::Identity(), row);
        if (material().normalized_at_rest()) {
            EXPECT_NEAR(material().psi(Mat3::Identity(), row), 0.0, 1e-12 * row[0]);
        }
    }
}

TEST_P(EveryMaterial, RotationInvarianceHoldsExceptForLinearElasticity)
{
    // ψ(QF) = ψ(F) and P(QF) = Q P(F) for rotations Q. Linear elasticity is the one model that
    // is not frame-indifferent; checking that it fails shows the comparison can fail.
    int violations = 0;
    for (const Sample& s : samples()) {
        const std::vector<double> row = sample_row(material(), s.seed);
        const Mat3 Q = random_rotation(1000 + s.seed);
        const double psi = material().psi(s.F, row);
        const double psi_rotated = material().psi(Q * s.F, row);
        const Mat3 QP = Q * material().P(s.F, row);
        const Mat3 P_rotated = material().P(Q * s.F, row);
        const bool same = std::abs(psi_rotated - psi) <= 1e-10 * std::max(1.0, std::abs(psi)) &&
                          relative_error(P_rotated, QP) <= 1e-10;
        if (material().name() != "linear") {
            EXPECT_TRUE(same) << "psi(F) = " << psi << ", psi(QF) = " << psi_rotated
                              << "\nP error " << relative_error(P_rotated, QP) << "\nQ =\n"
                              << describe(Q) << "\n" << describe_input(s.F, row);
        }
        if (!same) ++violations;
    }
    if (material().name() == "linear") {
        EXPECT_EQ(violations, int(samples().size()));
    }
}

TEST_P(EveryMaterial, HessianIsSymmetric)
{
    for (const Sample& s : samples()) {
        const std::vector<double> row = sample_row(material(), s.seed);
        const Mat9 H = material().d2psi_dF2(s.F, row);
        EXPECT_LE((H - H.transpose()).norm(), 1e-12 * H.norm()) << describe_input(s.F, row);
    }
}

TEST_P(EveryMaterial, ClampedHessianIsPositiveSemiDefinite)
{
    int indefinite = 0;
    for (const Sample& s : samples()) {
        const std::vector<double> row = sample_row(material(), s.seed);
        const Mat9 H = material().d2psi_dF2(s.F, row);
        const Mat9 H_clamped = material().d2psi_dF2(s.F, row, PsdProjection::CLAMP);
        const Eigen::SelfAdjointEigenSolver<Mat9> exact(H);
        const Eigen::SelfAdjointEigenSolver<Mat9> clamped(H_clamped);
        EXPECT_GE(clamped.eigenvalues().minCoeff(), -1e-9 * H.norm())
            << describe_input(s.F, row);
        if (exact.eigenvalues().minCoeff() < -1e-9 * H.norm()) {
            ++indefinite;
        } else {
            EXPECT_LE(relative_error(H_clamped, H), 1e-12) << describe_input(s.F, row);
        }
    }
    // Linear elasticity has a constant PSD Hessian; the others must exercise the projection.
    if (material().name() != "linear") {
        EXPECT_GT(indefinite, 0);
    }
}

TEST_P(EveryMaterial, ClampedHessianAtRestIsTheExactOne)
{
    const std::vector<double> row = sample_row(material(), 3);
    const Mat9 H = material().d2psi_dF2(Mat3::Identity(), row);
    EXPECT_LE(relative_error(material().d2psi_dF2(Mat3::Identity(), row, PsdProjection::CLAMP), H),
              1e-12);
    EXPECT_LE(relative_error(material().d2psi_dF2(Mat3::Identity(), row, PsdProjection::ABS), H),
              1e-12);
}

TEST_P(EveryMaterial, SmallStrainLimitIsLinearElasticityWithItsModuli)
{
    for (unsigned seed = 1; seed <= 5; ++seed) {
        const std::vector<double> row = sample_row(material(), seed);
        const SmallStrainModuli moduli = material().small_strain_moduli(row.data());
        const Mat9 C = linear_elasticity_tensor(moduli.shear, moduli.bulk);
        const Mat9 H = material().d2psi_dF2(Mat3::Identity(), row);
        EXPECT_LE(relative_error(H, C), 1e-12)
            << "G = " << moduli.shear << ", K = " << moduli.bulk << "\nH(I) =\n"
            << describe(H) << "\nC =\n" << describe(C) << "\n"
            << describe_input(Mat3::Identity(), row);
    }
}

TEST_P(EveryMaterial, LameMappingGivesTheLameModuli)
{
    // Every model matches linear elasticity with (μ, λ): G = μ, K = λ + 2μ/3. The documented
    // exception is the course form of neo_hookean_isochoric, whose D = λ/2 gives K = λ.
    const double mu = 1.7;
    const double lambda = 6.1;
    const std::vector<double> row = material().parameters_from_lame(mu, lambda);
    const SmallStrainModuli moduli = material().small_strain_moduli(row.data());
    EXPECT_NEAR(moduli.shear, mu, 1e-14 * mu);
    const double expected_bulk =
        material().name() == "neo_hookean_isochoric" ? lambda : lambda + 2.0 * mu / 3.0;
    EXPECT_NEAR(moduli.bulk, expected_bulk, 1e-14 * expected_bulk);
}

TEST_P(EveryMaterial, InvertedDeformationIsInfiniteExactlyWhenNotTolerated)
{
    const std::vector<double> row = sample_row(material(), 1);
    const Mat3 reflected = Vec3(1.1, 0.9, -0.2).asDiagonal();
    const Mat3 flat = Vec3(1.0, 1.0, 0.0).asDiagonal();
    for (const Mat3& F : {reflected, flat, Mat3(random_deformation_gradient(103, 0.3, true))}) {
        if (F.determinant() > 0.0) continue;
        const double psi = material().psi(F, row);
        if (material().tolerates_inversion()) {
            EXPECT_TRUE(std::isfinite(psi)) << psi;
        } else {
            EXPECT_EQ(psi, std::numeric_limits<double>::infinity());
        }
        // Stress and Hessian need not mean anything there, but must be NaN-free.
        EXPECT_TRUE(material().P(F, row).allFinite()) << describe_input(F, row);
        EXPECT_TRUE(material().d2psi_dF2(F, row, PsdProjection::CLAMP).allFinite())
            << describe_input(F, row);
    }
}

TEST_P(EveryMaterial, CheckParametersAcceptsLameRowsAndNamesTheBadParameter)
{
    const auto names = material().parameter_names();
    EXPECT_EQ(material().check_parameters(material().parameters_from_lame(1e5, 4e5).data()), "");
    EXPECT_EQ(material().check_parameters(sample_row(material(), 7).data()), "");
    // Auxetic (λ < 0) rows are admissible exactly when their small-strain bulk modulus is
    // positive; with the course mapping of neo_hookean_isochoric that needs λ > 0.
    const std::vector<double> auxetic = material().parameters_from_lame(1e5, -5e4);
    EXPECT_EQ(material().check_parameters(auxetic.data()).empty(),
              material().small_strain_moduli(auxetic.data()).bulk > 0.0)
        << material().check_parameters(auxetic.data());

    const std::vector<double> row = material().parameters_from_lame(1e5, 4e5);
    const auto expect_problem = [&](const std::vector<double>& bad, std::string_view parameter) {
        const std::string problem = material().check_parameters(bad.data());
        EXPECT_NE(problem.find(parameter), std::string::npos)
            << "row " << describe_input(Mat3::Identity(), bad) << ": '" << problem << "'";
    };
    // A non-finite entry anywhere is named.
    for (std::size_t i = 0; i < row.size(); ++i) {
        std::vector<double> bad = row;
        bad[i] = std::nan("");
        expect_problem(bad, names[i]);
        bad[i] = std::numeric_limits<double>::infinity();
        expect_problem(bad, names[i]);
    }
    // Negative or zero shear and negative bulk moduli through the Lamé mapping.
    EXPECT_NE(material().check_parameters(material().parameters_from_lame(-1e5, 4e5).data()), "");
    EXPECT_NE(material().check_parameters(material().parameters_from_lame(0.0, 4e5).data()), "");
    EXPECT_NE(material().check_parameters(material().parameters_from_lame(1e5, -2e5).data()), "");
    // The first parameter (a shear-like modulus in every model) made negative: named, with
    // its value.
    std::vector<double> negative = row;
    negative[0] = -3.5;
    expect_problem(negative, names[0]);
    expect_problem(negative, "-3.5");
    if (row.size() == 2) {
        expect_problem(material().parameters_from_lame(1e5, -2e5), names[1]);  // negative bulk
    }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryMaterial, ::testing::ValuesIn(available_materials()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                             return param_info.param;
                         });

}  // namespace
}  // namespace sinew::materials
