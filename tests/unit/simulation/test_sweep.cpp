// Parameter sweeps: the --set grammar, the documents of each run and their errors at the
// pointer, and a serial 2 × 2 sweep whose sweep.csv rows are checked against the run folders
// and an independent simulation of one combination.

#include <sinew/simulation/sweep.hpp>

#include <algorithm>
#include <fstream>
#include <sstream>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/read_vtk.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/simulation/simulation.hpp>

#include "support/paths.hpp"

namespace sinew::simulation {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using ::testing::HasSubstr;

fs::path cantilever() { return testing::test_data("distributed/cantilever.json"); }

std::vector<std::vector<std::string>> read_csv(const fs::path& path)
{
    std::ifstream in(path);
    std::vector<std::vector<std::string>> rows;
    std::string line;
    while (std::getline(in, line)) {
        std::vector<std::string> row;
        std::stringstream fields(line);
        std::string field;
        while (std::getline(fields, field, ',')) row.push_back(field);
        rows.push_back(row);
    }
    return rows;
}

std::string scene_error_path(const std::function<void()>& body)
{
    try {
        body();
    } catch (const SceneError& e) {
        return e.json_path() + " | " + e.what();
    }
    return "no error";
}

TEST(Sweep, SetArgumentsParseAsJsonValuesSplitAtTopLevelCommas)
{
    const SweepAxis numbers = parse_sweep_axis("/materials/0/youngs_modulus=1e5, 2e5,3");
    EXPECT_EQ(numbers.pointer, "/materials/0/youngs_modulus");
    ASSERT_EQ(numbers.values.size(), 3u);
    EXPECT_EQ(numbers.values[0].get<double>(), 1e5);
    EXPECT_EQ(numbers.values[2].get<int>(), 3);
    const SweepAxis mixed = parse_sweep_axis(R"(/loads/gravity=[0,-9.81,0],[0,0,-1.5])");
    ASSERT_EQ(mixed.values.size(), 2u);
    EXPECT_EQ(mixed.values[1], json::parse("[0, 0, -1.5]"));
    const SweepAxis words = parse_sweep_axis(R"(/time/integrator=backward_euler,"bdf2",true)");
    ASSERT_EQ(words.values.size(), 3u);
    EXPECT_EQ(words.values[0], json("backward_euler"));  // not JSON: the word itself
    EXPECT_EQ(words.values[1], json("bdf2"));
    EXPECT_EQ(words.values[2], json(true));
    const SweepAxis quoted = parse_sweep_axis(R"(/name="a,b",c)");
    ASSERT_EQ(quoted.values.size(), 2u);
    EXPECT_EQ(quoted.values[0], json("a,b"));

    auto message = [](const std::string& argument) {
        try {
            (void)parse_sweep_axis(argument);
        } catch (const Error& e) {
            return std::string(e.what());
        }
        return std::string("no error");
    };
    EXPECT_THAT(message("/time/dt"), HasSubstr("expected POINTER=VALUE"));
    EXPECT_THAT(message("time/dt=1"), HasSubstr("'time/dt' is not a JSON pointer"));
    EXPECT_THAT(message("/time/dt=0.1,,0.2"), HasSubstr("value 2 of 3 is empty"));
    EXPECT_THAT(message("/a/~2=1"), HasSubstr("not a valid JSON pointer"));
}

TEST(Sweep, CombinationsVaryTheLastAxisFastest)
{
    const std::vector<SweepAxis> axes = {parse_sweep_axis("/a=1,2"), parse_sweep_axis("/b=x,y,z")};
    const std::vector<std::vector<int>> c = sweep_combinations(axes);
    ASSERT_EQ(c.size(), 6u);
    EXPECT_EQ(c[0], (std::vector<int>{0, 0}));
    EXPECT_EQ(c[1], (std::vector<int>{0, 1}));
    EXPECT_EQ(c[3], (std::vector<int>{1, 0}));
    EXPECT_EQ(c[5], (std::vector<int>{1, 2}));
    EXPECT_EQ(sweep_run_name(7, 6), "run_007");
    EXPECT_EQ(sweep_run_name(12, 1500), "run_0012");
    EXPECT_EQ(describe_choice(axes, c[5]), R"(/a=2, /b="z")");
}

TEST(Sweep, DocumentsSetTheKeysAndBadPointersAreNamed)
{
    const json base = scene::read_json_file(cantilever());
    const std::vector<SweepAxis> axes = {parse_sweep_axis("/materials/0/youngs_modulus=2e6"),
                                         parse_sweep_axis("/time/max_splits=2")};
    const json d = sweep_document(base, axes, {0, 0});
    EXPECT_EQ(d["materials"][0]["youngs_modulus"].get<double>(), 2e6);
    EXPECT_EQ(d["time"]["max_splits"].get<int>(), 2);  // a key the scene left out
    EXPECT_EQ(d["time"]["dt"], base["time"]["dt"]);

    auto error = [&](const std::string& argument) {
        return scene_error_path([&] { (void)sweep_document(base, {parse_sweep_axis(argument)}, {0}); });
    };
    EXPECT_THAT(error("/materials/3/youngs_modulus=1"),
                HasSubstr("/materials/3/youngs_modulus | /materials/3/youngs_modulus: --set: the scene has no /materials/3"));
    EXPECT_THAT(error("/materials/x=1"), HasSubstr("/materials is an array of 1 entries, 'x' is not an index"));
    EXPECT_THAT(error("/bogus/deeper/key=1"), HasSubstr("the scene has no /bogus"));
    EXPECT_THAT(error("/name/x=1"), HasSubstr("/name is a string, not an object or array"));
}

TEST(Sweep, BadValuesAndUnknownKeysStopTheSweepBeforeAnyRunNamingThePointer)
{
    const fs::path out = testing::temp_dir("sweep_bad_value");
    SweepOptions options;
    options.output = out;
    const std::string bad_value = scene_error_path([&] {
        (void)run_sweep(cantilever(), {parse_sweep_axis("/time/dt=0.01,abc")}, options, Ensemble{});
    });
    EXPECT_THAT(bad_value, HasSubstr("/time/dt | "));
    EXPECT_THAT(bad_value, HasSubstr("cantilever.json"));
    EXPECT_THAT(bad_value, HasSubstr("run_001: /time/dt=\"abc\""));
    const std::string unknown = scene_error_path(
        [&] { (void)run_sweep(cantilever(), {parse_sweep_axis("/time/dtt=0.01")}, options, Ensemble{}); });
    EXPECT_THAT(unknown, HasSubstr("/time/dtt"));
    EXPECT_FALSE(fs::exists(out / "run_000")) << "nothing runs before every combination is checked";
    EXPECT_THROW((void)run_sweep(cantilever(), {parse_sweep_axis("/time/dt=0.01"), parse_sweep_axis("/time/dt=0.02")},
                                 options, Ensemble{}),
                 Error);
}

TEST(Sweep, TwoByTwoGridWritesFourRunsAndTheirRows)
{
    const fs::path out = testing::temp_dir("sweep_grid");
    const std::vector<SweepAxis> axes = {parse_sweep_axis("/materials/0/youngs_modulus=1e6,3e6"),
                                         parse_sweep_axis("/time/dt=0.01,0.02")};
    SweepOptions options;
    options.output = out;
    options.max_steps = 2;
    options.threads = 1;
    int progress = 0;
    options.on_run = [&](const SweepRunResult& r, int finished) {
        EXPECT_EQ(r.run, progress);
        EXPECT_EQ(finished, ++progress);
    };
    const std::vector<SweepRunResult> runs = run_sweep(cantilever(), axes, options, Ensemble{});
    EXPECT_EQ(progress, 4);
    write_sweep_csv(out / "sweep.csv", axes, runs);

    const auto rows = read_csv(out / "sweep.csv");
    ASSERT_EQ(rows.size(), 5u);
    EXPECT_EQ(rows[0], (std::vector<std::string>{"run", "/materials/0/youngs_modulus", "/time/dt", "status", "steps",
                                                 "newton_iterations", "wall_seconds", "final_energy", "rank",
                                                 "message"}));
    const double E[] = {1e6, 1e6, 3e6, 3e6};
    const double dt[] = {0.01, 0.02, 0.01, 0.02};
    for (int k = 0; k < 4; ++k) {
        const std::vector<std::string>& row = rows[static_cast<std::size_t>(k + 1)];
        const fs::path folder = out / sweep_run_name(k, 4);
        EXPECT_EQ(row[0], sweep_run_name(k, 4));
        EXPECT_EQ(std::stod(row[1]), E[k]);
        EXPECT_EQ(std::stod(row[2]), dt[k]);
        EXPECT_EQ(row[3], "ok");
        EXPECT_EQ(row[4], "2");
        for (const char* file : {"frames.pvd", "stats.csv", "summary.json", "frame_00002.vtu"})
            EXPECT_TRUE(fs::exists(folder / file)) << folder / file;
        // Newton iterations: the run's own stats.csv, summed.
        const auto stats = read_csv(folder / "stats.csv");
        const auto column = std::find(stats[0].begin(), stats[0].end(), "iterations") - stats[0].begin();
        long iterations = 0;
        for (std::size_t s = 1; s < stats.size(); ++s) iterations += std::stol(stats[s][static_cast<std::size_t>(column)]);
        EXPECT_EQ(std::stol(row[5]), iterations);
        EXPECT_GT(iterations, 2);
        EXPECT_EQ(runs[static_cast<std::size_t>(k)].newton_iterations, iterations);
        EXPECT_GT(std::stod(row[6]), 0.0);
    }
    // Run 3 (E = 3e6, dt = 0.02) simulated on its own: the same final energy and positions.
    scene::Scene scene = scene::load_scene(cantilever());
    scene.materials[0].youngs_modulus->value = 3e6;
    scene.time.dt = 0.02;
    scene.threads = 1;
    Simulation simulation(scene);
    for (int s = 0; s < 2; ++s) ASSERT_TRUE(simulation.step().ok());
    const double energy = simulation.model().potential().value(simulation.state().q) +
                          simulation.model().mass().kinetic_energy(simulation.state().v);
    EXPECT_EQ(std::stod(rows[4][7]), energy);
    EXPECT_EQ(runs[3].final_energy, energy);
    const Points X = mesh::read_vtu(out / "run_003" / "frame_00002.vtu").X;
    for (Eigen::Index v = 0; v < X.rows(); ++v)
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(X(v, c), simulation.state().q[3 * v + c], 1e-12);
    // The moduli took effect (same dt, other E: other positions) and so did dt (the runs' times).
    const Points soft = mesh::read_vtu(out / "run_001" / "frame_00002.vtu").X;
    EXPECT_GT((soft - X).cwiseAbs().maxCoeff(), 1e-4);
    for (int k = 0; k < 4; ++k) {
        const json summary = scene::read_json_file(out / sweep_run_name(k, 4) / "summary.json");
        EXPECT_DOUBLE_EQ(summary["simulated_time"].get<double>(), 2 * dt[k]) << k;
    }
}

}  // namespace
}  // namespace sinew::simulation
