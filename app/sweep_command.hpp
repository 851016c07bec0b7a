#pragma once
/// @file
/// `sinew sweep SCENE --set POINTER=v1,v2,... [--set ...] -o OUT`: every combination of the
/// values run as an independent simulation into OUT/run_NNN, with OUT/sweep.csv; spread over
/// the ranks under mpirun (docs/distributed.md, "Ensemble mode").

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

namespace sinew::app {

struct SweepArguments {
    std::filesystem::path scene;
    std::vector<std::string> set;  ///< "POINTER=v1,v2,...", one per swept key
    std::filesystem::path output;
    std::optional<int> max_steps;
    std::optional<int> threads;
    bool quiet = false;
};

struct SweepCommand {
    CLI::App* command = nullptr;
    SweepArguments arguments;
};

/// Registers sweep on `app`; `command` must outlive the parse.
void add_sweep_command(CLI::App& app, SweepCommand& command);

/// Runs it when it was chosen: its exit status (0 when every run ended well, 3 when one
/// diverged or failed, 4 when one ran out of time), or nothing.
std::optional<int> run_sweep_command(const SweepCommand& command);

}  // namespace sinew::app
