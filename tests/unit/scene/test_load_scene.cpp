#include <sinew/scene/load_scene.hpp>

#include <fstream>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/scene/json_reader.hpp>
#include <sinew/scene/scene_spec.hpp>

#include "support/paths.hpp"

namespace sinew::scene {
namespace {

const char* MINIMAL = R"({
  "mesh": {"box": {"max": [1, 0.1, 0.1], "cells": [10, 1, 1]}},
  "materials": [{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3}]
})";

json minimal() { return parse_json(MINIMAL, "<test>"); }

/// The message of the SceneError thrown for `document`, or "" if none was thrown.
std::string scene_error(const json& document)
{
    try {
        scene_from_json(document);
    } catch (const SceneError& e) {
        return e.what();
    }
    return "";
}

TEST(LoadScene, MinimalSceneGetsEveryDefault)
{
    const Scene scene = scene_from_json(minimal());
    ASSERT_TRUE(scene.mesh.box);
    EXPECT_EQ(scene.mesh.box->cells, Vec3i(10, 1, 1));
    EXPECT_EQ(scene.mesh.box->min_corner, Vec3::Zero());
    EXPECT_EQ(scene.time.integrator, "backward_euler");
    EXPECT_EQ(scene.gravity, Vec3(0, -9.81, 0));
    EXPECT_EQ(scene.materials.at(0).density.value, 1000);
    EXPECT_EQ(scene.materials.at(0).elements.kind, Selector::Kind::ALL);
    EXPECT_EQ(scene.integrator_options.optimizer.tolerance, optimization::OptimizerSettings{}.tolerance);
    EXPECT_EQ(scene.integrator_options.optimizer.line_search.sufficient_decrease, 1e-4);
    EXPECT_EQ(scene.integrator_options.optimizer.line_search.shrink, 0.5);
    EXPECT_EQ(scene.integrator_options.optimizer.line_search.alpha_max, 1.0);
}

struct BadScene {
    std::string label;
    std::function<void(json&)> edit;
    std::string path;     ///< the JSON path the message must name
    std::string problem;  ///< a phrase the message must contain
};

// Bad content: each edit of a valid scene gives a SceneError naming the JSON path and what is
// wrong.
TEST(LoadScene, BadContentNamesTheJsonPath)
{
    const std::vector<BadScene> table = {
        {"poisson 0.5", [](json& j) { j["materials"][0]["poisson_ratio"] = 0.5; }, "/materials/0/poisson_ratio", "< 0.5"},
        {"poisson 0.7", [](json& j) { j["materials"][0]["poisson_ratio"] = 0.7; }, "/materials/0/poisson_ratio", "< 0.5"},
        {"negative E", [](json& j) { j["materials"][0]["youngs_modulus"] = -1; }, "/materials/0/youngs_modulus", "> 0"},
        {"dt zero", [](json& j) { j["time"]["dt"] = 0; }, "/time/dt", "> 0"},
        {"dt negative", [](json& j) { j["time"]["dt"] = -0.1; }, "/time/dt", "> 0"},
        {"unknown key", [](json& j) { j["materials"][0]["densty"] = 1; }, "/materials/0/densty", "did you mean 'density'"},
        {"unknown top key", [](json& j) { j["solvr"] = json::object(); }, "/solvr", "did you mean 'solver'"},
        {"wrong type", [](json& j) { j["time"]["duration"] = "long"; }, "/time/duration", "expected a number"},
        {"unknown model", [](json& j) { j["materials"][0]["model"] = "jelly"; }, "/materials/0/model", "neo_hookean"},
        {"missing mesh", [](json& j) { j.erase("mesh"); }, "/mesh", "required"},
        {"two meshes", [](json& j) { j["mesh"]["file"] = "a.msh"; }, "/mesh", "exactly one of file, box"},
        {"no materials", [](json& j) { j["materials"] = json::array(); }, "/materials", "at least 1"},
        {"half a pair", [](json& j) { j["materials"][0].erase("poisson_ratio"); }, "/materials/0", "needs 'poisson_ratio'"},
        {"both pairs", [](json& j) { j["materials"][0]["mu"] = 1; j["materials"][0]["lambda"] = 1; }, "/materials/0", "not both"},
        {"vec3 size", [](json& j) { j["loads"]["gravity"] = json::array({0, 1}); }, "/loads/gravity", "3 numbers"},
        {"cells fraction", [](json& j) { j["mesh"]["box"]["cells"][1] = 1.5; }, "/mesh/box/cells/1", "integer"},
        {"frame_dt", [](json& j) { j["time"]["frame_dt"] = 0.015; }, "/time/frame_dt", "multiple of dt"},
        {"tolerance", [](json& j) { j["solver"]["tolerance"] = 0; }, "/solver/tolerance", "> 0"},
        {"shrink", [](json& j) { j["solver"]["line_search"]["shrink"] = 1; }, "/solver/line_search/shrink", "< 1"},
        {"iterations", [](json& j) { j["solver"]["max_iterations"] = 2.5; }, "/solver/max_iterations", "integer"},
        {"selector", [](json& j) { j["fixed"] = json::array({{{"select", json::object()}}}); }, "/fixed/0/select", "exactly one of"},
        {"side", [](json& j) { j["fixed"] = json::array({{{"select", {{"side", "top"}}}}}); }, "/fixed/0/select/side", "x_min"},
        {"keyframes", [](json& j) {
             j["prescribed"] = json::array({{{"select", {{"all", true}}},
                                             {"keyframes", json::array({{{"time", 1}}, {{"time", 0.5}}})}}});
         }, "/prescribed/0/keyframes/1/time", "increase"},
        {"not an object", [](json& j) { j = json::array(); }, "/", "expected an object"},
        {"integrator", [](json& j) { j["time"]["integrator"] = "rk4"; }, "/time/integrator", "backward_euler"},
        {"threads", [](json& j) { j["threads"] = -1; }, "/threads", "≥ 0"},
    };
    for (const BadScene& row : table) {
        json document = minimal();
        row.edit(document);
        const std::string message = scene_error(document);
        ASSERT_FALSE(message.empty()) << row.label << ": accepted";
        EXPECT_NE(message.find(row.path + ":"), std::string::npos) << row.label << ": " << message;
        EXPECT_NE(message.find(row.problem), std::string::npos) << row.label << ": " << message;
    }
}

TEST(JsonReader, SyntaxErrorsNameLineAndColumn)
{
    try {
        parse_json("{\n  \"a\": 1,\n  \"b\": [1, 2,,]\n}", "scene.json");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_EQ(e.line(), 3);
        EXPECT_NE(std::string(e.what()).find("scene.json:3: column"), std::string::npos) << e.what();
    }
}

TEST(JsonReader, DuplicateKeysAreErrorsWithTheirPath)
{
    try {
        parse_json(R"({"materials": [{"model": "a"}, {"model": "b", "model": "c"}]})", "<test>");
        FAIL();
    } catch (const SceneError& e) {
        EXPECT_EQ(e.json_path(), "/materials/1/model");
        EXPECT_NE(std::string(e.what()).find("duplicate key 'model'"), std::string::npos) << e.what();
    }
}

TEST(LoadScene, FileErrorsNameTheFile)
{
    const auto dir = testing::temp_dir("scene");
    EXPECT_THROW(load_scene(dir / "missing.json"), InputError);
    std::ofstream(dir / "bad.json") << R"({"mesh": {"box": {"max": [1,1,1], "cells": [1,1,1]}}, "materials": [{"model": "stvk", "mu": 1, "lambda": 1, "colour": 3}]})";
    try {
        load_scene(dir / "bad.json");
        FAIL();
    } catch (const SceneError& e) {
        const std::string message = e.what();
        EXPECT_NE(message.find("bad.json: /materials/0/colour:"), std::string::npos) << message;
    }
    std::ofstream(dir / "relative.json") << R"({"mesh": {"file": "sub/m.msh"}, "materials": [{"model": "stvk", "mu": 1, "lambda": 1}]})";
    EXPECT_EQ(*load_scene(dir / "relative.json").mesh.file, dir / "sub/m.msh");
}

// docs/scene.md is generated from the spec; it must not drift from it.
TEST(SceneSpec, ReferencePageIsUpToDate)
{
    std::ifstream in(testing::source_dir() / "docs" / "scene.md");
    ASSERT_TRUE(in) << "docs/scene.md is missing: run `build/bin/sinew docs scene -o docs/scene.md`";
    std::stringstream buffer;
    buffer << in.rdbuf();
    EXPECT_EQ(buffer.str(), scene_reference_markdown())
        << "docs/scene.md is stale: run `build/bin/sinew docs scene -o docs/scene.md`";
}

}  // namespace
}  // namespace sinew::scene
