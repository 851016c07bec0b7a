#pragma once
/// @file
/// `sinew capture-synth` and `sinew fit` (docs/fitting.md): synthetic probe measurements of a
/// scene, and Young's moduli fitted to measurements.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sinew::app {

struct CaptureArguments {
    std::filesystem::path scene;
    std::filesystem::path output;
    double noise = 0.01;
    int measurements = 4;
    int markers = 40;
    std::uint64_t seed = 1;
    double depth = 0.03;
    double radius = 0.08;
};

struct FitArguments {
    std::filesystem::path scene;
    std::filesystem::path measurements;
    std::filesystem::path output;
    std::string parameters;  ///< "": the scene's fit.parameters (per-region by default)
    std::optional<std::vector<int>> elements_of;
    std::optional<double> smoothness;
    std::optional<double> prior;
    std::optional<int> max_parameters;
    int max_iterations = 30;
    std::optional<int> threads;  ///< per probe solve; unset: the scene's, 1 under mpirun
    bool no_validation = false;
    bool poisson_ratio = false;
};

/// The two subcommands and their arguments (filled by CLI11 when parsing).
struct FitCommands {
    CLI::App* capture = nullptr;
    CLI::App* fit = nullptr;
    CaptureArguments capture_arguments;
    FitArguments fit_arguments;
};

/// Registers capture-synth and fit on `app`; `commands` must outlive the parse.
void add_fit_commands(CLI::App& app, FitCommands& commands);

/// Runs the chosen one: its exit status, or nothing when neither was chosen.
std::optional<int> run_fit_commands(const FitCommands& commands);

}  // namespace sinew::app
