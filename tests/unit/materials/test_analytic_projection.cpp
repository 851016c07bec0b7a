// The analytic PSD projection of ∂²ψ/∂F² (singular_value_eigensystem.hpp) against the numeric
// eigen-clamp project_psd(), and the closed-form eigensystem against the exact Hessian, for
// every registered model that has one.

#include <sinew/materials/isotropic_material.hpp>
#include <sinew/materials/material.hpp>
#include <sinew/materials/singular_value_eigensystem.hpp>
#include <sinew/materials/st_venant_kirchhoff.hpp>
#include <sinew/materials/stable_neo_hookean.hpp>

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <set>
#include <string>
#include <vector>

#include "unit/materials/material_checks.hpp"

namespace sinew::materials {
namespace {

using namespace sinew::materials::testing;

// Analytic and numeric results agree to round-off (~1e-14); this leaves room for the
// ill-conditioned samples (σ_x + σ_y near 0 for corotated) and still catches any wrong formula.
constexpr double TOLERANCE = 1e-9;

// ‖a − b‖ relative to the unprojected Hessian H as well as to a and b: the numeric eigensolver
// is accurate to ε‖H‖ only, which is all the comparison can ask where a projection drops a
// mode much larger than what remains (e.g. a negative-definite H clamps to 0).
double relative_to_hessian(const Mat9& a, const Mat9& b, const Mat9& H)
{
    return (a - b).norm() / std::max({a.norm(), b.norm(), H.norm(), 1e-300});
}

struct Case {
    std::string label;
    unsigned seed;  // also picks the parameter row
    Mat3 F;
};

Mat3 with_singular_values(const Vec3& sigma, unsigned seed)
{
    return random_rotation(seed) * sigma.asDiagonal() * random_rotation(seed + 500).transpose();
}

// Random, strongly strained, near-inverted (and inverted, if the model allows) F; F = I, a
// rotation, repeated and nearly repeated singular values, and pairs with σ_x + σ_y ≈ 0.
std::vector<Case> projection_cases(bool tolerates_inversion)
{
    std::vector<Case> cases;
    const auto add = [&](std::string label, unsigned seed, const Mat3& F) {
        if (F.determinant() > 0.0 || tolerates_inversion) cases.push_back({label, seed, F});
    };
    for (unsigned seed = 1; seed <= 15; ++seed)
        add("random", seed, random_deformation_gradient(seed, 0.3));
    for (unsigned seed = 51; seed <= 60; ++seed)
        add("strongly strained", seed, random_deformation_gradient(seed, 0.8));
    for (unsigned seed = 101; seed <= 120; ++seed)
        add("near-inverted", seed, random_deformation_gradient(seed, 0.3, true));
    add("identity", 7, Mat3::Identity());
    add("rotation", 8, random_rotation(8));
    const std::vector<Vec3> repeated{
        {1.2, 1.2, 0.7}, {1.3, 0.6, 0.6},         {0.8, 0.8, 0.8},        {1.5, 1.5, 1.5},
        {0.4, 0.4, 0.4}, {1.1, 1.1, 1.1 + 1e-13}, {0.9, 0.9 + 1e-9, 1.4}, {0.3, 0.3, 0.05}};
    for (std::size_t i = 0; i < repeated.size(); ++i)
        add("repeated singular values", 20 + unsigned(i),
            with_singular_values(repeated[i], 20 + i));
    const std::vector<Vec3> inverted{
        {1.2, 1.2, -0.7}, {0.9, 0.5, -0.5 + 1e-7}, {1.1, 0.4, -0.4}, {0.7, 0.7, -0.7}};
    for (std::size_t i = 0; i < inverted.size(); ++i)
        add("inverted, repeated |σ|", 40 + unsigned(i), with_singular_values(inverted[i], 40 + i));
    return cases;
}

struct Errors {
    double orthonormality;  // ‖QᵀQ − I‖
    double reconstruction;  // Q diag(λ) Qᵀ against the exact ∂²ψ/∂F²
    double clamp;           // analytic against numeric CLAMP projection
    double abs;             // analytic against numeric ABS projection
    bool finite;            // no NaN or ∞ in the eigensystem or the projections
    bool indefinite;        // the exact Hessian has a negative eigenvalue
};

Errors projection_errors(const Material& material, const Mat3& F, const std::vector<double>& row)
{
    const Mat9 H = material.d2psi_dF2(F, row);
    const HessianEigensystem eigensystem = *material.hessian_eigensystem(F, row.data());
    const Mat9& Q = eigensystem.eigenvectors;
    Errors errors;
    errors.orthonormality = (Q.transpose() * Q - Mat9::Identity()).norm();
    errors.reconstruction =
        relative_error(Q * eigensystem.eigenvalues.asDiagonal() * Q.transpose(), H);
    errors.finite = eigensystem.eigenvalues.allFinite() && Q.allFinite();
    errors.indefinite = eigensystem.eigenvalues.minCoeff() < 0.0;
    for (PsdProjection how : {PsdProjection::CLAMP, PsdProjection::ABS}) {
        Mat9 numeric = H;
        project_psd(numeric, how);
        const Mat9 analytic = material.d2psi_dF2(F, row, how);
        errors.finite = errors.finite && analytic.allFinite();
        (how == PsdProjection::CLAMP ? errors.clamp : errors.abs) =
            relative_to_hessian(analytic, numeric, H);
    }
    return errors;
}

// Linear elasticity needs none (its Hessian is constant); Mooney–Rivlin (II_C is not a function
// of (I_C, J)) and the anisotropic Holzapfel–Gasser–Ogden use the numeric eigen-clamp.
TEST(AnalyticProjection, ModelsWithAClosedFormEigensystemHaveOne)
{
    std::set<std::string> analytic;
    for (const std::string& name : available_materials()) {
        const auto material = make_material(name);
        const std::vector<double> row = sample_row(*material, 1);
        const bool has_eigensystem =
            material->hessian_eigensystem(Mat3::Identity(), row.data()).has_value();
        EXPECT_EQ(has_eigensystem, material->has_analytic_projection()) << name;
        if (material->has_analytic_projection()) analytic.insert(name);
    }
    EXPECT_EQ(analytic, (std::set<std::string>{"corotated", "stvk", "neo_hookean",
                                               "neo_hookean_isochoric", "stable_neo_hookean",
                                               "ogden", "fung"}));
}

class EveryAnalyticMaterial : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryAnalyticMaterial, EigensystemIsExactAndProjectionEqualsTheNumericOne)
{
    const auto material = make_material(GetParam());
    if (!material->has_analytic_projection()) GTEST_SKIP() << "numeric projection only";
    const std::vector<Case> cases = projection_cases(material->tolerates_inversion());
    ASSERT_GE(cases.size(), 30u);
    int indefinite = 0;
    for (const Case& c : cases) {
        const std::vector<double> row = sample_row(*material, c.seed);
        const Errors errors = projection_errors(*material, c.F, row);
        SCOPED_TRACE(c.label + ", seed " + std::to_string(c.seed) + "\n" +
                     describe_input(c.F, row));
        EXPECT_TRUE(errors.finite);
        EXPECT_LE(errors.orthonormality, 1e-12);
        EXPECT_LE(errors.reconstruction, TOLERANCE);
        EXPECT_LE(errors.clamp, TOLERANCE);
        EXPECT_LE(errors.abs, TOLERANCE);
        if (errors.indefinite) ++indefinite;
    }
    // The comparison means something only where there is something to project.
    EXPECT_GE(indefinite, 10);
}

TEST_P(EveryAnalyticMaterial, PsdHessianIsLeftBitForBitUnchanged)
{
    const auto material = make_material(GetParam());
    if (!material->has_analytic_projection()) GTEST_SKIP() << "numeric projection only";
    for (const Case& c : projection_cases(material->tolerates_inversion())) {
        const std::vector<double> row = sample_row(*material, c.seed);
        const HessianEigensystem eigensystem = *material->hessian_eigensystem(c.F, row.data());
        if (eigensystem.eigenvalues.minCoeff() < 0.0) continue;
        const Mat9 H = material->d2psi_dF2(c.F, row);
        EXPECT_EQ(material->d2psi_dF2(c.F, row, PsdProjection::CLAMP), H) << c.label;
        EXPECT_EQ(material->d2psi_dF2(c.F, row, PsdProjection::ABS), H) << c.label;
    }
}

TEST_P(EveryAnalyticMaterial, RebuiltHessianIsExactlySymmetric)
{
    const auto material = make_material(GetParam());
    if (!material->has_analytic_projection()) GTEST_SKIP() << "numeric projection only";
    for (const Case& c : projection_cases(material->tolerates_inversion())) {
        const std::vector<double> row = sample_row(*material, c.seed);
        const HessianEigensystem eigensystem = *material->hessian_eigensystem(c.F, row.data());
        if (eigensystem.eigenvalues.minCoeff() >= 0.0) continue;  // kept as it was
        for (PsdProjection how : {PsdProjection::CLAMP, PsdProjection::ABS}) {
            const Mat9 H = material->d2psi_dF2(c.F, row, how);
            EXPECT_EQ(H, H.transpose()) << c.label << "\n" << describe_input(c.F, row);
        }
    }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryAnalyticMaterial,
                         ::testing::ValuesIn(available_materials()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                             return param_info.param;
                         });

// A model whose eigensystem has one wrong twist eigenvalue, and whose projection uses it: the
// checks above must catch both, or they could not catch a real mistake.
struct StVenantKirchhoffWithWrongTwist : StVenantKirchhoff {
    static SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const double* p)
    {
        SingularValueSpectrum spectrum = StVenantKirchhoff::singular_value_spectrum(sigma, p);
        spectrum.twist[2] += 0.01 * (std::abs(spectrum.twist[2]) + p[0]);
        return spectrum;
    }
    static void project_hessian(const Mat3& F, const double* p, Mat9& H, PsdProjection how)
    {
        project_isotropic_hessian<StVenantKirchhoffWithWrongTwist>(F, p, H, how);
    }
};

TEST(AnalyticProjectionChecks, CatchAWrongEigenvalue)
{
    const IsotropicMaterial<StVenantKirchhoffWithWrongTwist> broken;
    int caught_in_projection = 0;
    for (const Case& c : projection_cases(true)) {
        const std::vector<double> row = sample_row(broken, c.seed);
        const Errors errors = projection_errors(broken, c.F, row);
        EXPECT_GT(errors.reconstruction, 100 * TOLERANCE) << c.label;
        if (errors.clamp > 100 * TOLERANCE) ++caught_in_projection;
    }
    EXPECT_GT(caught_in_projection, 0);
}

// Ψ's gradient in σ for the two models used below, from their own formulas.
Vec3 stvk_dpsi_dsigma(const Vec3& sigma, const double* p)
{
    const Vec3 sigma2 = sigma.cwiseAbs2();
    const double tr_E = 0.5 * (sigma2.sum() - 3.0);
    const Vec3 s = p[0] * (sigma2 - Vec3::Ones()) + Vec3::Constant(p[1] * tr_E);
    return sigma.cwiseProduct(s);
}

Vec3 stable_neo_hookean_dpsi_dsigma(const Vec3& sigma, const double* p)
{
    const InvariantDerivatives d =
        StableNeoHookean::invariant_derivatives(sigma.squaredNorm(), sigma.prod(), p);
    const Vec3 dJ_dsigma(sigma[1] * sigma[2], sigma[0] * sigma[2], sigma[0] * sigma[1]);
    return 2.0 * d.psi_I * sigma + d.psi_J * dJ_dsigma;
}

TEST(SingularValueSpectrum, GuardedDividedDifferencesMatchTheFactoredForms)
{
    // Pairs equal, a round-off apart, inside and outside the guard's width, and (for the
    // twist) σ_x + σ_y at and near zero: the generic divided differences must stay finite and
    // agree with the models' exact, hand-divided twist and flip eigenvalues.
    const std::vector<Vec3> sigmas{
        {1.3, 0.8, 0.6},          {1.1, 1.1, 0.7},         {1.1, 1.1 + 1e-15, 0.7},
        {0.9, 0.9 + 1e-12, 1.4},  {0.9, 0.9 + 1e-8, 1.4},  {0.9, 0.9 + 1e-5, 1.4},
        {0.9, 0.9 + 1e-3, 1.4},   {1.0, 1.0, 1.0},         {1.2, 0.5, -0.5},
        {1.2, 0.5, -0.5 + 1e-11}, {1.2, 0.5, -0.5 + 1e-6}, {0.7, 0.7, -0.7},
        {0.0, 0.0, 0.0},          {0.6, 0.0, 0.0}};
    const std::vector<double> stvk_row{1.3, 4.1};
    const std::array<double, 2> snh_row = StableNeoHookean::parameters_from_lame(1.3, 4.1);
    for (const Vec3& sigma : sigmas) {
        SCOPED_TRACE(describe(sigma.transpose()));
        const SingularValueSpectrum stvk =
            StVenantKirchhoff::singular_value_spectrum(sigma, stvk_row.data());
        const SingularValueSpectrum snh =
            StableNeoHookean::singular_value_spectrum(sigma, snh_row.data());
        const SingularValueSpectrum stvk_generic =
            singular_value_spectrum(sigma, stvk_dpsi_dsigma(sigma, stvk_row.data()), stvk.scaling);
        const SingularValueSpectrum snh_generic = singular_value_spectrum(
            sigma, stable_neo_hookean_dpsi_dsigma(sigma, snh_row.data()), snh.scaling);
        for (const auto& [exact, generic] : {std::pair{stvk, stvk_generic}, {snh, snh_generic}}) {
            ASSERT_TRUE(generic.twist.allFinite() && generic.flip.allFinite());
            // Relative to the spectrum's scale: an eigenvalue may itself be near zero.
            const double scale = exact.scaling.norm() + exact.twist.norm() + exact.flip.norm();
            EXPECT_LE((generic.twist - exact.twist).norm(), TOLERANCE * scale)
                << generic.twist.transpose() << " vs " << exact.twist.transpose();
            EXPECT_LE((generic.flip - exact.flip).norm(), TOLERANCE * scale)
                << generic.flip.transpose() << " vs " << exact.flip.transpose();
        }
    }
}

}  // namespace
}  // namespace sinew::materials
