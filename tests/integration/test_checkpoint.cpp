// Checkpoint and resume: a run stopped at a step boundary and continued from its checkpoint
// reaches the bit-identical state of an uninterrupted run, for every integrator (those that keep
// history between steps included) and with contact, through the library and through
// `sinew run --resume` after a real SIGINT.

#include <sinew/simulation/checkpoint.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/time_integrator.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "support/scene_fixture.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;

std::string scene_json(const std::string& integrator, const fs::path& out, int checkpoint_every = 0)
{
    return fmt::format(R"({{
        "mesh": {{"box": {{"min": [0, 0, 0], "max": [0.4, 0.1, 0.1], "cells": [4, 1, 1]}}}},
        "materials": [{{"model": "neo_hookean", "youngs_modulus": 5e4, "poisson_ratio": 0.4, "density": 1000}}],
        "fixed": [{{"select": {{"side": "x_min"}}}}],
        "loads": {{"springs": [{{"select": {{"side": "x_max"}}, "target": [0, 0.02, 0], "relative": true,
                               "stiffness": 50}}]}},
        "time": {{"integrator": "{}", "dt": 0.002, "duration": 0.016, "frame_dt": 0.004}},
        "output": {{"directory": "{}", "pc2": true, "checkpoint_every": {}}}
    }})",
                       integrator, out.generic_string(), checkpoint_every);
}

/// Stats columns that do not measure wall-clock time (those differ between any two runs).
std::vector<std::vector<std::string>> timeless(const output::StatsTable& stats)
{
    std::vector<std::vector<std::string>> rows;
    for (const auto& row : stats.rows()) {
        std::vector<std::string> kept;
        for (std::size_t c = 0; c < row.size(); ++c)
            if (stats.columns()[c].find("seconds") == std::string::npos) kept.push_back(row[c]);
        rows.push_back(kept);
    }
    return rows;
}

/// A run straight through, and the same run stopped after step 3 and resumed from its checkpoint
/// in a new Simulation, as a restarted process would. `scene` makes the scene text for an
/// output folder; `at_stop` sees the stopped run before it is gone.
struct StraightAndResumed {
    std::unique_ptr<simulation::Simulation> straight, resumed;
};

StraightAndResumed run_straight_and_resumed(const std::function<std::string(const fs::path&)>& scene,
                                            const fs::path& dir,
                                            const std::function<void(const simulation::Simulation&)>& at_stop = {})
{
    StraightAndResumed runs;
    runs.straight = simulation_from_text(scene(dir / "straight"));
    runs.straight->run({});

    auto first = simulation_from_text(scene(dir / "split"));
    simulation::RunOptions stop_after_3;
    int steps = 0;
    stop_after_3.should_stop = [&] { return ++steps == 3; };
    const simulation::RunSummary interrupted = first->run(stop_after_3);
    EXPECT_TRUE(interrupted.interrupted);
    EXPECT_EQ(interrupted.checkpoint, dir / "split" / "checkpoint.bin");
    if (at_stop) at_stop(*first);
    first.reset();  // the process that ran it is gone

    runs.resumed = simulation_from_text(scene(dir / "split"));
    runs.resumed->resume(dir / "split" / "checkpoint.bin", dir / "split");
    EXPECT_EQ(runs.resumed->steps_taken(), 3);
    EXPECT_FALSE(runs.resumed->run({}).interrupted);

    EXPECT_EQ(runs.resumed->steps_taken(), runs.straight->steps_taken());
    EXPECT_TRUE(runs.resumed->state().q == runs.straight->state().q) << "positions differ after resuming";
    EXPECT_TRUE(runs.resumed->state().v == runs.straight->state().v) << "velocities differ after resuming";
    EXPECT_EQ(runs.resumed->state().t, runs.straight->state().t);
    EXPECT_EQ(timeless(runs.resumed->stats()), timeless(runs.straight->stats()));
    return runs;
}

class CheckpointTest : public ::testing::TestWithParam<std::string> {};

TEST_P(CheckpointTest, ResumedRunIsBitIdenticalToAnUninterruptedOne)
{
    const std::string integrator = GetParam();
    const fs::path dir = temp_dir("checkpoint_" + integrator);
    // Stopped between frames 1 and 2.
    run_straight_and_resumed([&](const fs::path& out) { return scene_json(integrator, out); }, dir);
    for (const char* file : {"frame_00004.vtu", "frames.pvd", "surface.pc2", "surface_00004.obj"}) {
        std::ifstream a(dir / "straight" / file, std::ios::binary), b(dir / "split" / file, std::ios::binary);
        const std::string x{std::istreambuf_iterator<char>(a), {}}, y{std::istreambuf_iterator<char>(b), {}};
        EXPECT_FALSE(x.empty()) << file;
        EXPECT_TRUE(x == y) << file << " differs";
    }
}

INSTANTIATE_TEST_SUITE_P(EveryIntegrator, CheckpointTest,
                         ::testing::ValuesIn(time_integration::available_integrators()));

// With contact the run carries more than its state from step to step: the barrier stiffness
// (chosen at the first contact, doubled as gaps keep closing), whether there was contact, the
// last step's smallest gap, and the records of the smallest gap seen. Without them in the
// checkpoint, the resumed run chose its stiffness afresh: Backward Euler's elastic energy one step
// after resuming differed in the fourth digit. The block falls onto the ground and a box
// descends onto it, so the stiffness is chosen before the interruption.
std::string contact_scene_json(const std::string& integrator, const fs::path& out)
{
    return squeezed_block_scene(integrator, {{"output", {{"directory", out.generic_string()}}}, {"threads", 1}});
}

class ContactCheckpointTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ContactCheckpointTest, ResumedContactRunIsBitIdenticalToAnUninterruptedOne)
{
    const std::string integrator = GetParam();
    double stiffness_at_stop = 0;
    const StraightAndResumed runs = run_straight_and_resumed(
        [&](const fs::path& out) { return contact_scene_json(integrator, out); },
        temp_dir("contact_checkpoint_" + integrator),
        [&](const simulation::Simulation& stopped) { stiffness_at_stop = stopped.model().contact()->stiffness(); });
    const contact::ContactPotential& straight = *runs.straight->model().contact();
    EXPECT_GT(straight.active_pairs(runs.straight->state().q).size(), 0u) << "the scene has no contact";
    EXPECT_EQ(runs.resumed->model().contact()->min_distance_seen(), straight.min_distance_seen());
    EXPECT_GT(stiffness_at_stop, 0);
    EXPECT_EQ(runs.resumed->model().contact()->stiffness(), straight.stiffness());
}

INSTANTIATE_TEST_SUITE_P(ImplicitIntegrators, ContactCheckpointTest,
                         ::testing::Values("backward_euler", "bdf2", "newmark", "implicit_midpoint", "quasi_static"));

// Checkpoints of format version 1 (before the contact state) still resume.
TEST(Checkpoint, AVersion1CheckpointStillResumes)
{
    const fs::path dir = temp_dir("checkpoint_version_1");
    // Version 2 without contact ends its fields with a 0 byte (no contact state); version 1
    // ends before it. The checksum is FNV-1a (64 bits) of everything before it.
    const auto make_version_1 = [&dir](const simulation::Simulation&) {
        const fs::path path = dir / "split" / "checkpoint.bin";
        std::string bytes;
        {
            std::ifstream in(path, std::ios::binary);
            bytes.assign(std::istreambuf_iterator<char>(in), {});
        }
        ASSERT_GT(bytes.size(), 21u);
        std::string body = bytes.substr(0, bytes.size() - 8);
        ASSERT_EQ(body.back(), '\0');
        body.pop_back();
        const std::uint32_t version = 1;
        body.replace(8, sizeof version, reinterpret_cast<const char*>(&version), sizeof version);
        std::uint64_t hash = 14695981039346656037ULL;
        for (const char c : body) {
            hash ^= static_cast<unsigned char>(c);
            hash *= 1099511628211ULL;
        }
        body.append(reinterpret_cast<const char*>(&hash), sizeof hash);
        {
            std::ofstream out(path, std::ios::binary | std::ios::trunc);
            out << body;
        }
        EXPECT_FALSE(simulation::read_checkpoint(path).contact.has_value());
    };
    run_straight_and_resumed([](const fs::path& out) { return scene_json("newmark", out); }, dir, make_version_1);
}

// A distributed run stops when any process asks (RunOptions::any_process): here the stand-in
// for the other ranks asks after step 2 though this process never does, and then the wall-time
// budget of another rank runs out; this process stops with them after the same step, each time
// with the checkpoint only the writing process writes.
TEST(Checkpoint, AStopAnotherProcessAsksForStopsThisOneAfterTheSameStep)
{
    const fs::path dir = temp_dir("checkpoint_any_process");
    auto sim = simulation_from_text(scene_json("backward_euler", dir / "signal"));
    simulation::RunOptions options;
    int polls = 0;
    options.should_stop = [] { return false; };
    options.any_process = [&](bool local) { return local || ++polls == 2; };
    const simulation::RunSummary interrupted = sim->run(options);
    EXPECT_TRUE(interrupted.interrupted);
    EXPECT_EQ(sim->steps_taken(), 2);
    EXPECT_TRUE(fs::exists(dir / "signal" / "checkpoint.bin"));

    // A rank that writes nothing stops as well, without a checkpoint of its own.
    std::string text = scene_json("backward_euler", dir / "budget");
    text.replace(text.find(R"("frame_dt")"), 0, R"("max_wall_seconds": 3600, )");
    auto other = simulation_from_text(text);
    simulation::RunOptions silent;
    silent.write_outputs = false;
    polls = 0;
    silent.any_process = [&](bool local) { return local || ++polls == 3; };
    const simulation::RunSummary out_of_time = other->run(silent);
    EXPECT_TRUE(out_of_time.out_of_time);
    EXPECT_EQ(other->steps_taken(), 3);
    EXPECT_TRUE(out_of_time.checkpoint.empty());
    EXPECT_FALSE(fs::exists(dir / "budget" / "checkpoint.bin"));
}

TEST(Checkpoint, DamagedOrForeignCheckpointsAreRejected)
{
    const fs::path dir = temp_dir("checkpoint_bad");
    auto sim = simulation_from_text(scene_json("bdf2", dir));
    simulation::RunOptions two_steps;
    two_steps.max_steps = 2;
    sim->run(two_steps);
    sim->save_checkpoint(dir / "checkpoint.bin");
    std::string bytes;
    {
        std::ifstream in(dir / "checkpoint.bin", std::ios::binary);
        bytes.assign(std::istreambuf_iterator<char>(in), {});
    }
    auto expect_error = [&](const std::string& contents, const std::string& problem) {
        {
            std::ofstream out(dir / "bad.bin", std::ios::binary);
            out << contents;
        }
        try {
            simulation::read_checkpoint(dir / "bad.bin");
            ADD_FAILURE() << "expected an InputError: " << problem;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(problem), std::string::npos) << e.what();
            EXPECT_NE(std::string(e.what()).find("bad.bin"), std::string::npos) << e.what();
        }
    };
    expect_error("hello", "not a Sinew checkpoint");
    std::string flipped = bytes;
    flipped[bytes.size() / 2] ^= 1;
    expect_error(flipped, "damaged");
    expect_error(bytes.substr(0, bytes.size() - 9), "damaged");

    auto other = simulation_from_text(scene_json("newmark", dir));
    try {
        other->resume(dir / "checkpoint.bin", dir);
        FAIL() << "a bdf2 checkpoint must not resume a newmark scene";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("its integrator is bdf2, the scene's is newmark"), std::string::npos)
            << e.what();
    }
}

// ---- Through the command line, with a real signal --------------------------------------------

TEST(CheckpointCli, SigintCheckpointsAndResumeReachesTheUninterruptedFinalFrame)
{
    SINEW_REQUIRE_CLI();
    const fs::path dir = temp_dir("checkpoint_cli");
    {
        std::ofstream(dir / "scene.json") << scene_json("bdf2", "unused");
    }
    const ProcessResult straight = run_sinew({"run", (dir / "scene.json").string(), "-o", (dir / "a").string(), "-q"});
    ASSERT_EQ(straight.exit_code, 0) << straight.describe();

    const ProcessResult stopped = run_sinew(
        {"run", (dir / "scene.json").string(), "-o", (dir / "b").string(), "-q", "--interrupt-after-steps", "5"});
    ASSERT_TRUE(stopped.exited_normally()) << stopped.describe();
    EXPECT_EQ(stopped.exit_code, 130) << stopped.describe();
    EXPECT_NE(stopped.err.find("interrupted by SIGINT at step 5"), std::string::npos) << stopped.describe();
    EXPECT_NE(stopped.err.find("--resume " + (dir / "b").string()), std::string::npos) << stopped.describe();
    ASSERT_TRUE(fs::exists(dir / "b" / "checkpoint.bin"));
    EXPECT_FALSE(fs::exists(dir / "b" / "frame_00004.vtu")) << "the run stopped before its last frame";

    const ProcessResult resumed =
        run_sinew({"run", (dir / "scene.json").string(), "--resume", (dir / "b").string(), "-q"});
    ASSERT_EQ(resumed.exit_code, 0) << resumed.describe();
    for (const char* file : {"frame_00004.vtu", "frame_00002.vtu", "frames.pvd", "surface.pc2"})
        EXPECT_TRUE(read_text(dir / "a" / file) == read_text(dir / "b" / file)) << file << " differs";
}

}  // namespace
}  // namespace sinew::testing
