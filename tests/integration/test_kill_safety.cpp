// Kill-safety: `sinew run` killed with SIGKILL at random moments (no handler runs, nothing is
// flushed) leaves only complete files: every frame, surface, table, cache, summary and
// checkpoint in the output folder reads back whole, whenever the kill came. Resuming from the
// last checkpoint after the kills finishes the run with the same bytes as a run never killed.

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>
#include <regex>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/read_surface.hpp>
#include <sinew/output/point_cache.hpp>
#include <sinew/simulation/checkpoint.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// Small enough that a step takes a few milliseconds, long enough (300 frames, each with every
// output and a checkpoint) that a kill lands in the middle of writing something.
constexpr int kCells[3] = {10, 2, 2};
constexpr int kNumVertices = (kCells[0] + 1) * (kCells[1] + 1) * (kCells[2] + 1);

std::string scene_json(const fs::path& out)
{
    return fmt::format(R"({{
        "mesh": {{"box": {{"min": [0, 0, 0], "max": [0.5, 0.1, 0.1], "cells": [{}, {}, {}]}}}},
        "materials": [{{"model": "neo_hookean", "youngs_modulus": 2e5, "poisson_ratio": 0.4, "density": 1000}}],
        "fixed": [{{"select": {{"side": "x_min"}}}}],
        "time": {{"integrator": "backward_euler", "dt": 0.004, "duration": 1.2}},
        "output": {{"directory": "{}", "pc2": true, "checkpoint_every": 1}}
    }})",
                       kCells[0], kCells[1], kCells[2], out.generic_string());
}

std::string slurp(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::vector<std::string> split_fields(const std::string& line, char separator)
{
    std::vector<std::string> parts;
    std::stringstream in(line);
    for (std::string part; std::getline(in, part, separator);) parts.push_back(part);
    return parts;
}

// The temporary files of write_file_atomically (".<name>.XXXXXX"): a kill between their
// creation and the rename leaves one behind, beside an intact previous version of <name>.
bool is_atomic_write_leftover(const fs::path& file)
{
    static const std::regex pattern(R"(\..+\.[A-Za-z0-9]{6})");
    return std::regex_match(file.filename().string(), pattern);
}

// Every file in `dir` reads back whole. Returns the number of atomic-write leftovers seen.
int check_every_file(const fs::path& dir)
{
    int leftovers = 0;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir)) {
        const fs::path file = entry.path();
        const std::string name = file.filename().string();
        SCOPED_TRACE(file.string());
        if (is_atomic_write_leftover(file)) {
            ++leftovers;
            continue;
        }
        const std::string ext = file.extension().string();
        if (ext == ".vtu") {
            mesh::TetMesh frame;
            EXPECT_NO_THROW(frame = mesh::read_mesh(file));
            EXPECT_EQ(frame.num_vertices(), kNumVertices);
            EXPECT_TRUE(frame.X.allFinite());
        } else if (ext == ".obj") {
            mesh::SurfaceMesh surface;
            EXPECT_NO_THROW(surface = mesh::read_surface(file));
            EXPECT_GT(surface.F.rows(), 0);
        } else if (ext == ".pvd") {
            const std::string text = slurp(file);
            EXPECT_NE(text.find("</VTKFile>"), std::string::npos) << "frames.pvd is not closed";
            static const std::regex reference(R"(file="([^"]+)\")");
            for (auto it = std::sregex_iterator(text.begin(), text.end(), reference); it != std::sregex_iterator(); ++it)
                EXPECT_TRUE(fs::exists(dir / (*it)[1].str())) << "frames.pvd names a missing " << (*it)[1].str();
        } else if (name == "stats.csv") {
            std::ifstream in(file);
            std::string header;
            if (!std::getline(in, header)) {
                ADD_FAILURE() << "stats.csv has no header";
                continue;
            }
            const std::size_t columns = split_fields(header, ',').size();
            int expected_step = 1;
            for (std::string line; std::getline(in, line);) {
                const std::vector<std::string> cells = split_fields(line, ',');
                EXPECT_EQ(cells.size(), columns) << "a short row: " << line;
                if (!cells.empty()) {
                    EXPECT_EQ(cells[0], std::to_string(expected_step)) << line;
                }
                ++expected_step;
            }
        } else if (ext == ".json") {
            nlohmann::json summary;
            EXPECT_NO_THROW(summary = nlohmann::json::parse(slurp(file))) << "summary.json does not parse";
        } else if (ext == ".bin") {
            simulation::Checkpoint c;
            EXPECT_NO_THROW(c = simulation::read_checkpoint(file));
            EXPECT_EQ(c.num_vertices, kNumVertices);
        } else if (ext == ".pc2") {
            output::PointCache cache;
            EXPECT_NO_THROW(cache = output::PointCache::read(file));
            EXPECT_GT(cache.num_frames(), 0);
        } else {
            ADD_FAILURE() << "an output file the test does not know how to check: " << name;
        }
    }
    return leftovers;
}

TEST(KillSafety, RunsKilledAtRandomMomentsLeaveOnlyCompleteFilesAndResumeToTheSameResult)
{
    SINEW_REQUIRE_CLI();
    const fs::path dir = temp_dir("kill_safety");
    const fs::path killed = dir / "killed", reference = dir / "reference";
    fs::create_directories(killed);
    const fs::path scene = dir / "scene.json";
    std::ofstream(scene) << scene_json(killed);

    const ProcessResult whole = run_sinew({"run", scene.string(), "-o", reference.string(), "--quiet"}, 120s);
    ASSERT_EQ(whole.exit_code, 0) << whole.describe();
    // A kill later than this would find the run finished.
    const auto run_time = std::chrono::milliseconds(static_cast<long>(1000 * whole.seconds));

    // Fixed seed: the same kill times on every run of the suite.
    std::mt19937 random(20261213);
    // Kills from start-up (before any step) to a sixth of a whole run in: a dozen kills do not
    // finish the run even when the machine's load changes between the runs.
    std::uniform_int_distribution<long> delay_ms(40, std::max<long>(80, run_time.count() / 6));
    int kills = 0, leftovers = 0;
    for (int attempt = 0; attempt < 16; ++attempt) {
        std::vector<std::string> command = {"run", scene.string(), "-o", killed.string(), "--quiet"};
        if (fs::exists(killed / "checkpoint.bin")) {
            command.push_back("--resume");
            command.push_back(killed.string());
        }
        const ProcessResult r = run_sinew(command, std::chrono::milliseconds(delay_ms(random)));
        if (r.exited_normally()) {
            ASSERT_EQ(r.exit_code, 0) << r.describe();
            break;  // finished before the kill
        }
        ASSERT_TRUE(r.timed_out) << r.describe();
        ++kills;
        leftovers += check_every_file(killed);
        if (HasFailure()) FAIL() << "after kill " << kills << " (" << r.seconds << " s into the run)";
    }
    EXPECT_GE(kills, 4) << "the runs finished before most kills: the scene is too short to test anything";

    const ProcessResult rest =
        run_sinew({"run", scene.string(), "-o", killed.string(), "--quiet", "--resume", killed.string()}, 120s);
    ASSERT_EQ(rest.exit_code, 0) << rest.describe();
    check_every_file(killed);
    const std::string last = fmt::format("frame_{:05d}.vtu", 300);
    ASSERT_TRUE(fs::exists(reference / last));
    EXPECT_EQ(slurp(killed / last), slurp(reference / last)) << "the resumed run ends elsewhere";
    EXPECT_EQ(slurp(killed / "surface.pc2"), slurp(reference / "surface.pc2"));
    RecordProperty("kills", kills);
    RecordProperty("atomic_write_leftovers", leftovers);
}

}  // namespace
}  // namespace sinew::testing
