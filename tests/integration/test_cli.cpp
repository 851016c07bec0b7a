// The `sinew` program as a user meets it: bad input of every kind is rejected with exit
// status 1 (2 for usage mistakes) and a message that names the file and, where it can, the
// line or the JSON path; never a crash or a hang. Then the informational subcommands.

#include <sinew/materials/material.hpp>
#include <sinew/optimization/linear_solver.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/load_scene.hpp>
#include <sinew/time_integration/time_integrator.hpp>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <csignal>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

/// tests/data/scenes/<name>: the bad-input fixtures.
fs::path scene_fixture(const std::string& name)
{
    return test_data("scenes/" + name);
}

// ---------------------------------------------------------------------------------------------
// The helper the table relies on: a crash, a hang and the exit status must each be seen as such.

TEST(CliRunProcess, CapturesStdoutStderrAndExitStatusWithoutAShell)
{
    const ProcessResult r = run_process(
        {"/bin/sh", "-c", "printf 'out %s' \"$0\"; printf err >&2; exit 7", "two words; $HOME *"});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 7);
    EXPECT_EQ(r.out, "out two words; $HOME *");  // the argument arrived verbatim
    EXPECT_EQ(r.err, "err");
}

TEST(CliRunProcess, ReportsDeathBySignal)
{
    const ProcessResult r = run_process({"/bin/sh", "-c", "kill -SEGV $$"});
    EXPECT_FALSE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.signal, SIGSEGV) << r.describe();
    EXPECT_FALSE(r.timed_out);
}

TEST(CliRunProcess, KillsAHangAndItsChildrenAtTheTimeout)
{
    // The shell's child `sleep` holds the pipes too: the whole process group must go.
    const ProcessResult r =
        run_process({"/bin/sh", "-c", "sleep 30 & sleep 30; wait"}, std::chrono::milliseconds(300));
    EXPECT_TRUE(r.timed_out) << r.describe();
    EXPECT_FALSE(r.exited_normally());
    EXPECT_LT(r.seconds, 5.0) << r.describe();
}

TEST(CliRunProcess, ThrowsWhenTheProgramCannotStart)
{
    EXPECT_THROW(run_process({"/nonexistent/program"}), std::runtime_error);
}

// ---------------------------------------------------------------------------------------------
// The bad-input table

constexpr int BAD_INPUT = 1;
constexpr int USAGE = 2;

/// One bad invocation. In `arguments`, "{fixture}" becomes the path of `fixture` in
/// tests/data/scenes/ and "{tmp}" a fresh temporary folder holding a regular file `a_file` and
/// an empty folder `folder.mesh`.
struct BadInput {
    std::string name;                     ///< the test's name
    std::vector<std::string> arguments;   ///< after `sinew`
    std::string fixture;                  ///< file in tests/data/scenes/, or ""
    int exit_status;                      ///< BAD_INPUT or USAGE
    std::vector<std::string> stderr_has;  ///< each must appear in stderr
};

std::ostream& operator<<(std::ostream& out, const BadInput& row)
{
    return out << row.name;
}

/// validate / run / info of a fixture, expecting BAD_INPUT and these stderr substrings.
BadInput validate(std::string name, std::string fixture, std::vector<std::string> stderr_has)
{
    return {std::move(name),
            {"validate", "{fixture}"},
            std::move(fixture),
            BAD_INPUT,
            std::move(stderr_has)};
}
BadInput run(std::string name, std::string fixture, std::vector<std::string> stderr_has)
{
    return {std::move(name),
            {"run", "{fixture}", "-o", "{tmp}/out", "-q"},
            std::move(fixture),
            BAD_INPUT,
            std::move(stderr_has)};
}
BadInput info(std::string name, std::string fixture, std::vector<std::string> stderr_has)
{
    return {std::move(name),
            {"info", "{fixture}"},
            std::move(fixture),
            BAD_INPUT,
            std::move(stderr_has)};
}
BadInput usage(std::string name, std::vector<std::string> arguments,
               std::vector<std::string> stderr_has)
{
    return {std::move(name), std::move(arguments), "", USAGE, std::move(stderr_has)};
}

const std::vector<BadInput>& bad_inputs()
{
    static const std::vector<BadInput> rows = {
        // JSON syntax: the file, the line and the column.
        validate("SyntaxMissingComma", "syntax_missing_comma.json",
                 {"syntax_missing_comma.json:4:", "column", "invalid JSON"}),
        validate("SyntaxTrailingComma", "syntax_trailing_comma.json",
                 {"syntax_trailing_comma.json:7:", "column"}),
        validate("SyntaxComment", "syntax_comment.json", {"syntax_comment.json:6:", "column"}),
        validate("SyntaxNaNLiteral", "syntax_nan.json", {"syntax_nan.json:4:", "column"}),
        validate("SyntaxInvalidUtf8", "bad_utf8.json", {"bad_utf8.json:4:", "column"}),
        validate("EmptyFile", "empty.json", {"empty.json:1:", "end of input"}),
        // 1e999 overflows a double: it must be an error naming where it is, not a silent inf.
        validate("NumberOverflow", "number_overflow.json", {"number_overflow.json:4:", "1e999"}),
        // Structure and values: the file and the JSON path.
        validate("SceneIsAnArray", "array_scene.json", {"array_scene.json: /: expected an object"}),
        validate(
            "DuplicateKey", "duplicate_key.json",
            {"duplicate_key.json: /materials/0/youngs_modulus", "duplicate key 'youngs_modulus'"}),
        validate("UnknownKeyWithHint", "unknown_key.json",
                 {"unknown_key.json: /materials/0/youngs_modulos", "unknown key",
                  "did you mean 'youngs_modulus'"}),
        validate("WrongType", "wrong_type.json",
                 {"wrong_type.json: /time/dt", "expected a number, got a string"}),
        validate("PoissonRatioHalf", "poisson_half.json",
                 {"poisson_half.json: /materials/0/poisson_ratio", "< 0.5"}),
        validate("PoissonRatioAboveHalf", "poisson_above_half.json",
                 {"poisson_above_half.json: /materials/0/poisson_ratio", "0.7"}),
        validate("YoungsModulusZero", "youngs_zero.json",
                 {"youngs_zero.json: /materials/0/youngs_modulus", "> 0"}),
        validate("YoungsModulusNegative", "youngs_negative.json",
                 {"youngs_negative.json: /materials/0/youngs_modulus", "> 0"}),
        validate("TimeStepZero", "dt_zero.json", {"dt_zero.json: /time/dt", "> 0"}),
        validate("TimeStepNegative", "dt_negative.json", {"dt_negative.json: /time/dt", "> 0"}),
        validate("FailurePolicyUnknown", "on_not_converged_unknown.json",
                 {"on_not_converged_unknown.json: /time/on_not_converged", "'ignore' is not one of: stop, continue"}),
        validate("WallTimeBudgetNegative", "max_wall_seconds_negative.json",
                 {"max_wall_seconds_negative.json: /time/max_wall_seconds", "must be ≥ 0"}),
        validate(
            "UnknownMaterialModel", "unknown_model.json",
            {"unknown_model.json: /materials/0/model", "'neo_hooke' is not one of", "neo_hookean"}),
        validate("FrameDtNotAMultipleOfDt", "frame_dt_not_multiple.json",
                 {"frame_dt_not_multiple.json: /time/frame_dt", "multiple"}),
        // Checks that need the mesh: still the scene file and the JSON path.
        validate("SelectorSelectsNothing", "selects_nothing.json",
                 {"selects_nothing.json: /fixed/0/select", "selects no vertex"}),
        validate("RegionTagDoesNotExist", "no_such_region.json",
                 {"no_such_region.json: /materials/0/select/regions", "no region 7"}),
        validate("RegionNameDoesNotExist", "no_such_region_name.json",
                 {"no_such_region_name.json: /materials/0/select/regions", "'steel'"}),
        validate("VertexIndexOutOfRange", "index_out_of_range.json",
                 {"index_out_of_range.json: /fixed/0/select/indices", "1000", "out of range"}),
        // The mesh file a scene names: that file, and the line where it can.
        validate("MeshFileMissing", "missing_mesh_file.json",
                 {"no_such_mesh.mesh", "does not exist"}),
        validate("MeshWithDegenerateTet", "degenerate_tet.json",
                 {"degenerate_tet.mesh", "tet 1", "degenerate"}),
        validate("MeshTruncated", "truncated_mesh.json",
                 {"truncated.mesh:8:", "unexpected end of file"}),
        // The scene file itself missing or not a file.
        {"SceneFileMissing",
         {"validate", "{tmp}/no_such_scene.json"},
         "",
         BAD_INPUT,
         {"no_such_scene.json", "cannot open"}},
        {"SceneFileIsAFolder", {"validate", "{tmp}/folder.mesh"}, "", BAD_INPUT, {"folder.mesh"}},
        // `run` rejects the same input before writing anything.
        run("RunSyntaxError", "syntax_missing_comma.json", {"syntax_missing_comma.json:4:"}),
        run("RunPoissonRatioHalf", "poisson_half.json",
            {"poisson_half.json: /materials/0/poisson_ratio"}),
        run("RunSelectorSelectsNothing", "selects_nothing.json",
            {"selects_nothing.json: /fixed/0/select", "selects no vertex"}),
        run("RunRegionDoesNotExist", "no_such_region.json",
            {"no_such_region.json: /materials/0/select/regions"}),
        run("RunMeshWithDegenerateTet", "degenerate_tet.json",
            {"degenerate_tet.mesh", "degenerate"}),
        // Output folders that cannot be written.
        {"RunOutputUnwritable",
         {"run", "{fixture}", "-o", "/proc/x", "-q"},
         "valid.json",
         BAD_INPUT,
         {"/proc/x", "cannot"}},
        {"RunOutputUnderARegularFile",
         {"run", "{fixture}", "-o", "{tmp}/a_file/out", "-q"},
         "valid.json",
         BAD_INPUT,
         {"a_file", "cannot"}},
        // `sinew info` on files that are not (good) meshes.
        info("InfoDegenerateTet", "degenerate_tet.mesh",
             {"degenerate_tet.mesh", "tet 1", "degenerate"}),
        info("InfoTruncatedMesh", "truncated.mesh",
             {"truncated.mesh:8:", "unexpected end of file"}),
        info("InfoNotMeditText", "garbage.mesh", {"garbage.mesh:1:", "not an ASCII MEDIT mesh"}),
        info("InfoEmptyMesh", "empty.mesh", {"empty.mesh", "empty"}),
        info("InfoUnsupportedExtension", "not_a_mesh.txt",
             {"not_a_mesh.txt", "unsupported mesh file extension '.txt'"}),
        info("InfoOnASceneFile", "valid.json",
             {"valid.json", "unsupported mesh file extension '.json'"}),
        {"InfoMeshMissing",
         {"info", "{tmp}/no_such.msh"},
         "",
         BAD_INPUT,
         {"no_such.msh", "does not exist"}},
        {"InfoOnAFolder", {"info", "{tmp}/folder.mesh"}, "", BAD_INPUT, {"folder.mesh", "folder"}},
        // Usage mistakes: exit status 2 and a pointer to --help.
        usage("NoArguments", {}, {"subcommand"}),
        usage("UnknownSubcommand", {"frobnicate"}, {"frobnicate"}),
        usage("UnknownSubcommandWithArguments", {"rn", "scene.json"}, {"'rn'"}),
        usage("RunWithoutScene", {"run"}, {"scene is required"}),
        usage("RunUnknownOption", {"run", "scene.json", "--bogus"}, {"--bogus"}),
        usage("RunZeroSteps", {"run", "scene.json", "--steps", "0"}, {"--steps", "0"}),
        usage("RunStepsNotANumber", {"run", "scene.json", "--steps", "many"}, {"--steps"}),
        usage("RunNegativeThreads", {"run", "scene.json", "--threads", "-1"}, {"--threads"}),
        usage("InfoWithoutMesh", {"info"}, {"mesh is required"}),
        usage("ListWithExtraArgument", {"list", "extra"}, {"extra"}),
        usage("DocsUnknownTopic", {"docs", "nonsense"}, {"nonsense"}),
    };
    return rows;
}

class CliBadInput : public ::testing::TestWithParam<BadInput> {};

TEST_P(CliBadInput, FailsCleanlyNamingTheProblem)
{
    SINEW_REQUIRE_CLI();
    const BadInput& row = GetParam();
    const fs::path tmp = temp_dir("bad_input");
    std::ofstream(tmp / "a_file") << "a regular file, not a folder\n";
    fs::create_directories(tmp / "folder.mesh");
    std::vector<std::string> arguments;
    for (std::string argument : row.arguments) {
        for (const auto& [key, value] :
             {std::pair<std::string, std::string>{"{fixture}", scene_fixture(row.fixture).string()},
              {"{tmp}", tmp.string()}})
            if (const auto at = argument.find(key); at != std::string::npos)
                argument.replace(at, key.size(), value);
        arguments.push_back(argument);
    }
    if (!row.fixture.empty()) {
        ASSERT_TRUE(fs::exists(scene_fixture(row.fixture))) << scene_fixture(row.fixture);
    }

    const ProcessResult r = run_sinew(arguments, std::chrono::seconds(20), tmp);
    ASSERT_TRUE(r.exited_normally()) << "crashed or hung:\n" << r.describe();
    EXPECT_EQ(r.exit_code, row.exit_status) << r.describe();
    for (const std::string& expected : row.stderr_has)
        EXPECT_THAT(r.err, HasSubstr(expected)) << r.describe();
    // Internals must not leak into a user's message.
    for (const char* leak : {"json.exception", "terminate called", "what():", "std::", "Assertion"})
        EXPECT_THAT(r.err, Not(HasSubstr(leak))) << r.describe();
    if (row.exit_status == BAD_INPUT) {
        EXPECT_EQ(r.err.rfind("error: ", 0), 0u) << "stderr should start with 'error: '\n"
                                                 << r.describe();
        EXPECT_EQ(r.out, "") << "nothing belongs on stdout when the input is bad\n" << r.describe();
    } else {
        EXPECT_THAT(r.err, HasSubstr("--help")) << r.describe();
    }
    // A run rejected for its input writes no output at all.
    if (!row.arguments.empty() && row.arguments.front() == "run" && row.exit_status == BAD_INPUT) {
        EXPECT_FALSE(fs::exists(tmp / "out")) << "a rejected run left " << tmp / "out";
    }
}

INSTANTIATE_TEST_SUITE_P(Cli, CliBadInput, ::testing::ValuesIn(bad_inputs()),
                         [](const ::testing::TestParamInfo<BadInput>& param_info) {
                             return param_info.param.name;
                         });

TEST(CliBadInputTable, CoversTheRequiredCasesAndEveryFixture)
{
    const auto& rows = bad_inputs();
    EXPECT_GE(rows.size(), 25u);
    // Every fixture in tests/data/scenes/ is used by some row (a fixture nobody runs is dead).
    std::set<std::string> used;
    for (const BadInput& row : rows) used.insert(row.fixture);
    for (const auto& entry : fs::directory_iterator(test_data("scenes"))) {
        const std::string name = entry.path().filename().string();
        if (name == "README.md") continue;
        // Mesh fixtures referenced only through a scene count as used by that scene's row.
        const bool referenced =
            used.count(name) > 0 ||
            std::any_of(used.begin(), used.end(), [&](const std::string& fixture) {
                return !fixture.empty() &&
                       read_text(scene_fixture(fixture)).find(name) != std::string::npos;
            });
        EXPECT_TRUE(referenced) << "tests/data/scenes/" << name
                                << " is used by no row of the bad-input table";
    }
}

TEST(CliFixtures, TheValidBaseSceneIsValid)
{
    // Each bad fixture is valid.json with one thing broken; so valid.json itself must pass.
    SINEW_REQUIRE_CLI();
    const ProcessResult r = run_sinew({"validate", scene_fixture("valid.json").string()});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_THAT(r.out, HasSubstr("valid (12 vertices, 12 tets")) << r.describe();
}

// ---------------------------------------------------------------------------------------------
// What works

TEST(Cli, VersionPrintsTheProjectVersion)
{
    SINEW_REQUIRE_CLI();
    const ProcessResult r = run_sinew({"--version"});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_EQ(r.out, std::string("sinew ") + SINEW_VERSION + "\n") << r.describe();
}

TEST(Cli, HelpListsEverySubcommand)
{
    SINEW_REQUIRE_CLI();
    const ProcessResult r = run_sinew({"--help"});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    for (const char* sub : {"run", "validate", "info", "list", "docs", "render", "plot", "capture-synth", "fit", "sweep"})
        EXPECT_THAT(r.out, HasSubstr(sub));
}

TEST(Cli, ListNamesEveryMaterialIntegratorAndSolver)
{
    SINEW_REQUIRE_CLI();
    const ProcessResult r = run_sinew({"list"});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    // Each name at the start of its own indented line, not merely somewhere in the text
    // ("neo_hookean" is inside "neo_hookean_isochoric").
    auto listed = [&](const std::string& name) {
        return std::regex_search(r.out, std::regex("(^|\n)  " + name + "( |\n)"));
    };
    const std::vector<std::string> materials = materials::available_materials();
    ASSERT_FALSE(materials.empty());
    for (const std::string& name : materials)
        EXPECT_TRUE(listed(name)) << "material " << name << "\n" << r.out;
    for (const std::string& name : time_integration::available_integrators())
        EXPECT_TRUE(listed(name)) << "integrator " << name << "\n" << r.out;
    for (const std::string& name : optimization::available_linear_solvers())
        EXPECT_TRUE(listed(name)) << "linear solver " << name << "\n" << r.out;
    for (const char* extension : {".mesh", ".msh", ".node", ".ele"})
        EXPECT_TRUE(listed(extension)) << extension;
}

TEST(Cli, ValidatePrintsTheSceneWithEveryDefaultFilledIn)
{
    SINEW_REQUIRE_CLI();
    const fs::path scene = scene_fixture("valid.json");
    const ProcessResult r = run_sinew({"validate", scene.string(), "--print"});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    nlohmann::json printed;
    ASSERT_NO_THROW(printed = nlohmann::json::parse(r.out)) << r.describe();

    // What the user wrote is kept ...
    EXPECT_EQ(printed["materials"][0]["model"], "neo_hookean");
    EXPECT_EQ(printed["materials"][0]["youngs_modulus"].get<double>(), 1e5);
    EXPECT_EQ(printed["time"]["dt"].get<double>(), 0.01);
    EXPECT_EQ(printed["time"]["duration"].get<double>(), 0.02);
    // ... and what they left out is filled in with the spec's defaults.
    EXPECT_EQ(printed["name"], "scene");
    EXPECT_EQ(printed["time"]["integrator"], "backward_euler");
    EXPECT_EQ(printed["time"]["frame_dt"].get<double>(), 0.0);
    EXPECT_EQ(printed["time"]["mass"], "lumped");
    EXPECT_EQ(printed["materials"][0]["density"].get<double>(), 1000.0);
    EXPECT_EQ(printed["materials"][0]["select"]["all"], true);
    EXPECT_EQ(printed["loads"]["gravity"], nlohmann::json::array({0, -9.81, 0}));
    EXPECT_EQ(printed["solver"]["method"], "newton");
    EXPECT_TRUE(printed["solver"]["line_search"].contains("alpha_max")) << printed.dump(2);
    EXPECT_EQ(printed["output"]["directory"], "results");
    EXPECT_EQ(printed["threads"], 0);
    // Exactly the library's completion of the file.
    EXPECT_EQ(printed, scene::complete_scene_json(scene::read_json_file(scene)));

    // The filled-in scene is itself a valid scene that prints the same.
    const fs::path tmp = temp_dir("print");
    std::ofstream(tmp / "filled.json") << r.out;
    const ProcessResult again = run_sinew({"validate", (tmp / "filled.json").string(), "--print"});
    ASSERT_TRUE(again.exited_normally()) << again.describe();
    EXPECT_EQ(again.exit_code, 0) << again.describe();
    EXPECT_EQ(again.out, r.out);
}

TEST(Cli, DocsSceneIsTheCheckedInReference)
{
    SINEW_REQUIRE_CLI();
    const std::string reference = read_text(source_dir() / "docs" / "scene.md");
    ASSERT_FALSE(reference.empty()) << "docs/scene.md is missing";
    const ProcessResult r = run_sinew({"docs", "scene"});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_TRUE(r.out == reference)
        << "docs/scene.md is stale: regenerate it with `sinew docs scene -o docs/scene.md`";

    const fs::path tmp = temp_dir("docs");
    const ProcessResult to_file = run_sinew({"docs", "scene", "-o", (tmp / "scene.md").string()});
    ASSERT_TRUE(to_file.exited_normally()) << to_file.describe();
    ASSERT_EQ(to_file.exit_code, 0) << to_file.describe();
    EXPECT_EQ(to_file.out, "");
    EXPECT_TRUE(read_text(tmp / "scene.md") == reference);
}

TEST(Cli, QuietRunOfAValidScenePrintsNothing)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("quiet");
    const ProcessResult r =
        run_sinew({"run", scene_fixture("valid.json").string(), "-o", (tmp / "out").string(), "-q"},
                  std::chrono::seconds(30), tmp);
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_EQ(r.out, "") << r.describe();
    EXPECT_EQ(r.err, "") << r.describe();
    EXPECT_TRUE(fs::exists(tmp / "out" / "summary.json"));
    // The scene's own output folder ("results", relative to the working directory) is unused.
    EXPECT_FALSE(fs::exists(tmp / "results"));
}

TEST(Cli, RunReportsWhereTheResultsAre)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("loud");
    const ProcessResult r =
        run_sinew({"run", scene_fixture("valid.json").string(), "-o", (tmp / "out").string()},
                  std::chrono::seconds(30), tmp);
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("12 vertices, 12 tets")) << r.describe();
    EXPECT_THAT(r.err, HasSubstr((tmp / "out").string())) << r.describe();
    EXPECT_THAT(r.err, HasSubstr("frames.pvd")) << r.describe();
}

// A quasi-static body that nothing holds sideways has a singular Newton matrix: the run says so
// once, with what to do, since its equilibrium is not unique. A held body's run says nothing.
TEST(Cli, AQuasiStaticBodyLeftFreeToSlideIsWarnedAboutOnce)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = temp_dir("free_quasi_static");
    std::ofstream(tmp / "free.json") << R"({
        "mesh": {"box": {"min": [-0.05, 0.0002, -0.05], "max": [0.05, 0.0402, 0.05], "cells": [3, 1, 3]}},
        "materials": [{"model": "stable_neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.4, "density": 1000}],
        "contact": {"obstacles": [{"plane": {"point": [0, 0, 0], "normal": [0, 1, 0]}}]},
        "time": {"integrator": "quasi_static", "dt": 0.01, "duration": 0.03}
    })";
    const ProcessResult free =
        run_sinew({"run", (tmp / "free.json").string(), "-o", (tmp / "free").string(), "-q"}, std::chrono::seconds(30), tmp);
    ASSERT_EQ(free.exit_code, 0) << free.describe();
    const std::string warning = "nothing holds the body against some rigid motion";
    EXPECT_THAT(free.err, HasSubstr("step 1: the Newton matrix was singular")) << free.describe();
    EXPECT_EQ(free.err.find(warning), free.err.rfind(warning)) << "warned once: " << free.describe();
    ASSERT_NE(free.err.find(warning), std::string::npos) << free.describe();

    const fs::path held_scene = source_dir() / "examples" / "01_cantilever" / "quasi_static.json";
    if (!fs::exists(held_scene)) GTEST_SKIP() << held_scene << " is not in this tree";
    const ProcessResult held =
        run_sinew({"run", held_scene.string(), "-o", (tmp / "held").string(), "-q"}, std::chrono::seconds(60), tmp);
    ASSERT_EQ(held.exit_code, 0) << held.describe();
    EXPECT_EQ(held.err, "") << held.describe();
}

std::optional<long> count_after(const std::string& text, const std::string& label)
{
    std::smatch match;
    if (!std::regex_search(text, match, std::regex("\n  " + label + " +([0-9]+)")))
        return std::nullopt;
    return std::stol(match[1]);
}

TEST(Cli, InfoOfASmallTestMesh)
{
    SINEW_REQUIRE_CLI();
    // tests/data/mesh/two_tets.mesh: 5 vertices, two tets sharing a face (so 6 boundary faces),
    // regions 3 and 5.
    const ProcessResult r = run_sinew({"info", test_data("mesh/two_tets.mesh").string()});
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    EXPECT_EQ(count_after(r.out, "vertices"), 5) << r.out;
    EXPECT_EQ(count_after(r.out, "tets"), 2) << r.out;
    EXPECT_EQ(count_after(r.out, "boundary faces"), 6) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\n +3 +1 tets"))) << r.out;
    EXPECT_TRUE(std::regex_search(r.out, std::regex("\n +5 +1 tets"))) << r.out;
}

/// The rows of the shared mesh README's summary table for tet meshes Sinew reads:
/// (file, vertices, tets, boundary triangles).
struct ReadmeCounts {
    std::string file;
    long vertices, tets, boundary;
};

std::vector<ReadmeCounts> shared_readme_counts(const std::string& readme)
{
    std::vector<ReadmeCounts> rows;
    std::istringstream in(readme);
    auto number = [](std::string cell) -> std::optional<long> {
        std::erase(cell, ',');
        std::erase(cell, ' ');
        if (cell.empty() ||
            !std::all_of(cell.begin(), cell.end(), [](unsigned char c) { return std::isdigit(c); }))
            return std::nullopt;
        return std::stol(cell);
    };
    for (std::string line; std::getline(in, line);) {
        if (line.rfind("| ", 0) != 0) continue;
        std::vector<std::string> cells;
        std::stringstream row(line.substr(1));
        for (std::string cell; std::getline(row, cell, '|');) cells.push_back(cell);
        if (cells.size() < 6) continue;
        // "| file | format | V | T | other cells | B | bytes | ASCII? |"
        std::string file = std::regex_replace(cells[0], std::regex("^ +| +$"), "");
        if (const auto plus = file.find(" + "); plus != std::string::npos)
            file = file.substr(0, plus);  // .node + .ele
        const std::string extension = fs::path(file).extension().string();
        if (extension != ".mesh" && extension != ".msh" && extension != ".node") continue;
        const auto v = number(cells[2]), t = number(cells[3]), b = number(cells[5]);
        if (v && t && b) rows.push_back({file, *v, *t, *b});
    }
    return rows;
}

TEST(Cli, InfoPrintsTheSharedMeshReadmeCounts)
{
    SINEW_REQUIRE_CLI();
    SINEW_REQUIRE_SHARED_MESH(readme, "README.md");
    const std::vector<ReadmeCounts> rows = shared_readme_counts(read_text(readme));
    ASSERT_GE(rows.size(), 10u) << "the README's summary table was not understood";
    for (const ReadmeCounts& row : rows) {
        SCOPED_TRACE(row.file);
        const fs::path mesh = readme.parent_path() / row.file;
        if (!fs::exists(mesh)) {
            ADD_FAILURE() << mesh << " is in the README but not in the folder";
            continue;
        }
        const ProcessResult r = run_sinew({"info", mesh.string()}, std::chrono::seconds(30));
        ASSERT_TRUE(r.exited_normally()) << r.describe();
        ASSERT_EQ(r.exit_code, 0) << r.describe();
        EXPECT_EQ(count_after(r.out, "vertices"), row.vertices) << r.out;
        EXPECT_EQ(count_after(r.out, "tets"), row.tets) << r.out;
        EXPECT_EQ(count_after(r.out, "boundary faces"), row.boundary) << r.out;
    }
}

}  // namespace
}  // namespace sinew::testing
