// Heterogeneous material parameters (simulation/material_parameters.hpp): per-tet values from
// expressions of the centroid, from mesh cell arrays and from parameter files (CSV or VTU),
// several models in one body, the model's own parameters without a Lamé pair, the fields
// written for ParaView, and the bad inputs that must fail with the file and line or JSON path.

#include <cmath>
#include <fstream>

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/materials/lame.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/output/vtu_writer.hpp>
#include <sinew/simulation/frame_fields.hpp>
#include <sinew/simulation/model.hpp>

#include "support/paths.hpp"
#include "support/scene_fixture.hpp"

namespace sinew {
namespace {

namespace fs = std::filesystem;

/// A 1 × 0.2 × 0.2 bar of 5 × 1 × 1 cubes (30 tets) with these material entries.
std::string fields_bar_scene(const std::string& materials)
{
    return fmt::format(R"~({{
      "mesh": {{"box": {{"max": [1, 0.2, 0.2], "cells": [5, 1, 1]}}}},
      "materials": [{}],
      "fixed": [{{"select": {{"side": "x_min"}}}}]
    }})~", materials);
}

simulation::Model bar_model(const std::string& materials)
{
    return simulation::Model(testing::scene_from_text(fields_bar_scene(materials)));
}

const VecX& cell_field(const simulation::Model& model, const std::string& name)
{
    for (const simulation::ParameterField& f : model.parameter_fields())
        if (f.name == name) return f.values;
    throw Error("no field " + name);
}

Vec3 centroid(const mesh::TetMesh& mesh, int e)
{
    Vec3 c = Vec3::Zero();
    for (int a = 0; a < 4; ++a) c += mesh.X.row(mesh.T(e, a)).transpose() / 4;
    return c;
}

/// The message of the SceneError or InputError that building `materials` throws.
std::string fields_failure(const std::string& materials)
{
    try {
        (void)bar_model(materials);
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

TEST(MaterialFields, ExpressionOfTheCentroidGivesEachTetItsStiffness)
{
    const simulation::Model model = bar_model(
        R"~({"model": "neo_hookean", "youngs_modulus": "1e5 * (1 + 9 * (x > 0.6))", "poisson_ratio": 0.3,
            "density": "1000 + 500 * x"})~");
    const VecX& mu = cell_field(model, "parameter_mu");
    const VecX& shear = cell_field(model, "shear_modulus");
    const double soft = materials::lame_from_young_poisson(1e5, 0.3).mu;
    for (int e = 0; e < model.mesh().num_tets(); ++e) {
        const Vec3 c = centroid(model.mesh(), e);
        EXPECT_NEAR(mu[e], c.x() > 0.6 ? 10 * soft : soft, 1e-9 * soft) << e;
        EXPECT_EQ(shear[e], mu[e]);
        EXPECT_NEAR(model.density()[e], 1000 + 500 * c.x(), 1e-9);
    }
}

TEST(MaterialFields, TissueModelsSideBySideKeepTheirOwnParameters)
{
    const simulation::Model model = bar_model(R"~(
        {"model": "mooney_rivlin", "parameters": {"c10": 2e3, "c01": "1e3 * (1 + y)", "kappa": 5e4}},
        {"model": "holzapfel_gasser_ogden", "youngs_modulus": 3e4, "poisson_ratio": 0.45,
         "parameters": {"k1": 1e4, "k2": 2.0, "fibre_x": "-y", "fibre_y": "x", "fibre_z": 0},
         "select": {"half_space": {"point": [0.5, 0, 0], "normal": [-1, 0, 0]}}})~");
    const VecX& c01 = cell_field(model, "parameter_c01");
    const VecX& k1 = cell_field(model, "parameter_k1");
    const VecX& fibre_y = cell_field(model, "parameter_fibre_y");
    int mooney = 0, fibred = 0;
    for (int e = 0; e < model.mesh().num_tets(); ++e) {
        const Vec3 c = centroid(model.mesh(), e);
        if (c.x() >= 0.5) {
            ++fibred;
            EXPECT_TRUE(std::isnan(c01[e]));
            EXPECT_EQ(k1[e], 1e4);
            EXPECT_NEAR(fibre_y[e], c.x(), 1e-12);
        } else {
            ++mooney;
            EXPECT_NEAR(c01[e], 1e3 * (1 + c.y()), 1e-9);
            EXPECT_TRUE(std::isnan(k1[e]));
            EXPECT_NEAR(cell_field(model, "shear_modulus")[e], 2 * (2e3 + c01[e]), 1e-9);
        }
    }
    EXPECT_GT(mooney, 0);
    EXPECT_GT(fibred, 0);
}

TEST(MaterialFields, CsvFileGivesOneRowPerTet)
{
    const fs::path dir = testing::temp_dir("MaterialFieldsCsv");
    {
        std::ofstream csv(dir / "p.csv");
        csv << "# per-tet stiffness\nyoungs_modulus, poisson_ratio\n";
        for (int e = 0; e < 30; ++e) csv << 1e4 * (e + 1) << ", 0.4\n";
    }
    const simulation::Model model = bar_model(fmt::format(
        R"~({{"model": "stable_neo_hookean", "parameter_file": "{}"}})~", (dir / "p.csv").string()));
    for (int e = 0; e < 30; ++e)
        EXPECT_NEAR(cell_field(model, "shear_modulus")[e], materials::lame_from_young_poisson(1e4 * (e + 1), 0.4).mu,
                    1e-9 * 1e4 * (e + 1));
}

TEST(MaterialFields, CellArraysOfAVtuMeshAndParameterFileAreUsedByName)
{
    const fs::path dir = testing::temp_dir("MaterialFieldsVtu");
    const mesh::TetMesh box = mesh::box_mesh(Vec3::Zero(), Vec3(1, 0.2, 0.2), Vec3i(5, 1, 1));
    std::vector<double> stiffness(30), k1(30);
    for (int e = 0; e < 30; ++e) {
        stiffness[e] = 2e4 + 1e3 * e;
        k1[e] = 10.0 * e;
    }
    output::write_vtu(dir / "body.vtu", box.X, box.T, {}, {{"stiffness", 1, stiffness}, {"k1", 1, k1}}, {});
    const scene::Scene scene = testing::scene_from_text(fmt::format(R"~({{
      "mesh": {{"file": "{}"}},
      "materials": [{{"model": "holzapfel_gasser_ogden", "youngs_modulus": {{"cell_data": "stiffness"}},
                      "poisson_ratio": 0.3, "parameter_file": "{}"}}]
    }})~", (dir / "body.vtu").string(), (dir / "body.vtu").string()));
    const simulation::Model model(scene);
    for (int e = 0; e < 30; ++e) {
        EXPECT_NEAR(cell_field(model, "parameter_mu")[e], materials::lame_from_young_poisson(stiffness[e], 0.3).mu,
                    1e-9 * stiffness[e]);
        EXPECT_EQ(cell_field(model, "parameter_k1")[e], k1[e]);
    }
}

TEST(MaterialFields, FramesCarryTheParameterFields)
{
    const simulation::Model model = bar_model(
        R"~({"model": "fung", "youngs_modulus": "1e5 * (1 + x)", "poisson_ratio": 0.3, "parameters": {"b": 3}})~");
    std::vector<output::Field> cells;
    simulation::add_parameter_fields(model, cells);
    std::vector<std::string> names;
    for (const output::Field& f : cells) {
        names.push_back(f.name);
        EXPECT_EQ(f.values.size(), 30u) << f.name;
    }
    EXPECT_EQ(names, (std::vector<std::string>{"parameter_mu", "parameter_b", "parameter_lambda", "shear_modulus",
                                               "bulk_modulus", "density"}));
    EXPECT_EQ(cells[1].values[7], 3.0);
}

TEST(MaterialFields, BadInputNamesTheJsonPathOrTheFileAndLine)
{
    const fs::path dir = testing::temp_dir("MaterialFieldsBad");
    const auto write = [&](const std::string& name, const std::string& text) {
        std::ofstream(dir / name) << text;
        return (dir / name).string();
    };
    std::string rows;
    for (int e = 0; e < 29; ++e) rows += "1e5\n";
    const std::string short_file = write("short.csv", "youngs_modulus\n" + rows);
    const std::string bad_number = write("bad.csv", "youngs_modulus,poisson_ratio\n1e5,0.3\n1e5,abc\n");
    const std::string unknown = write("unknown.csv", "stiffnes\n" + rows + "1e5\n");
    struct Case {
        std::string materials;
        std::vector<std::string> expected;
    };
    const std::vector<Case> cases{
        {R"~({"model": "neo_hookean", "youngs_modulus": "1e5 * (1 + x", "poisson_ratio": 0.3})~",
         {"/materials/0/youngs_modulus", "1e5 * (1 + x"}},
        {R"~({"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": "0.3 + x"})~",
         {"/materials/0", "tet ", "centroid", "poisson_ratio"}},
        {R"~({"model": "neo_hookean", "youngs_modulus": "1e5 / (x - x)", "poisson_ratio": 0.3})~",
         {"/materials/0/youngs_modulus", "not finite", "tet 0"}},
        {R"~({"model": "neo_hookean", "parameters": {"c10": 1}, "youngs_modulus": 1e5, "poisson_ratio": 0.3})~",
         {"/materials/0/parameters/c10", "not a parameter of neo_hookean", "mu, lambda"}},
        {R"~({"model": "mooney_rivlin", "parameters": {"c10": 1e3}})~", {"/materials/0", "missing: c01, kappa"}},
        {R"~({"model": "mooney_rivlin", "parameters": {"c10": "1e3 * (0.5 - x)", "c01": 0, "kappa": 1e4}})~",
         {"/materials/0", "c10", "must be ≥ 0"}},
        {R"~({"model": "holzapfel_gasser_ogden", "youngs_modulus": 1e5, "poisson_ratio": 0.3,
             "parameters": {"dispersion": 0.5}})~",
         {"/materials/0/parameters/dispersion", "≤ 0.333"}},
        {R"~({"model": "neo_hookean", "youngs_modulus": {"cell_data": "E"}, "poisson_ratio": 0.3})~",
         {"/materials/0/youngs_modulus/cell_data", "no cell array 'E'"}},
        {R"~({"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "density": "1000 - 2000 * x"})~",
         {"/materials/0/density", "must be > 0"}},
        {R"~({"model": "neo_hookean", "youngs_modulus": 1e5})~", {"/materials/0", "'youngs_modulus' needs 'poisson_ratio'"}},
        {R"~({"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3, "mu": 1, "lambda": 1})~",
         {"/materials/0", "not both"}},
        {fmt::format(R"~({{"model": "neo_hookean", "poisson_ratio": 0.3, "parameter_file": "{}"}})~", short_file),
         {"short.csv:30", "29 data rows", "30 tets"}},
        {fmt::format(R"~({{"model": "neo_hookean", "parameter_file": "{}"}})~", bad_number),
         {"bad.csv:3", "column 'poisson_ratio'", "'abc' is not a finite number"}},
        {fmt::format(R"~({{"model": "neo_hookean", "youngs_modulus": 1, "poisson_ratio": 0.3, "parameter_file": "{}"}})~",
                     unknown),
         {"unknown.csv", "column 'stiffnes' is no quantity of neo_hookean"}},
        {fmt::format(R"~({{"model": "neo_hookean", "parameter_file": "{}"}})~", (dir / "absent.csv").string()),
         {"absent.csv", "cannot open"}},
    };
    for (const Case& c : cases) {
        const std::string message = fields_failure(c.materials);
        for (const std::string& part : c.expected)
            EXPECT_NE(message.find(part), std::string::npos) << "expected '" << part << "' in: " << message
                                                             << "\nfor " << c.materials;
    }
}

}  // namespace
}  // namespace sinew
