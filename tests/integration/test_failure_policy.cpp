// The solver failure policy (docs/solver.md, "When a step fails"): a step that does not converge
// is split; one that still fails at the deepest split stops the run (time.on_not_converged =
// "stop", the default) with exit status 3, a message naming the step, a diagnostic of the worst
// elements in summary.json and on stderr, and a checkpoint of the last good state; or is kept
// with a warning ("continue"). A run past time.max_wall_seconds stops with a checkpoint it
// resumes from (exit status 4). A run whose factor cannot fit in memory fails before it starts.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/simulation/checkpoint.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// A heavy pull on a soft beam that Newton cannot finish in two iterations, even at dt/2.
std::string hard_scene(const std::string& policy, int max_iterations)
{
    return fmt::format(R"({{
        "mesh": {{"box": {{"min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "cells": [4, 1, 1]}}}},
        "materials": [{{"model": "neo_hookean", "youngs_modulus": 1e4, "poisson_ratio": 0.45, "density": 1000}}],
        "fixed": [{{"select": {{"side": "x_min"}}}}],
        "time": {{"dt": 0.05, "duration": 0.5, "max_splits": 1, "on_not_converged": "{}"}},
        "solver": {{"max_iterations": {}}}
    }})",
                       policy, max_iterations);
}

nlohmann::json read_json(const fs::path& path)
{
    std::ifstream in(path);
    return nlohmann::json::parse(std::string(std::istreambuf_iterator<char>(in), {}));
}

fs::path write_scene(const std::string& name, const std::string& text)
{
    const fs::path dir = temp_dir(name);
    std::ofstream(dir / "scene.json") << text;
    return dir / "scene.json";
}

TEST(FailurePolicy, AStepThatDoesNotConvergeStopsTheRunWithADiagnosticAndTheLastGoodState)
{
    SINEW_REQUIRE_CLI();
    const fs::path scene = write_scene("failure_stop", hard_scene("stop", 2));
    const fs::path out = scene.parent_path() / "out";
    const ProcessResult r = run_sinew({"run", scene.string(), "-o", out.string(), "--quiet"});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 3) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("step 1 (t = 0.05 s) failed: did not converge even in 2 substeps"));
    EXPECT_THAT(r.err, HasSubstr("smallest volume ratio J = det F:"));
    EXPECT_THAT(r.err, HasSubstr("largest energy density:"));
    EXPECT_THAT(r.err, HasSubstr("the last good state (step 0, t = 0 s)"));

    const nlohmann::json summary = read_json(out / "summary.json");
    EXPECT_TRUE(summary["diverged"].get<bool>());
    EXPECT_EQ(summary["diverged_at_step"], 1);
    ASSERT_TRUE(summary.contains("failure")) << summary.dump(2);
    EXPECT_EQ(summary["failure"]["smallest_volume_ratio"].size(), 5u);
    EXPECT_EQ(summary["checkpoint"], "checkpoint.bin");
    // The checkpoint is the state before the failed step, not the unconverged iterate.
    const simulation::Checkpoint c = simulation::read_checkpoint(out / "checkpoint.bin");
    EXPECT_EQ(c.steps_taken, 0);
    EXPECT_EQ(c.t, 0.0);
    EXPECT_EQ(c.v.cwiseAbs().maxCoeff(), 0.0);
}

TEST(FailurePolicy, ContinueKeepsTheLastIterateAndCountsTheStep)
{
    SINEW_REQUIRE_CLI();
    const fs::path scene = write_scene("failure_continue", hard_scene("continue", 2));
    const fs::path out = scene.parent_path() / "out";
    const ProcessResult r = run_sinew({"run", scene.string(), "-o", out.string(), "--quiet"});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("warning"));
    const nlohmann::json summary = read_json(out / "summary.json");
    EXPECT_EQ(summary["steps"], 10);
    EXPECT_GT(summary["not_converged_steps"].get<int>(), 0);
}

TEST(FailurePolicy, TheSameSceneWithEnoughIterationsRunsThrough)
{
    // The control: the failure above comes from the iteration cap, not from the scene.
    SINEW_REQUIRE_CLI();
    const fs::path scene = write_scene("failure_control", hard_scene("stop", 50));
    const ProcessResult r = run_sinew({"run", scene.string(), "-o", (scene.parent_path() / "out").string(), "--quiet"});
    EXPECT_EQ(r.exit_code, 0) << r.describe();
}

TEST(FailurePolicy, ExplicitDivergenceNamesTheBrokenElements)
{
    SINEW_REQUIRE_CLI();
    const fs::path scene = write_scene("failure_explicit", R"({
        "mesh": {"box": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "cells": [4, 1, 1]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e7, "poisson_ratio": 0.4, "density": 1000}],
        "fixed": [{"select": {"side": "x_min"}}],
        "time": {"integrator": "forward_euler", "dt": 0.01, "duration": 2}
    })");
    const fs::path out = scene.parent_path() / "out";
    const ProcessResult r = run_sinew({"run", scene.string(), "-o", out.string(), "--quiet"});
    EXPECT_EQ(r.exit_code, 3) << r.describe();
    const nlohmann::json failure = read_json(out / "summary.json")["failure"];
    // Beyond its stability limit the state blows up: elements are inverted or non-finite.
    EXPECT_GT(failure["inverted_elements"].get<int>() + failure["non_finite_elements"].get<int>(), 0) << failure.dump(2);
    EXPECT_TRUE(fs::exists(out / "checkpoint.bin"));
}

TEST(FailurePolicy, ARunPastItsWallTimeBudgetStopsWithACheckpointAndResumes)
{
    SINEW_REQUIRE_CLI();
    const fs::path scene = write_scene("wall_time", R"({
        "mesh": {"box": {"min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "cells": [4, 1, 1]}},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4, "density": 1000}],
        "fixed": [{"select": {"side": "x_min"}}],
        "time": {"dt": 0.01, "duration": 0.05, "max_wall_seconds": 1e-9}
    })");
    const fs::path out = scene.parent_path() / "out";
    ProcessResult r = run_sinew({"run", scene.string(), "-o", out.string(), "--quiet"});
    EXPECT_EQ(r.exit_code, 4) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("wall-time budget"));
    EXPECT_THAT(r.err, HasSubstr("--resume"));
    EXPECT_EQ(simulation::read_checkpoint(out / "checkpoint.bin").steps_taken, 1);
    // Each resumed process has the budget again: one step each, five in all.
    int runs = 1;
    while (r.exit_code == 4 && runs < 10) {
        r = run_sinew({"run", scene.string(), "--resume", out.string(), "--quiet"});
        ++runs;
    }
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_EQ(runs, 5);
    EXPECT_EQ(read_json(out / "summary.json")["steps"], 1);
}

TEST(FailurePolicy, AFactorThatCannotFitFailsBeforeTheRunWithAnEstimate)
{
    SINEW_REQUIRE_CLI();
    const fs::path scene = write_scene("memory_guard", R"({
        "mesh": {"file": ")" + test_data("mesh/parametric_41.msh").generic_string() + R"("},
        "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4}],
        "time": {"dt": 0.01, "duration": 0.01}
    })");
    ::setenv("SINEW_MAX_MEMORY", "100", 1);
    const ProcessResult r = run_sinew({"run", scene.string(), "-o", (scene.parent_path() / "out").string(), "--quiet"});
    ::unsetenv("SINEW_MAX_MEMORY");
    EXPECT_EQ(r.exit_code, 1) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("the Cholesky factor of the"));
    EXPECT_THAT(r.err, HasSubstr("GiB available"));
    EXPECT_THAT(r.err, HasSubstr("pcg"));
}

}  // namespace
}  // namespace sinew::testing
