#pragma once
/// @file
/// Parameter sweeps: one scene run once per combination of values of some of its keys, each
/// run an independent serial simulation with its own output folder, spread over the ranks of an
/// ensemble (a free rank takes the next run) when there are several (docs/distributed.md, "Ensemble mode").
///
/// Example:
///     std::vector<SweepAxis> axes = {parse_sweep_axis("/materials/0/youngs_modulus=1e5,2e5"),
///                                    parse_sweep_axis("/time/dt=0.01,0.02")};
///     SweepOptions options;
///     options.output = "sweep";
///     const std::vector<SweepRunResult> runs = run_sweep("scene.json", axes, options, Ensemble{});
///     write_sweep_csv("sweep/sweep.csv", axes, runs);   // 4 rows; sweep/run_000 … run_003

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include <sinew/common/ensemble.hpp>

namespace sinew::simulation {

/// One swept scene key and the values it takes.
struct SweepAxis {
    std::string pointer;                ///< JSON pointer into the scene, e.g. "/materials/0/youngs_modulus"
    std::vector<nlohmann::json> values; ///< in the order given
};

/// Parses "POINTER=v1,v2,…" (the argument of `sinew sweep --set`). Each value is JSON text
/// (a number, true, "text", [0, 0, 1]; commas inside brackets or quotes do not split), or, when
/// it is not JSON, the string itself (`dynamic` for "dynamic"). Throws Error naming the
/// argument for a missing '=', a pointer that does not start with '/' or is malformed, or an
/// empty value.
SweepAxis parse_sweep_axis(const std::string& argument);

/// The scene document of one run: `base` with axis k's pointer set to its value
/// values[choice[k]]. A pointer may name a key the scene leaves out (its parent object must
/// exist) or an existing array entry. Throws SceneError at the pointer for a parent that does
/// not exist or holds no object or array, or an array index out of range.
nlohmann::json sweep_document(const nlohmann::json& base, const std::vector<SweepAxis>& axes,
                              const std::vector<int>& choice);

/// Every combination of the axes' values, the first axis varying slowest (as nested loops in
/// the order the axes are given): count = Π values.size().
std::vector<std::vector<int>> sweep_combinations(const std::vector<SweepAxis>& axes);

/// "run_000", …: the folder of run `index` among `count` (at least 3 digits, more when needed).
std::string sweep_run_name(int index, int count);

enum class SweepStatus {
    OK = 0,
    DIVERGED = 1,     ///< a step failed (the run's summary.json says where)
    OUT_OF_TIME = 2,  ///< time.max_wall_seconds ran out
    FAILED = 3,       ///< the run could not be built or stopped with an error
};

/// "ok", "diverged", "out_of_time", "failed".
const char* to_string(SweepStatus status);

/// What one run of a sweep did.
struct SweepRunResult {
    int run = 0;
    std::vector<int> choice;        ///< value index per axis
    SweepStatus status = SweepStatus::OK;
    int steps = 0;
    long newton_iterations = 0;     ///< over all steps (Newton or gradient iterations)
    double wall_seconds = 0;        ///< the model's build and the run
    double final_energy = 0;        ///< V(q) + ½ vᵀMv at the last state
    int rank = 0;                   ///< the rank that ran it
    std::string message;            ///< why it stopped, for other than OK
};

struct SweepOptions {
    std::filesystem::path output;     ///< run k writes into output/sweep_run_name(k, count)
    std::optional<int> max_steps;     ///< at most this many steps per run
    std::optional<int> threads;       ///< threads per run (overrides the scene's)
    /// Called on the rank that ran it after each run, with the runs finished on that rank.
    std::function<void(const SweepRunResult& run, int finished_here)> on_run;
};

/// Runs every combination of the axes on the scene file `scene` (relative paths resolve
/// against its folder), the runs this rank takes serially (from the ensemble's queue: a free
/// rank takes the next run, or run k on rank k mod size under round robin), and returns every
/// run's result, with the rank that ran it, on every rank (in run order). Every combination is validated
/// before any runs: a bad value throws SceneError naming the pointer, with the --set values of
/// the run. A run that fails is recorded as such; the others go on. Collective.
std::vector<SweepRunResult> run_sweep(const std::filesystem::path& scene, const std::vector<SweepAxis>& axes,
                                      const SweepOptions& options, const Ensemble& ensemble);

/// The settings of a run as "P=v, Q=w" (values as JSON text).
std::string describe_choice(const std::vector<SweepAxis>& axes, const std::vector<int>& choice);

/// Writes sweep.csv atomically: one row per run with its folder, each axis's value (a column per
/// pointer, JSON text), status, steps, newton_iterations, wall_seconds, final_energy, rank and
/// message.
void write_sweep_csv(const std::filesystem::path& path, const std::vector<SweepAxis>& axes,
                     const std::vector<SweepRunResult>& runs);

}  // namespace sinew::simulation
