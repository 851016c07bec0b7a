// Meshes in, results out, checked by a real client: from a surface to a tet mesh
// (`sinew tetrahedralize`), a run whose frames go to ParaView (.pvd + .vtu with stress, strain
// and force fields) and Blender (OBJ sequences + .pc2 point caches, an embedded display mesh),
// per-frame Gmsh and MEDIT exports, and `sinew convert`. Debian's python3-meshio reads every
// mesh format Sinew writes and must see the same arrays.

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/common/log.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/tet_geometry.hpp>
#include <sinew/mesh/tetrahedralize.hpp>
#include <sinew/output/point_cache.hpp>
#include <sinew/simulation/model.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "support/scene_fixture.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;

#define SINEW_REQUIRE_MESHER()                                                                   \
    if (!mesh::tetrahedralizer_available())                                                      \
    GTEST_SKIP() << "this build has no tetrahedral mesher (SINEW_WITH_TETGEN=OFF or "            \
                    "libtet1.5-dev absent)"

#define SINEW_REQUIRE_MESHIO()                                                                   \
    if (!have_meshio())                                                                          \
    GTEST_SKIP() << "Debian's python3-meshio is not installed (/usr/bin/python3 -c 'import "     \
                    "meshio' failed)"

// One JSON line per file: points, cells by type, point and cell data, as meshio reads them.
const char* const MESH_SUMMARY_SNIPPET = R"(
import json, sys
import meshio
import numpy as np
for path in sys.argv[1:]:
    m = meshio.read(path)
    print(json.dumps({
        "points": m.points.ravel().tolist(),
        "cells": {c.type: c.data.ravel().tolist() for c in m.cells},
        "point_data": {k: np.asarray(v).ravel().tolist() for k, v in m.point_data.items()},
        "cell_data": {k: np.concatenate([np.asarray(b).ravel() for b in v]).tolist()
                      for k, v in m.cell_data.items()},
    }))
)";

std::vector<nlohmann::json> meshio_read(const std::vector<fs::path>& files)
{
    std::vector<std::string> command = {"/usr/bin/python3", "-c", MESH_SUMMARY_SNIPPET};
    for (const fs::path& f : files) command.push_back(f.string());
    const ProcessResult r = run_process(command, std::chrono::seconds(60));
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    std::vector<nlohmann::json> out;
    std::istringstream lines(r.out);
    // meshio's Gmsh reader prints a blank line of its own to stdout: only objects are ours.
    for (std::string line; std::getline(lines, line);)
        if (line.starts_with('{')) out.push_back(nlohmann::json::parse(line));
    EXPECT_EQ(out.size(), files.size()) << r.describe();
    out.resize(files.size());
    return out;
}

std::vector<double> flat(const Points& X) { return {X.data(), X.data() + X.size()}; }
std::vector<double> flat_plus_one(const Tets& T, int offset)
{
    std::vector<double> v(T.data(), T.data() + T.size());
    for (double& x : v) x += offset;
    return v;
}

double volume(const mesh::TetMesh& m)
{
    double v = 0;
    for (Eigen::Index t = 0; t < m.T.rows(); ++t) v += mesh::signed_volume(m.X, m.T, t);
    return v;
}

// ---- sinew tetrahedralize, to every tet format, read back by meshio -------------------------

TEST(Formats, TetrahedralizeWritesMshMeditAndVtuThatMeshioReads)
{
    SINEW_REQUIRE_CLI();
    SINEW_REQUIRE_MESHER();
    const fs::path dir = temp_dir("formats_tetrahedralize");
    std::vector<fs::path> outputs;
    for (const char* name : {"cube.msh", "cube.mesh", "cube.vtu"}) {
        const ProcessResult r = run_sinew({"tetrahedralize", test_data("surface/cube_ascii.stl").string(), "-o",
                                           (dir / name).string(), "-q", "1.4", "-a", "0.005"});
        ASSERT_EQ(r.exit_code, 0) << r.describe();
        EXPECT_NE(r.out.find("12 triangles, 8 vertices after welding"), std::string::npos) << r.out;
        outputs.push_back(dir / name);
    }
    const mesh::TetMesh msh = mesh::read_mesh(dir / "cube.msh");
    EXPECT_NEAR(volume(msh), 1.0, 1e-9);
    EXPECT_GE(msh.num_tets(), 200);
    for (const fs::path& p : outputs) {
        const mesh::TetMesh m = mesh::read_mesh(p);
        EXPECT_EQ(m.X, msh.X) << p << ": every format stores the coordinates exactly";
        EXPECT_EQ(m.T, msh.T) << p;
    }

    SINEW_REQUIRE_MESHIO();
    const std::vector<nlohmann::json> seen = meshio_read(outputs);
    for (std::size_t i = 0; i < outputs.size(); ++i) {
        SCOPED_TRACE(outputs[i].string());
        EXPECT_EQ(seen[i]["points"].get<std::vector<double>>(), flat(msh.X));
        EXPECT_EQ(seen[i]["cells"]["tetra"].get<std::vector<double>>(), flat_plus_one(msh.T, 0));
    }
    EXPECT_TRUE(seen[0]["cell_data"].contains("gmsh:physical")) << seen[0]["cell_data"].dump();
    EXPECT_TRUE(seen[1]["cell_data"].contains("medit:ref")) << seen[1]["cell_data"].dump();
    EXPECT_TRUE(seen[2]["cell_data"].contains("region")) << seen[2]["cell_data"].dump();
}

TEST(Formats, TetrahedralizeRejectsOpenSurfacesAndOtherOutputs)
{
    SINEW_REQUIRE_CLI();
    const fs::path dir = temp_dir("formats_tetrahedralize_bad");
    const ProcessResult open = run_sinew(
        {"tetrahedralize", test_data("surface/open_box.off").string(), "-o", (dir / "x.msh").string()});
    EXPECT_EQ(open.exit_code, 1) << open.describe();
    EXPECT_NE(open.err.find("open_box.off: the surface does not bound a solid: 4 open"), std::string::npos)
        << open.describe();
    if (!mesh::tetrahedralizer_available()) return;
    const ProcessResult other = run_sinew(
        {"tetrahedralize", test_data("surface/cube.off").string(), "-o", (dir / "x.stl").string()});
    EXPECT_EQ(other.exit_code, 1) << other.describe();
    EXPECT_NE(other.err.find("the output must end in .msh"), std::string::npos) << other.describe();
}

// ---- A scene may name a surface: tetrahedralized on load, cached ----------------------------

TEST(Formats, SceneWithASurfaceMeshIsTetrahedralizedOnceThenCached)
{
    SINEW_REQUIRE_MESHER();
    const fs::path dir = temp_dir("formats_surface_scene");
    const std::string json = fmt::format(R"({{
        "mesh": {{"file": "{}", "tetrahedralize": {{"max_volume": 0.02, "cache": "{}"}}}},
        "materials": [{{"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3}}]
    }})",
                                         test_data("surface/cube.off").generic_string(),
                                         (dir / "cache").generic_string());
    const scene::Scene scene = scene_from_text(json);
    mesh::TetMesh first_mesh;
    {
        ScopedLogCapture log;
        const simulation::Model first(scene);
        first_mesh = first.mesh();
        EXPECT_NE(log.text().find("tetrahedralized 12 triangles"), std::string::npos) << log.text();
    }
    EXPECT_NEAR(volume(first_mesh), 1.0, 1e-9);
    ScopedLogCapture log;
    const simulation::Model second(scene);
    EXPECT_NE(log.text().find("using the cached tetrahedralization"), std::string::npos) << log.text();
    EXPECT_EQ(second.mesh().X, first_mesh.X);
    EXPECT_EQ(second.mesh().T, first_mesh.T);
}

// ---- Surface → tets → run → ParaView series + Blender caches, all read back ------------------

struct RunFiles {
    fs::path dir;
    int frames = 0;
};

/// The documented pipeline: tetrahedralize a surface, run a scene on it with the surface
/// embedded as display mesh and every output on.
RunFiles run_pipeline(const fs::path& surface, const std::string& tag, double max_volume)
{
    RunFiles run;
    run.dir = temp_dir("formats_pipeline_" + tag);
    const fs::path body = run.dir / "body.msh";
    const ProcessResult tet = run_sinew({"tetrahedralize", surface.string(), "-o", body.string(), "-a",
                                         fmt::format("{}", max_volume)});
    EXPECT_EQ(tet.exit_code, 0) << tet.describe();
    {
        std::ofstream(run.dir / "scene.json") << fmt::format(R"({{
            "mesh": {{"file": "body.msh"}},
            "materials": [{{"model": "stable_neo_hookean", "youngs_modulus": 2e4, "poisson_ratio": 0.4}}],
            "fixed": [{{"select": {{"side": "y_min", "tolerance": 0.05}}}}],
            "time": {{"dt": 0.01, "duration": 0.04, "frame_dt": 0.02}},
            "output": {{"pc2": true, "msh": true, "medit": true, "display": "{}"}}
        }})",
                                                             surface.generic_string());
    }
    const ProcessResult r =
        run_sinew({"run", (run.dir / "scene.json").string(), "-o", (run.dir / "results").string(), "-q"},
                  std::chrono::seconds(120));
    EXPECT_EQ(r.exit_code, 0) << r.describe();
    run.dir /= "results";
    run.frames = 3;
    return run;
}

void check_pipeline_outputs(const RunFiles& run, int display_vertices)
{
    const auto frame = [&](const char* pattern, int i) { return run.dir / fmt::format(fmt::runtime(pattern), i); };
    for (int i = 0; i < run.frames; ++i)
        for (const char* pattern : {"frame_{:05d}.vtu", "frame_{:05d}.msh", "frame_{:05d}.mesh", "surface_{:05d}.obj",
                                    "display_{:05d}.obj"})
            EXPECT_TRUE(fs::exists(frame(pattern, i))) << frame(pattern, i);
    EXPECT_TRUE(fs::exists(run.dir / "frames.pvd"));
    const output::PointCache surface = output::PointCache::read(run.dir / "surface.pc2");
    const output::PointCache display = output::PointCache::read(run.dir / "display.pc2");
    EXPECT_EQ(surface.num_frames(), run.frames);
    EXPECT_EQ(display.num_frames(), run.frames);
    EXPECT_EQ(display.num_points(), display_vertices);

    SINEW_REQUIRE_MESHIO();
    std::vector<fs::path> files;
    for (int i = 0; i < run.frames; ++i)
        for (const char* pattern : {"frame_{:05d}.vtu", "frame_{:05d}.msh", "frame_{:05d}.mesh", "surface_{:05d}.obj",
                                    "display_{:05d}.obj"})
            files.push_back(frame(pattern, i));
    const std::vector<nlohmann::json> seen = meshio_read(files);
    for (int i = 0; i < run.frames; ++i) {
        SCOPED_TRACE(fmt::format("frame {}", i));
        const nlohmann::json& vtu = seen[5 * i];
        const auto points = vtu["points"].get<std::vector<double>>();
        const std::size_t nt = vtu["cells"]["tetra"].size() / 4;
        EXPECT_EQ(seen[5 * i + 1]["points"].get<std::vector<double>>(), points) << "msh positions";
        EXPECT_EQ(seen[5 * i + 2]["points"].get<std::vector<double>>(), points) << "medit positions";
        EXPECT_EQ(seen[5 * i + 1]["cells"]["tetra"], vtu["cells"]["tetra"]);
        EXPECT_EQ(seen[5 * i + 2]["cells"]["tetra"], vtu["cells"]["tetra"]);
        for (const auto& [name, size] : {std::pair{"cauchy_stress", 9}, {"von_mises", 1}, {"green_strain", 9}})
            EXPECT_EQ(vtu["cell_data"][name].size(), size * nt) << name;
        const auto force = vtu["point_data"]["elastic_force"].get<std::vector<double>>();
        ASSERT_EQ(force.size(), points.size());
        // Internal forces balance (translation invariance of the elastic energy).
        double sum[3] = {0, 0, 0}, scale = 0;
        for (std::size_t k = 0; k < force.size(); ++k) {
            sum[k % 3] += force[k];
            scale += std::abs(force[k]);
        }
        for (double s : sum) EXPECT_LE(std::abs(s), 1e-9 * (scale + 1e-30));
        const auto sigma = vtu["cell_data"]["cauchy_stress"].get<std::vector<double>>();
        const auto mises = vtu["cell_data"]["von_mises"].get<std::vector<double>>();
        for (std::size_t e = 0; e < nt; ++e) {
            const double* s = &sigma[9 * e];
            EXPECT_NEAR(s[1], s[3], 1e-6 * (mises[e] + 1)) << "σ is symmetric";
            const double p = (s[0] + s[4] + s[8]) / 3;
            double ss = 0;
            for (int k = 0; k < 9; ++k) {
                const double d = s[k] - (k % 4 == 0 ? p : 0);
                ss += d * d;
            }
            EXPECT_NEAR(mises[e], std::sqrt(1.5 * ss), 1e-9 * (mises[e] + 1));
        }
        // The point caches hold the OBJ sequences' vertices, in the same order, as float32.
        for (const auto& [cache, offset] : {std::pair{&surface, 3}, {&display, 4}}) {
            const auto obj = seen[5 * i + offset]["points"].get<std::vector<double>>();
            const Points x = cache->frame(i);
            ASSERT_EQ(obj.size(), static_cast<std::size_t>(x.size()));
            for (std::size_t k = 0; k < obj.size(); ++k)
                ASSERT_NEAR(x.data()[k], obj[k], 1e-6 * (1 + std::abs(obj[k]))) << "coordinate " << k;
        }
    }
}

TEST(Formats, SurfaceToParaViewSeriesAndBlenderCache)
{
    SINEW_REQUIRE_CLI();
    SINEW_REQUIRE_MESHER();
    const RunFiles run = run_pipeline(test_data("surface/cube.obj"), "cube", 0.01);
    check_pipeline_outputs(run, 8);
}

TEST(Formats, RealScanToParaViewSeriesAndBlenderCache)
{
    SINEW_REQUIRE_CLI();
    SINEW_REQUIRE_MESHER();
    SINEW_REQUIRE_SHARED_MESH(scan, "odedstein_spot_low_resolution.obj");
    const RunFiles run = run_pipeline(scan, "spot", 0);
    check_pipeline_outputs(run, 829);
}

// ---- sinew convert: any frame to Gmsh or MEDIT, VTK inputs with quadratic cells -------------

TEST(Formats, ConvertExportsAFrameAndTakesCornerTets)
{
    SINEW_REQUIRE_CLI();
    const fs::path dir = temp_dir("formats_convert");
    const ProcessResult r = run_sinew({"convert", test_data("mesh/two_tets.vtk").string(), (dir / "a.msh").string()});
    ASSERT_EQ(r.exit_code, 0) << r.describe();
    const mesh::TetMesh a = mesh::read_mesh(dir / "a.msh");
    EXPECT_EQ(a.num_tets(), 2);
    EXPECT_EQ(a.region, (VecXi(2) << 7, 9).finished()) << "regions survive the conversion";
    const ProcessResult back = run_sinew({"convert", (dir / "a.msh").string(), (dir / "b.vtu").string()});
    ASSERT_EQ(back.exit_code, 0) << back.describe();
    EXPECT_EQ(mesh::read_mesh(dir / "b.vtu").X, a.X);

    SINEW_REQUIRE_SHARED_MESH(bracket, "vtkdata_kiefer_bracket_tet10.vtu");
    const ProcessResult refused = run_sinew({"convert", bracket.string(), (dir / "c.mesh").string()});
    EXPECT_EQ(refused.exit_code, 1);
    EXPECT_NE(refused.err.find("--corner-tets"), std::string::npos) << refused.describe();
    const ProcessResult corners =
        run_sinew({"convert", bracket.string(), (dir / "c.mesh").string(), "--corner-tets"});
    ASSERT_EQ(corners.exit_code, 0) << corners.describe();
    EXPECT_NE(corners.out.find("16468 vertices, 56786 tets"), std::string::npos) << corners.out;
}

}  // namespace
}  // namespace sinew::testing
