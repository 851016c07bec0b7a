// Examples are tests: every examples/*/*.json scene is found on disk (a new example is tested
// without touching this file), validated and run, shortened, through the real `sinew` program,
// and its outputs are checked. Every example folder has a README banner.

#include <sinew/scene/load_scene.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

constexpr int SHORT_RUN_STEPS = 3;

std::vector<std::string> lines_of(const std::string& text)
{
    std::vector<std::string> lines;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);) lines.push_back(line);
    return lines;
}

std::vector<std::string> split(const std::string& line, char separator)
{
    std::vector<std::string> cells;
    std::stringstream in(line);
    for (std::string cell; std::getline(in, cell, separator);) cells.push_back(cell);
    if (!line.empty() && line.back() == separator) cells.emplace_back();
    return cells;
}

fs::path examples_dir()
{
    return source_dir() / "examples";
}

/// Every example folder (examples/*/), sorted.
std::vector<fs::path> example_folders()
{
    std::vector<fs::path> folders;
    if (!fs::is_directory(examples_dir())) return folders;
    for (const auto& entry : fs::directory_iterator(examples_dir()))
        if (entry.is_directory()) folders.push_back(entry.path());
    std::sort(folders.begin(), folders.end());
    return folders;
}

/// Every scene, as "NN_folder/file.json" relative to examples/, sorted.
std::vector<std::string> example_scenes()
{
    std::vector<std::string> scenes;
    for (const fs::path& folder : example_folders())
        for (const auto& entry : fs::directory_iterator(folder))
            if (entry.is_regular_file() && entry.path().extension() == ".json")
                scenes.push_back(fs::relative(entry.path(), examples_dir()).generic_string());
    std::sort(scenes.begin(), scenes.end());
    return scenes;
}

/// How an example is run. Most run SHORT_RUN_STEPS steps; example 04 exists to show forward
/// Euler blowing up where Backward Euler does not, so both of its scenes run in full.
enum class Expectation { SHORT_RUN, FULL_RUN_DIVERGES, FULL_RUN };

const std::map<std::string, Expectation>& special_examples()
{
    static const std::map<std::string, Expectation> special = {
        {"04_explicit_vs_implicit/forward_euler.json", Expectation::FULL_RUN_DIVERGES},
        {"04_explicit_vs_implicit/backward_euler.json", Expectation::FULL_RUN},
    };
    return special;
}

Expectation expectation_of(const std::string& scene)
{
    const auto it = special_examples().find(scene);
    return it == special_examples().end() ? Expectation::SHORT_RUN : it->second;
}

/// What the run's outputs must say, from the scene itself (as the library reads it).
struct Expected {
    int steps = 0;   ///< steps actually taken (all of them unless it diverges)
    int frames = 0;  ///< frames written, frame 0 included
    bool diverged = false;
};

/// The frames Simulation::run writes for `steps` steps: frame 0, then every steps_per_frame-th
/// step and the last one.
int frames_for(int steps, int steps_per_frame)
{
    int frames = 1;
    for (int k = 1; k <= steps; ++k)
        if (k % steps_per_frame == 0 || k == steps) ++frames;
    return frames;
}

int steps_per_frame(const scene::Scene& scene)
{
    return scene.time.frame_dt > 0
               ? std::max(1, static_cast<int>(std::llround(scene.time.frame_dt / scene.time.dt)))
               : 1;
}

int total_steps(const scene::Scene& scene)
{
    return std::max(1, static_cast<int>(std::llround(scene.time.duration / scene.time.dt)));
}

/// The output folder of a run holds only complete files that agree with its summary: every
/// frame the .pvd lists exists and is a whole .vtu, there is one .obj per frame, stats.csv has a
/// header and one row per step, and no temporary file (".name.XXXXXX") is left behind.
void expect_consistent_outputs(const fs::path& out, const nlohmann::json& summary,
                               const scene::Scene& scene)
{
    const int steps = summary.value("steps", -1);
    const int frames = summary.value("frames", -1);
    const int vertices = summary.value("vertices", -1);
    ASSERT_GE(steps, 0) << summary.dump(2);
    ASSERT_GE(frames, 1) << summary.dump(2);

    // stats.csv: a header, then one row per step, numbered from 1, none of them diverged.
    if (scene.output.stats) {
        const std::vector<std::string> lines = lines_of(read_text(out / "stats.csv"));
        ASSERT_EQ(lines.size(), static_cast<std::size_t>(steps) + 1) << out / "stats.csv";
        const std::vector<std::string> header = split(lines[0], ',');
        ASSERT_GE(header.size(), 3u);
        EXPECT_EQ(header[0], "step");
        const auto status_column =
            std::find(header.begin(), header.end(), "status") - header.begin();
        for (int k = 1; k <= steps; ++k) {
            const std::vector<std::string> row = split(lines[k], ',');
            ASSERT_EQ(row.size(), header.size()) << "stats.csv line " << k + 1 << ": " << lines[k];
            EXPECT_EQ(row[0], std::to_string(k)) << "stats.csv line " << k + 1;
            if (status_column < static_cast<long>(row.size())) {
                EXPECT_NE(row[status_column], "diverged") << "stats.csv line " << k + 1;
            }
        }
    }

    // frames.pvd: the frames, in order, each a complete .vtu of the whole mesh.
    if (scene.output.vtu) {
        const std::string pvd = read_text(out / "frames.pvd");
        ASSERT_THAT(pvd, HasSubstr("</VTKFile>")) << out / "frames.pvd";
        std::vector<std::string> listed;
        const std::regex dataset("file=\"([^\"]+)\"");
        for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset);
             it != std::sregex_iterator(); ++it)
            listed.push_back((*it)[1]);
        ASSERT_EQ(listed.size(), static_cast<std::size_t>(frames)) << pvd;
        for (std::size_t i = 0; i < listed.size(); ++i) {
            char expected_name[32];
            std::snprintf(expected_name, sizeof expected_name, "frame_%05zu.vtu", i);
            EXPECT_EQ(listed[i], expected_name);
            const std::string vtu = read_text(out / listed[i]);
            ASSERT_FALSE(vtu.empty()) << out / listed[i] << " is missing or empty";
            EXPECT_TRUE(vtu.ends_with("</VTKFile>\n")) << out / listed[i] << " is incomplete";
            EXPECT_THAT(vtu, HasSubstr("NumberOfPoints=\"" + std::to_string(vertices) + "\""))
                << out / listed[i];
        }
    }

    // One boundary surface per frame.
    if (scene.output.obj) {
        for (int i = 0; i < frames; ++i) {
            char name[32];
            std::snprintf(name, sizeof name, "surface_%05d.obj", i);
            const std::string obj = read_text(out / name);
            EXPECT_THAT(obj, HasSubstr("\nf ")) << out / name << " is missing or has no faces";
        }
    }

    for (const auto& entry : fs::directory_iterator(out))
        EXPECT_NE(entry.path().filename().string().front(), '.')
            << "temporary file left behind: " << entry.path();
}

class ExampleScene : public ::testing::TestWithParam<std::string> {
protected:
    fs::path scene_path() const { return examples_dir() / GetParam(); }
};

TEST_P(ExampleScene, Validates)
{
    SINEW_REQUIRE_CLI();
    const ProcessResult r =
        run_sinew({"validate", scene_path().string()}, std::chrono::seconds(30));
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_THAT(r.out, HasSubstr(": valid (")) << r.describe();
}

TEST_P(ExampleScene, Runs)
{
    SINEW_REQUIRE_CLI();
    const scene::Scene scene = scene::load_scene(scene_path());
    const Expectation expectation = expectation_of(GetParam());
    const fs::path tmp = temp_dir("run");
    const fs::path out = tmp / "out";

    std::vector<std::string> arguments = {"run", scene_path().string(), "-o", out.string(), "-q"};
    Expected expected;
    if (expectation == Expectation::SHORT_RUN) {
        arguments.insert(arguments.end(), {"--steps", std::to_string(SHORT_RUN_STEPS)});
        expected.steps = std::min(SHORT_RUN_STEPS, total_steps(scene));
    } else {
        expected.steps = total_steps(scene);
    }
    expected.frames = frames_for(expected.steps, steps_per_frame(scene));
    expected.diverged = expectation == Expectation::FULL_RUN_DIVERGES;

    const ProcessResult r = run_sinew(arguments, std::chrono::seconds(120), tmp);
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    const std::string summary_text = read_text(out / "summary.json");
    ASSERT_FALSE(summary_text.empty()) << "no summary.json in " << out << "\n" << r.describe();
    nlohmann::json summary;
    ASSERT_NO_THROW(summary = nlohmann::json::parse(summary_text)) << summary_text;

    if (expected.diverged) {
        // It stops early with exit status 3 and says so; what it wrote up to then is intact.
        EXPECT_EQ(r.exit_code, 3) << r.describe();
        EXPECT_THAT(r.err, HasSubstr("diverged")) << r.describe();
        EXPECT_THAT(r.err, HasSubstr(out.string()))
            << "the message should say where the frames are\n"
            << r.describe();
        EXPECT_EQ(summary.value("diverged", false), true) << summary.dump(2);
        const int at = summary.value("diverged_at_step", -1);
        EXPECT_GE(at, 1) << summary.dump(2);
        EXPECT_LE(at, expected.steps) << summary.dump(2);
        EXPECT_EQ(summary.value("steps", -1), at - 1) << "steps taken before the divergence\n"
                                                      << summary.dump(2);
        EXPECT_LT(summary.value("steps", -1), expected.steps) << "it was expected to diverge\n"
                                                              << summary.dump(2);
        EXPECT_THAT(summary.value("message", std::string()), HasSubstr("diverged"));
        // Frame 0 and every complete frame before the failed step.
        EXPECT_EQ(summary.value("frames", -1), 1 + (at - 1) / steps_per_frame(scene))
            << summary.dump(2);
        EXPECT_TRUE(fs::exists(out / "frame_00000.vtu"));
    } else {
        EXPECT_EQ(r.exit_code, 0) << r.describe();
        EXPECT_EQ(r.err, "") << "a quiet run that converges prints nothing\n" << r.describe();
        EXPECT_EQ(summary.value("steps", -1), expected.steps) << summary.dump(2);
        EXPECT_EQ(summary.value("frames", -1), expected.frames) << summary.dump(2);
        EXPECT_GE(summary.value("frames", -1), 2) << summary.dump(2);
        EXPECT_EQ(summary.value("not_converged_steps", -1), 0) << summary.dump(2);
        EXPECT_EQ(summary.value("diverged", true), false) << summary.dump(2);
    }
    EXPECT_EQ(summary.value("integrator", std::string()), scene.time.integrator);
    EXPECT_GT(summary.value("vertices", 0), 0);
    EXPECT_GT(summary.value("tets", 0), 0);
    expect_consistent_outputs(out, summary, scene);
}

INSTANTIATE_TEST_SUITE_P(Examples, ExampleScene, ::testing::ValuesIn(example_scenes()),
                         [](const ::testing::TestParamInfo<std::string>& param_info) {
                             const std::string& scene = param_info.param;
                             std::string name = scene.substr(0, scene.size() - 5);  // drop ".json"
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

TEST(Examples, AreFoundOnDisk)
{
    // Guards the discovery itself: a wrong path would otherwise test nothing, silently.
    EXPECT_GE(example_folders().size(), 4u) << examples_dir();
    for (const fs::path& folder : example_folders()) {
        const bool has_scene =
            std::any_of(fs::directory_iterator(folder), fs::directory_iterator(),
                        [](const auto& e) { return e.path().extension() == ".json"; });
        EXPECT_TRUE(has_scene) << folder << " has no scene (.json)";
    }
    // The scenes with special expectations still exist (a rename would silently make them
    // ordinary three-step runs).
    for (const auto& [scene, expectation] : special_examples())
        EXPECT_TRUE(fs::exists(examples_dir() / scene)) << scene;
}

TEST(Examples, EveryFolderHasAReadmeBanner)
{
    const auto scenes = example_scenes();
    for (const fs::path& folder : example_folders()) {
        SCOPED_TRACE(folder.string());
        const fs::path readme = folder / "README.md";
        ASSERT_TRUE(fs::exists(readme)) << readme << " is missing";
        const std::string text = read_text(readme);
        for (const char* heading : {"What it shows", "How to run", "What to expect"})
            EXPECT_THAT(text, HasSubstr(heading)) << readme;
        // "How to run" shows every scene of the folder.
        const std::string after_how = text.substr(std::min(text.find("How to run"), text.size()));
        for (const std::string& scene : scenes)
            if (fs::path(scene).parent_path() == folder.filename()) {
                EXPECT_THAT(after_how, HasSubstr("examples/" + scene))
                    << readme << " does not show how to run it";
            }
    }
}

}  // namespace
}  // namespace sinew::testing

// An example-less checkout (or a wrong path) is reported by Examples.AreFoundOnDisk.
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(ExampleScene);
