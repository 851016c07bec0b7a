// Material fitting end to end: synthetic probe measurements of a block with a stiff spherical
// inclusion, the exact Jacobian of the simulate-and-compare pipeline against central
// differences, and per-region fits that recover both Young's moduli from noisy markers.

#include <sinew/common/error.hpp>
#include <sinew/fitting/capture_synth.hpp>
#include <sinew/fitting/fit.hpp>
#include <sinew/fitting/probe_problem.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <cstdio>
#include <fstream>

#include "support/finite_difference.hpp"
#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "support/scene_fixture.hpp"

namespace sinew::testing {
namespace {

constexpr double E_MATRIX = 2e4;
constexpr double E_INCLUSION = 1e5;  // 5× stiffer

/// A 10 cm block held at its base with a stiff ball (radius 3 cm) in its upper half; the fit
/// scene has the same two materials with one initial guess.
std::string block_scene(double E_matrix, double E_inclusion, int cells = 6, double nu = 0.4)
{
    const std::string c = std::to_string(cells);
    const std::string poisson = std::to_string(nu);
    return R"({
      "mesh": {"box": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1], "cells": [)" + c + ", " + c + ", " + c + R"(]}},
      "materials": [
        {"model": "neo_hookean", "youngs_modulus": )" + std::to_string(E_matrix) + R"(, "poisson_ratio": )" + poisson + R"(},
        {"model": "neo_hookean", "youngs_modulus": )" + std::to_string(E_inclusion) + R"(, "poisson_ratio": )" + poisson + R"(,
         "select": {"sphere": {"center": [0.05, 0.06, 0.05], "radius": 0.03}}}
      ],
      "fixed": [{"select": {"side": "y_min"}}],
      "loads": {"gravity": [0, 0, 0]}
    })";
}

fitting::MeasurementSet capture(const std::string& name, int measurements, int markers, double noise, int cells = 6,
                                std::uint64_t seed = 7, double nu = 0.4)
{
    fitting::CaptureOptions options;
    options.measurements = measurements;
    options.markers = markers;
    options.noise = noise;
    options.seed = seed;
    const std::filesystem::path dir = temp_dir(name);
    fitting::capture_synth(scene_from_text(block_scene(E_MATRIX, E_INCLUSION, cells, nu)), options, dir);
    // Read back: the fit sees exactly what the files hold.
    return fitting::read_measurements(dir / "measurements.json");
}

TEST(Fitting, JacobianMatchesCentralDifferencesOfTheWholePipeline)
{
    fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4)), capture("fit_jacobian", 2, 15, 0.01),
                                  fitting::Grouping::PER_REGION);
    ASSERT_EQ(problem.num_parameters(), 2);
    const VecX theta = problem.initial_theta();
    const fitting::ProbeEvaluation at = problem.evaluate(theta, true);
    const MatX fd = fd_jacobian([&](const VecX& t) { return problem.evaluate(t, false).residuals; }, theta, 1e-4);
    const double error = relative_error(at.jacobian, fd);
    std::printf("measured: Jacobian vs central differences, relative error %.3g\n", error);
    // Measured: 2.2e-8 (the step's O(h²) error and the equilibrium tolerance 1e-11); 2.0e-8 for
    // the force probe below.
    EXPECT_LT(error, 1e-5) << "exact:\n" << describe(at.jacobian.topRows(6)) << "\ncentral differences:\n"
                           << describe(fd.topRows(6));
    // Each column on its own (the inclusion's column is the small one).
    for (int k = 0; k < 2; ++k) EXPECT_LT(relative_error(at.jacobian.col(k), fd.col(k)), 1e-5) << "column " << k;
    // The force rows (last of each measurement) are part of it: both measurements have one.
    EXPECT_EQ(at.residuals.size(), 3 * static_cast<Eigen::Index>(problem.measurements().measurements[0].markers.size() +
                                                                  problem.measurements().measurements[1].markers.size()) + 2);
}

// The same with the probe as a force BC (a measurement with a force and no displacement): the
// footprint is free and loaded, the markers alone are residuals.
TEST(Fitting, JacobianMatchesCentralDifferencesWithAForceProbe)
{
    fitting::MeasurementSet set = capture("fit_jacobian_force", 2, 15, 0.01);
    for (fitting::Measurement& m : set.measurements) m.displacement.reset();
    fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4)), std::move(set), fitting::Grouping::PER_REGION);
    const VecX theta = problem.initial_theta();
    const fitting::ProbeEvaluation at = problem.evaluate(theta, true);
    EXPECT_EQ(at.residuals.size(), 3 * static_cast<Eigen::Index>(problem.measurements().measurements[0].markers.size() +
                                                                  problem.measurements().measurements[1].markers.size()));
    const MatX fd = fd_jacobian([&](const VecX& t) { return problem.evaluate(t, false).residuals; }, theta, 1e-4);
    const double error = relative_error(at.jacobian, fd);
    std::printf("measured: force probe, Jacobian vs central differences, relative error %.3g\n", error);
    EXPECT_LT(error, 1e-5) << "exact:\n" << describe(at.jacobian.topRows(6)) << "\ncentral differences:\n"
                           << describe(fd.topRows(6));
}

TEST(Fitting, PerRegionFitRecoversBothModuliAtOnePercentNoise)
{
    fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4)), capture("fit_recover", 4, 40, 0.01),
                                  fitting::Grouping::PER_REGION);
    fitting::FitOptions options;
    options.leave_one_out = false;
    const fitting::FitResult result = fitting::fit(problem, options);
    ASSERT_TRUE(result.converged);
    const double matrix_error = std::abs(result.youngs_modulus[0] / E_MATRIX - 1);
    const double inclusion_error = std::abs(result.youngs_modulus[1] / E_INCLUSION - 1);
    std::printf("measured: E_matrix %.6g (error %.3g), E_inclusion %.6g (error %.3g), %d simulations, %.2f s\n",
                result.youngs_modulus[0], matrix_error, result.youngs_modulus[1], inclusion_error, result.simulations,
                result.wall_seconds);
    // Measured at 1 % noise (seed 7, 4 probes): matrix 0.05 %, inclusion 5.4 %. Over seeds 1–3
    // with 5 probes (examples/08_tissue_fit/README.md) the largest errors were 1.0 % and 13 %:
    // the tolerances are those, rounded up.
    EXPECT_LT(matrix_error, 0.02) << "E_matrix = " << result.youngs_modulus[0];
    EXPECT_LT(inclusion_error, 0.15) << "E_inclusion = " << result.youngs_modulus[1];
    // The Gauss–Newton σ covers the errors (within 3σ).
    EXPECT_LT(std::abs(result.youngs_modulus[0] - E_MATRIX), 3 * result.youngs_modulus_std[0]);
    EXPECT_LT(std::abs(result.youngs_modulus[1] - E_INCLUSION), 3 * result.youngs_modulus_std[1]);
    // The recovered map: the stiff group is the ball's tets.
    int stiff_in_ball = 0;
    const mesh::TetMesh& mesh = problem.mesh();
    for (int e = 0; e < mesh.T.rows(); ++e) {
        Vec3 c = Vec3::Zero();
        for (int a = 0; a < 4; ++a) c += mesh.X.row(mesh.T(e, a)).transpose() / 4;
        const bool in_ball = (c - Vec3(0.05, 0.06, 0.05)).norm() <= 0.03;
        const bool stiff = result.youngs_modulus[problem.group_of_element()[e]] > 3 * E_MATRIX;
        EXPECT_EQ(in_ball, stiff) << "tet " << e;
        stiff_in_ball += stiff && in_ball;
    }
    EXPECT_GT(stiff_in_ball, 20);
}

// Per-element: one θ per tet, the smoothness and prior rows appended; the Jacobian of the
// whole objective (the adjoint form here: more parameters than residuals per measurement)
// against central differences, at a θ that is not constant so the smoothness rows are not 0.
TEST(Fitting, PerElementObjectiveJacobianMatchesCentralDifferences)
{
    fitting::Parametrization parametrization;
    parametrization.grouping = fitting::Grouping::PER_ELEMENT;
    fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4, 3)), capture("fit_jacobian_elements", 2, 10, 0.01, 3),
                                  parametrization);
    ASSERT_EQ(problem.num_parameters(), 162);  // 3³ cubes of 6 tets
    fitting::FitOptions options;
    options.smoothness = 2.0;
    options.prior = 0.1;
    const std::unique_ptr<fitting::Regularizer> regularizer = fitting::make_regularizer(problem, options);
    ASSERT_TRUE(regularizer);
    VecX theta = problem.initial_theta();
    for (Eigen::Index k = 0; k < theta.size(); ++k) theta[k] += 0.2 * std::sin(1.7 * static_cast<double>(k));
    const fitting::FitObjective at = fitting::evaluate_objective(problem, regularizer.get(), theta, true);
    const MatX J = at.jacobian();
    ASSERT_EQ(J.rows(), at.data.residuals.size() + regularizer->num_residuals());
    // The adjoint form: one solve per residual row, fewer than the 162 parameters.
    EXPECT_EQ(at.data.back_solves, at.data.residuals.size());
    const MatX fd = fd_jacobian(
        [&](const VecX& t) { return fitting::evaluate_objective(problem, regularizer.get(), t, false).residuals; }, theta,
        1e-4);
    const double error = relative_error(J, fd);
    const double data_error = relative_error(J.topRows(at.data.residuals.size()), fd.topRows(at.data.residuals.size()));
    std::printf("measured: per-element objective Jacobian vs central differences, relative error %.3g (data rows %.3g)\n",
                error, data_error);
    // Measured: 7.9e-7 overall, 9.2e-7 on the data rows (the step's O(h²) error and the
    // equilibrium tolerance); the regularizer's rows are linear, exact to round-off.
    EXPECT_LT(error, 1e-5);
    EXPECT_LT(data_error, 1e-5) << "exact:\n" << describe(J.topLeftCorner(6, 6)) << "\ncentral differences:\n"
                                << describe(fd.topLeftCorner(6, 6));
    // The adjoint and forward forms agree: the same problem with one measurement and many
    // markers per parameter is a different path; check both give the data rows of this one by
    // comparing a single column against the per-region (forward) Jacobian of the whole body.
    fitting::ProbeProblem homogeneous(scene_from_text(block_scene(3e4, 3e4, 3)), capture("fit_jacobian_elements", 2, 10, 0.01, 3),
                                      fitting::Grouping::HOMOGENEOUS);
    const fitting::ProbeEvaluation whole = homogeneous.evaluate(homogeneous.initial_theta(), true);
    const fitting::ProbeEvaluation split = problem.evaluate(problem.initial_theta(), true);
    // d/dθ of a uniform change is the sum of the per-element columns.
    const VecX summed = split.jacobian.rowwise().sum();
    EXPECT_LT(relative_error(summed, whole.jacobian.col(0)), 1e-9);
}

// Per-element fit of the stiff inclusion at 1 % marker noise on a coarse block: the map puts
// the stiff tets where the ball is, inside stiffer than outside.
TEST(Fitting, PerElementFitPlacesTheInclusion)
{
    constexpr int CELLS = 5;  // 750 tets
    fitting::Parametrization parametrization;
    parametrization.grouping = fitting::Grouping::PER_ELEMENT;
    fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4, CELLS)),
                                  capture("fit_elements", 5, 40, 0.01, CELLS, 1), parametrization);
    fitting::FitOptions options;  // the default β, α
    options.leave_one_out = false;
    const fitting::FitResult result = fitting::fit(problem, options);
    const mesh::TetMesh& mesh = problem.mesh();
    const Vec3 centre(0.05, 0.06, 0.05);
    const int n = mesh.num_tets();
    std::vector<Vec3> centroid(static_cast<std::size_t>(n));
    for (int e = 0; e < n; ++e) {
        centroid[static_cast<std::size_t>(e)] = Vec3::Zero();
        for (int a = 0; a < 4; ++a) centroid[static_cast<std::size_t>(e)] += mesh.X.row(mesh.T(e, a)).transpose() / 4;
    }
    // The stiffest 10 % of the tets, their centroid weighted by log(E/median).
    std::vector<int> order(static_cast<std::size_t>(n));
    std::iota(order.begin(), order.end(), 0);
    const VecX& E = result.youngs_modulus;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return E[problem.group_of_element()[a]] > E[problem.group_of_element()[b]]; });
    const double median = E[problem.group_of_element()[order[static_cast<std::size_t>(n / 2)]]];
    Vec3 weighted = Vec3::Zero();
    double weights = 0;
    for (int i = 0; i < n / 10; ++i) {
        const int e = order[static_cast<std::size_t>(i)];
        const double w = std::log(E[problem.group_of_element()[e]] / median);
        weighted += w * centroid[static_cast<std::size_t>(e)];
        weights += w;
    }
    const double offset = (weighted / weights - centre).norm();
    double inside = 0, outside = 0;
    int n_inside = 0;
    for (int e = 0; e < n; ++e) {
        const double logE = std::log(E[problem.group_of_element()[e]]);
        if ((centroid[static_cast<std::size_t>(e)] - centre).norm() <= 0.03) {
            inside += logE;
            ++n_inside;
        } else {
            outside += logE;
        }
    }
    inside /= n_inside;
    outside /= n - n_inside;
    std::printf("measured: per-element fit, %d parameters (%.1f effective), %zu iterations, %d simulations, %d "
                "back-solves, %.2f s; stiff centroid %.4f m from the ball's centre; mean log E inside %.3f, outside "
                "%.3f (E ratio %.2f; true 5); E from %.4g to %.4g\n",
                problem.num_parameters(), result.effective_parameters, result.history.size() - 1, result.simulations,
                result.back_solves, result.wall_seconds, offset, inside, outside, std::exp(inside - outside),
                E.minCoeff(), E.maxCoeff());
    // Measured (seed 1, 5 probes, 40 markers, β = 1): the stiff centroid 2.9 mm from the centre,
    // log E inside − outside 1.09 (E ratio 3.0 against the true 5), 12 iterations, 5 s. The
    // tolerances: one cell (2 cm), and a contrast of 0.3 (E ratio 1.35).
    EXPECT_LT(offset, 0.02);
    EXPECT_GT(inside - outside, 0.3);
    // Gauss–Newton σ per element, finite and positive.
    EXPECT_TRUE((result.youngs_modulus_std.array() > 0).all());
    EXPECT_TRUE(result.youngs_modulus_std.allFinite());
}

// Poisson's ratio beside the moduli: its column of the Jacobian (∂g/∂ν from the gradients at
// unit μ and λ) against central differences, with per-region moduli.
TEST(Fitting, PoissonRatioSensitivityMatchesCentralDifferences)
{
    fitting::Parametrization parametrization;
    parametrization.poisson_ratio = true;
    fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4, 3, 0.35)),
                                  capture("fit_jacobian_nu", 2, 12, 0.01, 3, 7, 0.3), parametrization);
    ASSERT_EQ(problem.num_parameters(), 3);
    ASSERT_EQ(problem.poisson_parameter(), 2);
    const VecX theta = problem.initial_theta();
    EXPECT_DOUBLE_EQ(theta[2], 0.35);
    const fitting::ProbeEvaluation at = problem.evaluate(theta, true);
    const MatX fd = fd_jacobian([&](const VecX& t) { return problem.evaluate(t, false).residuals; }, theta, 1e-5);
    const double error = relative_error(at.jacobian.col(2), fd.col(2));
    std::printf("measured: Poisson's ratio column vs central differences, relative error %.3g (whole %.3g)\n", error,
                relative_error(at.jacobian, fd));
    // Measured: 5.3e-7 (h = 1e-5 in ν), 4.4e-7 for the whole Jacobian.
    EXPECT_LT(error, 1e-5) << "exact:\n" << describe(at.jacobian.col(2).head(6)) << "\ncentral differences:\n"
                           << describe(fd.col(2).head(6));
    EXPECT_LT(relative_error(at.jacobian, fd), 1e-5);
}

// A homogeneous block probed at ν = 0.3: E and ν fitted together from E = 3e4, ν = 0.4, without
// noise, come back to the truth.
TEST(Fitting, HomogeneousFitRecoversYoungsModulusAndPoissonRatio)
{
    fitting::Parametrization parametrization;
    parametrization.grouping = fitting::Grouping::HOMOGENEOUS;
    parametrization.poisson_ratio = true;
    fitting::CaptureOptions options;
    options.measurements = 4;
    options.markers = 30;
    options.noise = 0;
    const std::filesystem::path dir = temp_dir("fit_nu");
    fitting::capture_synth(scene_from_text(block_scene(E_MATRIX, E_MATRIX, 4, 0.3)), options, dir);
    fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4, 4, 0.4)),
                                  fitting::read_measurements(dir / "measurements.json"), parametrization);
    fitting::FitOptions fit_options;
    fit_options.leave_one_out = false;
    const fitting::FitResult result = fitting::fit(problem, fit_options);
    ASSERT_TRUE(result.converged);
    std::printf("measured: E %.6g (true %.6g), nu %.6f ± %.2g (true 0.3), %zu iterations\n", result.youngs_modulus[0],
                E_MATRIX, result.youngs_modulus[1], result.youngs_modulus_std[1], result.history.size() - 1);
    // Measured: E and ν to 1e-6 and better (noise-free data, round-off and the solver tolerance).
    EXPECT_NEAR(result.youngs_modulus[0] / E_MATRIX, 1.0, 1e-4);
    EXPECT_NEAR(result.youngs_modulus[1], 0.3, 1e-4);
}

// Too many parameters for the dense Gauss–Newton matrices: refused with an estimate, naming the
// setting; a negative β is refused.
TEST(Fitting, PerElementRefusesTooManyParametersAndNegativeWeights)
{
    fitting::Parametrization parametrization;
    parametrization.grouping = fitting::Grouping::PER_ELEMENT;
    parametrization.max_parameters = 100;
    try {
        fitting::ProbeProblem problem(scene_from_text(block_scene(3e4, 3e4, 3)), capture("fit_too_many", 1, 5, 0.0, 3),
                                      parametrization);
        FAIL() << "162 parameters accepted with max_parameters = 100";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.json_path(), "/fit/max_parameters");
        EXPECT_NE(std::string(e.what()).find("162 parameters"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("MiB"), std::string::npos) << e.what();
    }
    // Only the ball per element: 1 + its tets.
    parametrization.max_parameters = 1000;
    parametrization.elements_of = {1};
    fitting::ProbeProblem ball(scene_from_text(block_scene(3e4, 3e4, 3)), capture("fit_too_many", 1, 5, 0.0, 3),
                               parametrization);
    int ball_tets = 0;
    for (const fitting::ParameterGroup& g : ball.groups()) ball_tets += g.element >= 0;
    EXPECT_EQ(ball.num_parameters(), 1 + ball_tets);
    EXPECT_GT(ball_tets, 0);
    fitting::FitOptions options;
    options.smoothness = -1;
    EXPECT_THROW(fitting::fit(ball, options), Error);
    // A scene naming a material that does not exist.
    parametrization.elements_of = {5};
    EXPECT_THROW(fitting::ProbeProblem(scene_from_text(block_scene(3e4, 3e4, 3)), capture("fit_too_many", 1, 5, 0.0, 3),
                                       parametrization),
                 SceneError);
}

// The scenes of examples/08_tissue_fit, through the program, shortened (3 probes, 20 markers).
TEST(Fitting, CliCaptureThenFitOfTheExampleWritesEveryOutput)
{
    SINEW_REQUIRE_CLI();
    const std::filesystem::path dir = temp_dir("fit_cli");
    const std::filesystem::path truth = source_dir() / "examples" / "08_tissue_fit" / "truth.json";
    const std::filesystem::path guess = source_dir() / "examples" / "08_tissue_fit" / "guess.json";
    const ProcessResult capture_run = run_sinew({"capture-synth", truth.string(), "-o", (dir / "capture").string(),
                                                 "--noise", "0.01", "--measurements", "3", "--markers", "20",
                                                 "--seed", "3"});
    ASSERT_EQ(capture_run.exit_code, 0) << capture_run.err;
    const ProcessResult fit_run = run_sinew({"fit", guess.string(), (dir / "capture" / "measurements.json").string(),
                                             "-o", (dir / "fit").string(), "--parameters", "homogeneous"},
                                            std::chrono::seconds(60));
    ASSERT_EQ(fit_run.exit_code, 0) << fit_run.err;
    for (const char* file : {"summary.json", "parameters.csv", "cost_history.csv", "residuals.csv", "validation.csv",
                             "fitted_parameters.vtu", "fitted_probe_00.vtu"})
        EXPECT_TRUE(std::filesystem::exists(dir / "fit" / file)) << file;
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "fit" / "summary.json"));
    EXPECT_EQ(summary["parameters"].size(), 1u);
    EXPECT_EQ(summary["leave_one_out"].size(), 3u);
    // One modulus for a body that has two: between them.
    const double E = summary["parameters"][0]["youngs_modulus"];
    EXPECT_GT(E, E_MATRIX);
    EXPECT_LT(E, E_INCLUSION);
    EXPECT_GT(summary["simulations"].get<int>(), 3);
}

// Per-element through the program on a coarse block, the mode from the scene's fit section,
// β from the command line, with the leave-one-out validation: every output, E per tet.
TEST(Fitting, CliPerElementFitWritesEveryOutput)
{
    SINEW_REQUIRE_CLI();
    const std::filesystem::path dir = temp_dir("fit_cli_elements");
    std::ofstream(dir / "truth.json") << block_scene(E_MATRIX, E_INCLUSION, 3);
    std::string guess = block_scene(3e4, 3e4, 3);
    guess.insert(guess.rfind('}'), R"(, "fit": {"parameters": "per_element", "prior": 0.01})");
    std::ofstream(dir / "guess.json") << guess;
    const ProcessResult capture_run = run_sinew({"capture-synth", (dir / "truth.json").string(), "-o",
                                                 (dir / "capture").string(), "--noise", "0.01", "--measurements", "3",
                                                 "--markers", "15"});
    ASSERT_EQ(capture_run.exit_code, 0) << capture_run.err;
    const ProcessResult fit_run =
        run_sinew({"fit", (dir / "guess.json").string(), (dir / "capture" / "measurements.json").string(), "-o",
                   (dir / "fit").string(), "--smoothness", "0.5"},
                  std::chrono::seconds(60));
    ASSERT_EQ(fit_run.exit_code, 0) << fit_run.err;
    for (const char* file : {"summary.json", "parameters.csv", "cost_history.csv", "residuals.csv", "validation.csv",
                             "fitted_parameters.vtu", "fitted_probe_00.vtu"})
        EXPECT_TRUE(std::filesystem::exists(dir / "fit" / file)) << file;
    const nlohmann::json summary = nlohmann::json::parse(std::ifstream(dir / "fit" / "summary.json"));
    EXPECT_EQ(summary["parameter_count"].get<int>(), 162);
    EXPECT_EQ(summary["parameters"].size(), 162u);
    EXPECT_DOUBLE_EQ(summary["smoothness"].get<double>(), 0.5);
    EXPECT_DOUBLE_EQ(summary["prior"].get<double>(), 0.01);
    EXPECT_GT(summary["regularization_cost"].get<double>(), 0.0);
    EXPECT_LT(summary["effective_parameters"].get<double>(), 162.0);
    EXPECT_EQ(summary["leave_one_out"].size(), 3u);
    std::ifstream vtu(dir / "fit" / "fitted_parameters.vtu");
    const std::string text((std::istreambuf_iterator<char>(vtu)), std::istreambuf_iterator<char>());
    EXPECT_NE(text.find("youngs_modulus_std"), std::string::npos);
    // A negative β on the command line is refused.
    const ProcessResult bad = run_sinew({"fit", (dir / "guess.json").string(),
                                         (dir / "capture" / "measurements.json").string(), "-o",
                                         (dir / "fit_bad").string(), "--smoothness", "-1"});
    EXPECT_NE(bad.exit_code, 0);
    EXPECT_NE(bad.err.find("--smoothness"), std::string::npos) << bad.err;
}

// A bad measurement file through the program: exit status 1, the file and the JSON path named.
TEST(Fitting, CliNamesTheBadMeasurementFile)
{
    SINEW_REQUIRE_CLI();
    const std::filesystem::path dir = temp_dir("fit_cli_bad");
    std::ofstream(dir / "markers.csv") << "id,tet,b0,b1,b2,b3,x,y,z,sigma\n";
    std::ofstream(dir / "measurements.json")
        << R"({"measurements": [{"contact": [0.05, 0.1, 0.05], "radius": 0.01, "direction": [0, -1, 0],
              "displacement": "deep", "markers": "markers.csv"}]})";
    const ProcessResult r =
        run_sinew({"fit", (source_dir() / "examples" / "08_tissue_fit" / "guess.json").string(),
                   (dir / "measurements.json").string(), "-o", (dir / "fit").string()});
    EXPECT_EQ(r.exit_code, 1) << r.describe();
    EXPECT_NE(r.err.find("measurements.json"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("/measurements/0/displacement"), std::string::npos) << r.err;
    EXPECT_FALSE(std::filesystem::exists(dir / "fit" / "summary.json"));
}

// Fitting E needs an energy linear in E: a model with other parameters is refused by name.
TEST(Fitting, RefusesAMaterialWhoseEnergyIsNotLinearInE)
{
    std::string text = block_scene(3e4, 3e4);
    text.replace(text.find("neo_hookean"), 11, "fung");
    fitting::ProbeProblem problem(scene_from_text(text), capture("fit_refuse", 1, 5, 0.0), fitting::Grouping::PER_REGION);
    try {
        problem.evaluate(problem.initial_theta(), true);
        FAIL() << "fitted a fung material";
    } catch (const SceneError& e) {
        EXPECT_EQ(e.json_path(), "/materials/0/model");
        EXPECT_NE(std::string(e.what()).find("linear in it"), std::string::npos) << e.what();
    }
}

}  // namespace
}  // namespace sinew::testing
