// Material fitting end to end: synthetic probe measurements of a block with a stiff spherical
// inclusion, the exact Jacobian of the simulate-and-compare pipeline against central
// differences, and per-region fits that recover both Young's moduli from noisy markers.

#include <sinew/common/error.hpp>
#include <sinew/fitting/capture_synth.hpp>
#include <sinew/fitting/fit.hpp>
#include <sinew/fitting/probe_problem.hpp>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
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
std::string block_scene(double E_matrix, double E_inclusion)
{
    return R"({
      "mesh": {"box": {"min": [0, 0, 0], "max": [0.1, 0.1, 0.1], "cells": [6, 6, 6]}},
      "materials": [
        {"model": "neo_hookean", "youngs_modulus": )" + std::to_string(E_matrix) + R"(, "poisson_ratio": 0.4},
        {"model": "neo_hookean", "youngs_modulus": )" + std::to_string(E_inclusion) + R"(, "poisson_ratio": 0.4,
         "select": {"sphere": {"center": [0.05, 0.06, 0.05], "radius": 0.03}}}
      ],
      "fixed": [{"select": {"side": "y_min"}}],
      "loads": {"gravity": [0, 0, 0]}
    })";
}

fitting::MeasurementSet capture(const std::string& name, int measurements, int markers, double noise)
{
    fitting::CaptureOptions options;
    options.measurements = measurements;
    options.markers = markers;
    options.noise = noise;
    options.seed = 7;
    const std::filesystem::path dir = temp_dir(name);
    fitting::capture_synth(scene_from_text(block_scene(E_MATRIX, E_INCLUSION)), options, dir);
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
