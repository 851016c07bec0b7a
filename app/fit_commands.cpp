#include "fit_commands.hpp"
#include "ensemble_launch.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/fitting/capture_synth.hpp>
#include <sinew/fitting/fit.hpp>
#include <sinew/scene/load_scene.hpp>

namespace sinew::app {
namespace {

/// Errors found after loading (a selector that selects nothing) know the JSON path but not the
/// file: name it.
template <typename Body>
auto naming_scene(const std::filesystem::path& scene, const Body& body)
{
    try {
        return body();
    } catch (const SceneError& e) {
        if (std::string(e.what()).find(scene.string()) == std::string::npos)
            throw e.with_source(scene.string());
        throw;
    }
}

int capture_command(const CaptureArguments& a)
{
    const scene::Scene scene = scene::load_scene(a.scene);
    fitting::CaptureOptions options;
    options.measurements = a.measurements;
    options.markers = a.markers;
    options.noise = a.noise;
    options.depth = a.depth;
    options.radius = a.radius;
    options.seed = a.seed;
    const fitting::MeasurementSet set =
        naming_scene(a.scene, [&] { return fitting::capture_synth(scene, options, a.output); });
    std::size_t markers = 0;
    for (const fitting::Measurement& m : set.measurements) markers += m.markers.size();
    std::printf("%zu measurements, %zu marker observations, noise %g -> %s\n", set.measurements.size(), markers,
                a.noise, (a.output / "measurements.json").string().c_str());
    return 0;
}

int fit_command(const FitArguments& a)
{
    // Under mpirun the probes' equilibrium solves are spread over the ranks; every rank runs
    // the same Levenberg–Marquardt steps on the shared results, rank 0 writes and prints.
    const EnsembleLaunch launch("fit");
    const Ensemble& ensemble = launch.ensemble();
    if (!launch.writes()) set_log_level(LogLevel::WARNING);
    scene::Scene scene = scene::load_scene(a.scene);
    // One thread per rank unless the command line or the scene says otherwise. Sinew's loops
    // give the same bits for any thread count, but CHOLMOD's supernodal factorizations run on
    // OpenBLAS, whose last bits change with its thread count: a serial fit gives a ranks' fit
    // bit for bit when both run the same --threads.
    if (a.threads) scene.threads = *a.threads;
    else if (ensemble.size() > 1 && scene.threads == 0) scene.threads = 1;
    fitting::MeasurementSet set = fitting::read_measurements(a.measurements);
    // The command line overrides the scene's fit settings.
    std::string parameters = a.parameters.empty() ? scene.fit.parameters : a.parameters;
    std::replace(parameters.begin(), parameters.end(), '-', '_');
    fitting::Parametrization parametrization;
    parametrization.grouping = parameters == "homogeneous"   ? fitting::Grouping::HOMOGENEOUS
                               : parameters == "per_element" ? fitting::Grouping::PER_ELEMENT
                                                             : fitting::Grouping::PER_REGION;
    parametrization.elements_of = a.elements_of.value_or(scene.fit.elements_of);
    parametrization.max_parameters = a.max_parameters.value_or(scene.fit.max_parameters);
    parametrization.poisson_ratio = a.poisson_ratio || scene.fit.poisson_ratio;
    fitting::FitOptions options;
    options.max_iterations = a.max_iterations;
    options.leave_one_out = !a.no_validation;
    options.smoothness = a.smoothness.value_or(scene.fit.smoothness);
    options.prior = a.prior.value_or(scene.fit.prior);
    return naming_scene(a.scene, [&] {
        fitting::ProbeProblem problem(scene, std::move(set), parametrization);
        problem.use_ensemble(&ensemble);
        const fitting::FitResult result = fitting::fit(problem, options);
        if (!launch.writes()) return 0;
        fitting::write_fit(a.output, problem, result);
        const std::size_t shown = 12;  // per-element fits: the rest is in parameters.csv
        const int nu = problem.poisson_parameter();
        for (std::size_t k = 0; k < problem.groups().size(); ++k) {
            if (k >= shown && static_cast<int>(k) != nu) continue;
            std::printf(static_cast<int>(k) == nu ? "%-12s nu = %.6g ± %.3g (%d tets, from %.6g)\n"
                                                  : "%-12s E = %.6g ± %.3g Pa (%d tets, from %.6g)\n",
                        problem.groups()[k].name.c_str(), result.youngs_modulus[static_cast<Eigen::Index>(k)],
                        result.youngs_modulus_std[static_cast<Eigen::Index>(k)], problem.groups()[k].num_elements,
                        problem.groups()[k].initial_youngs_modulus);
        }
        if (problem.groups().size() > shown) {
            const Eigen::Index moduli = problem.num_parameters() - (nu >= 0 ? 1 : 0);  // ν is the last
            std::printf("... %zu parameters in all, E from %.6g to %.6g Pa (parameters.csv); smoothness β = %g, prior "
                        "α = %g, %.1f effective parameters\n",
                        problem.groups().size(), result.youngs_modulus.head(moduli).minCoeff(),
                        result.youngs_modulus.head(moduli).maxCoeff(), result.smoothness, result.prior,
                        result.effective_parameters);
        }
        std::printf("cost %.6g after %zu iterations%s; %d simulations in %.2f s%s -> %s\n", result.cost,
                    result.history.size() - 1, result.converged ? "" : " (not converged)", result.simulations,
                    result.wall_seconds,
                    ensemble.size() > 1 ? fmt::format(" on {} ranks", ensemble.size()).c_str() : "",
                    (a.output / "summary.json").string().c_str());
        if (!result.converged) warn("the fit stopped at --max-iterations {} before converging", a.max_iterations);
        return 0;
    });
}

}  // namespace

void add_fit_commands(CLI::App& app, FitCommands& c)
{
    CaptureArguments& ca = c.capture_arguments;
    c.capture = app.add_subcommand("capture-synth", "Synthetic probe measurements of a scene's material, with noise");
    c.capture->add_option("scene", ca.scene, "Scene file (JSON): the ground truth")->required();
    c.capture->add_option("-o,--output", ca.output, "Folder for measurements.json and the marker CSVs")->required();
    c.capture->add_option("--noise", ca.noise, "Noise σ, as a fraction of the probe displacement (markers) and force")
        ->check(CLI::NonNegativeNumber)->capture_default_str();
    c.capture->add_option("--measurements", ca.measurements, "Probe sites")->check(CLI::Range(1, 1000))->capture_default_str();
    c.capture->add_option("--markers", ca.markers, "Surface markers")->check(CLI::Range(1, 100000))->capture_default_str();
    c.capture->add_option("--seed", ca.seed, "Random seed")->capture_default_str();
    c.capture->add_option("--depth", ca.depth, "Probe displacement, fraction of the bounding-box diagonal")
        ->check(CLI::PositiveNumber)->capture_default_str();
    c.capture->add_option("--radius", ca.radius, "Probe footprint radius, fraction of the bounding-box diagonal")
        ->check(CLI::PositiveNumber)->capture_default_str();

    FitArguments& fa = c.fit_arguments;
    c.fit = app.add_subcommand("fit", "Fit Young's moduli to probe measurements (Levenberg-Marquardt, exact Jacobian)");
    c.fit->add_option("scene", fa.scene, "Scene file (JSON): its materials are the initial guess")->required();
    c.fit->add_option("measurements", fa.measurements, "measurements.json")->required();
    c.fit->add_option("-o,--output", fa.output, "Folder for the fit's results")->required();
    c.fit->add_option("--parameters", fa.parameters,
                      "One Young's modulus per material entry, one for the body, or one per tet with a smoothness "
                      "term (default: the scene's fit.parameters, per-region)")
        ->check(CLI::IsMember({"per-region", "homogeneous", "per-element"}));
    c.fit->add_option("--elements-of", fa.elements_of,
                      "per-element: the material entries whose tets get one modulus each (default: all)")
        ->delimiter(',');
    c.fit->add_option("--smoothness", fa.smoothness, "per-element: smoothness weight beta (default: the scene's fit.smoothness)")
        ->check(CLI::NonNegativeNumber);
    c.fit->add_option("--prior", fa.prior, "per-element: weight alpha of the prior toward the scene's moduli")
        ->check(CLI::NonNegativeNumber);
    c.fit->add_option("--max-parameters", fa.max_parameters, "per-element: refuse more parameters than this")
        ->check(CLI::PositiveNumber);
    c.fit->add_option("--max-iterations", fa.max_iterations, "Levenberg-Marquardt iterations")
        ->check(CLI::Range(1, 1000))->capture_default_str();
    c.fit->add_option("--threads", fa.threads,
                      "Threads per probe solve, Sinew's loops and OpenBLAS (0: all; default: the scene's, 1 under mpirun)")
        ->check(CLI::Range(0, std::numeric_limits<int>::max()));
    c.fit->add_flag("--no-validation", fa.no_validation, "Skip the leave-one-measurement-out fits");
    c.fit->add_flag("--poisson-ratio", fa.poisson_ratio,
                    "Also fit one Poisson's ratio shared by the fitted materials (default: the scene's fit.poisson_ratio)");
}

std::optional<int> run_fit_commands(const FitCommands& c)
{
    if (c.capture && *c.capture) return capture_command(c.capture_arguments);
    if (c.fit && *c.fit) return fit_command(c.fit_arguments);
    return std::nullopt;
}

}  // namespace sinew::app
