#include "sweep_command.hpp"
#include "commands.hpp"
#include "ensemble_launch.hpp"

#include <cstdio>
#include <limits>

#include <fmt/format.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/simulation/sweep.hpp>

namespace sinew::app {
namespace {

int sweep_command(const SweepArguments& a)
{
    if (a.quiet) set_log_level(LogLevel::WARNING);
    std::vector<simulation::SweepAxis> axes;
    for (const std::string& argument : a.set) axes.push_back(simulation::parse_sweep_axis(argument));
    // Under mpirun each rank runs its share of the runs (a free rank takes the next run) and writes their folders.
    const EnsembleLaunch launch("sweep");
    const Ensemble& ensemble = launch.ensemble();
    simulation::SweepOptions options;
    options.output = a.output;
    options.max_steps = a.max_steps;
    // One thread per rank unless told otherwise (a run's last bits may depend on it, through
    // OpenBLAS's thread count in CHOLMOD's factorizations).
    options.threads = a.threads ? a.threads : (ensemble.size() > 1 ? std::optional<int>(1) : std::nullopt);
    int total = 1;
    for (const simulation::SweepAxis& axis : axes) total *= static_cast<int>(axis.values.size());
    options.on_run = [&](const simulation::SweepRunResult& r, int finished_here) {
        const std::string rank = ensemble.size() > 1 ? fmt::format(" on rank {} ({} done here)", r.rank, finished_here)
                                                     : fmt::format(" ({}/{} done)", finished_here, total);
        info("{}{}: {}: {}, {} steps, {} iterations, {:.2f} s, final energy {:.10g} J{}",
             simulation::sweep_run_name(r.run, total), rank, simulation::describe_choice(axes, r.choice),
             simulation::to_string(r.status), r.steps, r.newton_iterations, r.wall_seconds, r.final_energy,
             r.message.empty() ? "" : " (" + r.message + ")");
    };
    const std::vector<simulation::SweepRunResult> runs = simulation::run_sweep(a.scene, axes, options, ensemble);
    int diverged = 0;
    int out_of_time = 0;
    for (const simulation::SweepRunResult& r : runs) {
        diverged += r.status == simulation::SweepStatus::DIVERGED || r.status == simulation::SweepStatus::FAILED;
        out_of_time += r.status == simulation::SweepStatus::OUT_OF_TIME;
    }
    if (launch.writes()) {
        simulation::write_sweep_csv(a.output / "sweep.csv", axes, runs);
        info("{} runs{} -> {}", runs.size(),
             ensemble.size() > 1 ? fmt::format(" on {} ranks", ensemble.size()) : std::string(),
             (a.output / "sweep.csv").string());
        if (diverged + out_of_time > 0)
            std::fprintf(stderr, "error: %d of %zu runs did not finish (see the status and message columns of %s)\n",
                         diverged + out_of_time, runs.size(), (a.output / "sweep.csv").c_str());
    }
    return diverged > 0 ? EXIT_DIVERGED : out_of_time > 0 ? EXIT_OUT_OF_TIME : 0;
}

}  // namespace

void add_sweep_command(CLI::App& app, SweepCommand& c)
{
    SweepArguments& a = c.arguments;
    c.command = app.add_subcommand("sweep", "Run a scene once per combination of values of some of its keys");
    c.command->add_option("scene", a.scene, "Scene file (JSON)")->required();
    c.command->add_option("--set", a.set,
                          "POINTER=v1,v2,...: a scene key (JSON pointer, e.g. /materials/0/youngs_modulus) and its "
                          "values (JSON); repeat for a grid of every combination")
        ->required()
        ->allow_extra_args(false);  // one POINTER=VALUES per --set, the scene never taken for one
    c.command->add_option("-o,--output", a.output, "Folder for run_NNN/ and sweep.csv")->required();
    constexpr int int_max = std::numeric_limits<int>::max();
    c.command->add_option("--steps", a.max_steps, "Run at most this many steps per run")->check(CLI::Range(1, int_max));
    c.command->add_option("--threads", a.threads, "Threads per run (0: all; default: the scene's, 1 under mpirun)")
        ->check(CLI::Range(0, int_max));
    c.command->add_flag("-q,--quiet", a.quiet, "Print only warnings and errors");
}

std::optional<int> run_sweep_command(const SweepCommand& c)
{
    if (c.command && *c.command) return sweep_command(c.arguments);
    return std::nullopt;
}

}  // namespace sinew::app
