// The same scene gives the same bits with 1 and 2 threads, and across repeated runs: element
// loops run in a fixed colour order and every sum has a fixed blocking. Checked on the state,
// and on every file `sinew run` writes (only wall-clock figures may differ).

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/common/parallel.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

VecX run_with_threads(int threads)
{
    auto sim = testing::simulation_from_text(fmt::format(R"({{
      "mesh": {{"box": {{"max": [1, 0.1, 0.1], "cells": [12, 2, 2]}}}},
      "materials": [{{"model": "stable_neo_hookean", "youngs_modulus": 1e6, "poisson_ratio": 0.45}},
                    {{"model": "neo_hookean", "youngs_modulus": 5e6, "poisson_ratio": 0.3,
                      "select": {{"sphere": {{"center": [0.5, 0.05, 0.05], "radius": 0.2}}}}}}],
      "fixed": [{{"select": {{"side": "x_min"}}}}],
      "time": {{"dt": 0.02, "duration": 1}},
      "threads": {}
    }})", threads));
    // The scene's limit holds while the simulation lives (else "one thread" would be all).
    if (threads == 1) {
        EXPECT_EQ(max_threads(), 1u);
    }
    for (int step = 0; step < 6; ++step) EXPECT_TRUE(sim->step().ok());
    return sim->state().q;
}

TEST(Determinism, SameBitsWithOneAndTwoThreadsAndAcrossRuns)
{
    const VecX one = run_with_threads(1);
    const VecX two = run_with_threads(2);
    const VecX again = run_with_threads(2);
    EXPECT_TRUE(one == two) << "max difference " << (one - two).cwiseAbs().maxCoeff();
    EXPECT_TRUE(two == again);
}

namespace fs = std::filesystem;

std::string slurp(const fs::path& path)
{
    std::ifstream in(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

// stats.csv without its wall-clock columns (named *_seconds).
std::string timeless_stats(const fs::path& path)
{
    std::ifstream in(path);
    std::string line, out;
    std::set<std::size_t> timed;
    for (bool header = true; std::getline(in, line); header = false) {
        std::stringstream cells(line);
        std::size_t c = 0;
        for (std::string cell; std::getline(cells, cell, ','); ++c) {
            if (header && cell.find("seconds") != std::string::npos) timed.insert(c);
            if (!timed.count(c)) out += cell + ",";
        }
        out += "\n";
    }
    return out;
}

// summary.json without its wall-clock figures and the thread count.
nlohmann::json timeless_summary(const fs::path& path)
{
    nlohmann::json j = nlohmann::json::parse(slurp(path));
    for (const char* key : {"wall_seconds", "steps_per_second", "threads"}) j.erase(key);
    return j;
}

TEST(Determinism, EveryOutputFileIsTheSameWithOneAndTwoThreads)
{
    SINEW_REQUIRE_CLI();
    const fs::path dir = testing::temp_dir("determinism_files");
    const fs::path scene = dir / "scene.json";
    std::ofstream(scene) << R"({
      "mesh": {"box": {"max": [0.6, 0.1, 0.1], "cells": [12, 2, 2]}},
      "materials": [{"model": "neo_hookean", "youngs_modulus": 2e5, "poisson_ratio": 0.45}],
      "fixed": [{"select": {"side": "x_min"}}],
      "time": {"dt": 0.01, "duration": 0.1},
      "output": {"pc2": true, "msh": true}
    })";
    for (const char* threads : {"1", "2"}) {
        const testing::ProcessResult r = testing::run_sinew(
            {"run", scene.string(), "-o", (dir / threads).string(), "--threads", threads, "--quiet"});
        ASSERT_EQ(r.exit_code, 0) << r.describe();
    }
    int compared = 0;
    for (const fs::directory_entry& entry : fs::directory_iterator(dir / "1")) {
        const std::string name = entry.path().filename().string();
        SCOPED_TRACE(name);
        ASSERT_TRUE(fs::exists(dir / "2" / name));
        if (name == "stats.csv")
            EXPECT_EQ(timeless_stats(dir / "1" / name), timeless_stats(dir / "2" / name));
        else if (name == "summary.json")
            EXPECT_EQ(timeless_summary(dir / "1" / name), timeless_summary(dir / "2" / name));
        else
            EXPECT_TRUE(slurp(entry.path()) == slurp(dir / "2" / name)) << "differs byte for byte";
        ++compared;
    }
    EXPECT_GE(compared, 35);  // 11 frames × (vtu, obj, msh), the pvd, the caches and tables
}

}  // namespace
}  // namespace sinew
