// What `sinew run` writes, read back independently of the writers: a generated two-material
// box runs 4 steps with a frame every 2, and the .pvd, .vtu (base64 decoded here), .obj,
// stats.csv and summary.json are checked against the box's known geometry. When Debian's
// python3-meshio is installed, meshio reads the same .vtu files and must see the same arrays.

#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/box_mesh.hpp>

#include <Eigen/Geometry>
#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>

#include "support/paths.hpp"
#include "support/run_process.hpp"

namespace sinew::testing {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

// ---------------------------------------------------------------------------------------------
// The scene: a 0.3 × 0.1 × 0.1 box of 3 × 1 × 1 cubes (16 vertices, 18 tets), clamped at
// x = 0, sagging under gravity; soft, except a ten times stiffer material on the elements whose
// centroid has x ≤ 0.15. dt = 10 ms, 4 steps, a frame every 2 steps: frames at steps 0, 2, 4.

const Vec3 BOX_MIN(0, 0, 0);
const Vec3 BOX_MAX(0.3, 0.1, 0.1);
const Vec3i BOX_CELLS(3, 1, 1);
constexpr double STIFF_X_MAX = 0.15;
constexpr int NUM_STEPS = 4;
constexpr int NUM_FRAMES = 3;
constexpr double FRAME_DT = 0.02;

const char* const SCENE = R"({
  "name": "two_material_box",
  "mesh": {"box": {"min": [0, 0, 0], "max": [0.3, 0.1, 0.1], "cells": [3, 1, 1]}},
  "materials": [
    {"model": "neo_hookean", "youngs_modulus": 1e5, "poisson_ratio": 0.3},
    {"model": "neo_hookean", "youngs_modulus": 1e6, "poisson_ratio": 0.3,
     "select": {"box": {"min": [-1, -1, -1], "max": [0.15, 1, 1]}}}
  ],
  "fixed": [{"select": {"side": "x_min"}}],
  "time": {"dt": 0.01, "duration": 0.04, "frame_dt": 0.02}
}
)";

/// Runs the scene into <temp>/out through the CLI; returns the output folder.
fs::path run_box_scene()
{
    const fs::path tmp = temp_dir("box");
    std::ofstream(tmp / "scene.json") << SCENE;
    const fs::path out = tmp / "out";
    const ProcessResult r =
        run_sinew({"run", (tmp / "scene.json").string(), "-o", out.string(), "-q"},
                  std::chrono::seconds(60), tmp);
    EXPECT_TRUE(r.exited_normally() && r.exit_code == 0) << r.describe();
    return out;
}

std::string frame_name(const char* pattern, int index)
{
    char name[64];
    std::snprintf(name, sizeof name, pattern, index);
    return name;
}

/// The material index each tet should get: the later (stiff) material wherever the tet's
/// centroid lies in its box.
std::vector<int> expected_materials(const mesh::TetMesh& box)
{
    std::vector<int> material(box.num_tets(), 0);
    for (int e = 0; e < box.num_tets(); ++e) {
        Vec3 centroid = Vec3::Zero();
        for (int a = 0; a < 4; ++a) centroid += box.X.row(box.T(e, a)).transpose() / 4;
        if (centroid.x() <= STIFF_X_MAX) material[e] = 1;
    }
    return material;
}

// ---------------------------------------------------------------------------------------------
// A reader for the .vtu files Sinew writes (binary inline DataArrays, UInt64 headers), written
// from the VTK file format document, not from vtu_writer.cpp.

struct DataArray {
    std::string section;  ///< "Points", "Cells", "PointData" or "CellData"
    std::string type;     ///< "Float64", "Int64", "Int32", "UInt8"
    int components = 1;
    std::vector<double> values;  ///< every value, converted to double (exact for these sizes)
};

struct Vtu {
    long num_points = -1;
    long num_cells = -1;
    std::map<std::string, DataArray> arrays;
};

std::vector<std::uint8_t> base64_decode(const std::string& text)
{
    auto value_of = [](char c) -> int {
        if (c >= 'A' && c <= 'Z') return c - 'A';
        if (c >= 'a' && c <= 'z') return c - 'a' + 26;
        if (c >= '0' && c <= '9') return c - '0' + 52;
        if (c == '+') return 62;
        if (c == '/') return 63;
        return -1;
    };
    std::vector<std::uint8_t> bytes;
    std::uint32_t buffer = 0;
    int bits = 0;
    bool padding = false;
    for (char c : text) {
        if (std::isspace(static_cast<unsigned char>(c))) continue;
        if (c == '=') {
            padding = true;
            continue;
        }
        const int v = value_of(c);
        if (v < 0 || padding)
            throw std::runtime_error(fmt::format("invalid base64 character '{}'", c));
        buffer = (buffer << 6) | static_cast<std::uint32_t>(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            bytes.push_back(static_cast<std::uint8_t>((buffer >> bits) & 0xFF));
        }
    }
    return bytes;
}

std::string attribute(const std::string& tag, const std::string& name)
{
    std::smatch match;
    if (!std::regex_search(tag, match, std::regex("\\b" + name + "=\"([^\"]*)\""))) return "";
    return match[1];
}

template <typename T>
std::vector<double> decode_values(const std::uint8_t* data, std::size_t bytes)
{
    std::vector<double> values(bytes / sizeof(T));
    for (std::size_t i = 0; i < values.size(); ++i) {
        T v;
        std::memcpy(&v, data + i * sizeof(T), sizeof(T));
        values[i] = static_cast<double>(v);
    }
    return values;
}

/// Parses `path`; failures are test failures (ADD_FAILURE) and leave the array out.
Vtu read_vtu(const fs::path& path)
{
    Vtu vtu;
    const std::string text = read_text(path);
    EXPECT_THAT(text, HasSubstr("<VTKFile type=\"UnstructuredGrid\"")) << path;
    EXPECT_THAT(text, HasSubstr("byte_order=\"LittleEndian\"")) << path;
    EXPECT_THAT(text, HasSubstr("header_type=\"UInt64\"")) << path;
    std::smatch piece;
    if (std::regex_search(
            text, piece,
            std::regex("<Piece NumberOfPoints=\"([0-9]+)\" NumberOfCells=\"([0-9]+)\""))) {
        vtu.num_points = std::stol(piece[1]);
        vtu.num_cells = std::stol(piece[2]);
    } else {
        ADD_FAILURE() << path << ": no <Piece NumberOfPoints=… NumberOfCells=…>";
    }
    std::size_t at = 0;
    while ((at = text.find("<DataArray", at)) != std::string::npos) {
        const std::size_t tag_end = text.find('>', at);
        const std::size_t close = text.find("</DataArray>", tag_end);
        if (tag_end == std::string::npos || close == std::string::npos) {
            ADD_FAILURE() << path << ": unterminated DataArray";
            break;
        }
        const std::string tag = text.substr(at, tag_end - at);
        // The section is the last of the section tags opened before this array.
        std::string section;
        std::size_t best = 0;
        for (const char* s : {"Points", "Cells", "PointData", "CellData"}) {
            const std::size_t open = text.rfind(std::string("<") + s + ">", at);
            if (open != std::string::npos && open >= best) {
                best = open;
                section = s;
            }
        }
        DataArray array;
        array.section = section;
        array.type = attribute(tag, "type");
        const std::string components = attribute(tag, "NumberOfComponents");
        array.components = components.empty() ? 1 : std::stoi(components);
        const std::string name = attribute(tag, "Name");
        EXPECT_EQ(attribute(tag, "format"), "binary") << path << " " << name;
        const std::vector<std::uint8_t> block =
            base64_decode(text.substr(tag_end + 1, close - tag_end - 1));
        std::uint64_t bytes = 0;
        if (block.size() < sizeof bytes) {
            ADD_FAILURE() << path << " " << name << ": no UInt64 header";
        } else {
            std::memcpy(&bytes, block.data(), sizeof bytes);
            EXPECT_EQ(bytes, block.size() - sizeof bytes)
                << path << " " << name << ": header disagrees with the data";
            const std::uint8_t* data = block.data() + sizeof bytes;
            const std::size_t n = std::min<std::size_t>(bytes, block.size() - sizeof bytes);
            if (array.type == "Float64")
                array.values = decode_values<double>(data, n);
            else if (array.type == "Int64")
                array.values = decode_values<std::int64_t>(data, n);
            else if (array.type == "Int32")
                array.values = decode_values<std::int32_t>(data, n);
            else if (array.type == "UInt8")
                array.values = decode_values<std::uint8_t>(data, n);
            else
                ADD_FAILURE() << path << " " << name << ": unexpected type " << array.type;
        }
        EXPECT_EQ(vtu.arrays.count(name), 0u) << path << ": two arrays named " << name;
        vtu.arrays[name] = std::move(array);
        at = close;
    }
    return vtu;
}

/// The array `name`, or a failed assertion naming what is there.
const DataArray& array_of(const Vtu& vtu, const std::string& name)
{
    static const DataArray none;
    const auto it = vtu.arrays.find(name);
    if (it != vtu.arrays.end()) return it->second;
    std::string names;
    for (const auto& [n, a] : vtu.arrays) names += " " + n;
    ADD_FAILURE() << "no DataArray '" << name << "'; the arrays are:" << names;
    return none;
}

double norm(const std::vector<double>& v)
{
    double s = 0;
    for (double x : v) s += x * x;
    return std::sqrt(s);
}

// ---------------------------------------------------------------------------------------------
// An .obj surface

struct Obj {
    std::vector<Vec3> vertices;
    std::vector<std::array<int, 3>> faces;  ///< 0-based
};

Obj read_obj(const fs::path& path)
{
    Obj obj;
    std::istringstream in(read_text(path));
    for (std::string line; std::getline(in, line);) {
        std::istringstream fields(line);
        std::string kind;
        fields >> kind;
        if (kind == "v") {
            Vec3 p;
            fields >> p.x() >> p.y() >> p.z();
            EXPECT_FALSE(fields.fail()) << path << ": " << line;
            obj.vertices.push_back(p);
        } else if (kind == "f") {
            std::array<int, 3> f{};
            fields >> f[0] >> f[1] >> f[2];
            EXPECT_FALSE(fields.fail()) << path << ": " << line;
            for (int& i : f) --i;
            obj.faces.push_back(f);
        }
    }
    return obj;
}

/// Volume enclosed by a closed triangle surface (divergence theorem; positive when the
/// triangles face outward).
double enclosed_volume(const Obj& obj)
{
    double volume = 0;
    for (const auto& f : obj.faces)
        volume += obj.vertices[f[0]].dot(obj.vertices[f[1]].cross(obj.vertices[f[2]])) / 6;
    return volume;
}

// ---------------------------------------------------------------------------------------------

class Outputs : public ::testing::Test {
protected:
    void SetUp() override
    {
        SINEW_REQUIRE_CLI();
        m_box = mesh::box_mesh(BOX_MIN, BOX_MAX, BOX_CELLS);
        m_out = run_box_scene();
        ASSERT_FALSE(HasFailure());
    }

    mesh::TetMesh m_box;
    fs::path m_out;
};

TEST_F(Outputs, SummaryAndStatsCountStepsAndFrames)
{
    const nlohmann::json summary = nlohmann::json::parse(read_text(m_out / "summary.json"));
    EXPECT_EQ(summary["scene"], "two_material_box");
    EXPECT_EQ(summary["vertices"], 16);
    EXPECT_EQ(summary["tets"], 18);
    EXPECT_EQ(summary["free_dofs"], 3 * (16 - 4));  // the 4 vertices at x = 0 are clamped
    EXPECT_EQ(summary["steps"], NUM_STEPS);
    EXPECT_EQ(summary["frames"], NUM_FRAMES);
    EXPECT_EQ(summary["diverged"], false);
    EXPECT_EQ(summary["not_converged_steps"], 0);
    EXPECT_NEAR(summary["simulated_time"].get<double>(), 0.04, 1e-12);

    std::istringstream stats(read_text(m_out / "stats.csv"));
    std::vector<std::string> lines;
    for (std::string line; std::getline(stats, line);) lines.push_back(line);
    ASSERT_EQ(lines.size(), 1u + NUM_STEPS);
    EXPECT_EQ(lines[0].rfind("step,time,status,", 0), 0u) << lines[0];
    for (int k = 1; k <= NUM_STEPS; ++k) {
        EXPECT_EQ(lines[k].rfind(std::to_string(k) + ",", 0), 0u) << lines[k];
        const double t = std::stod(lines[k].substr(lines[k].find(',') + 1));
        EXPECT_NEAR(t, 0.01 * k, 1e-12) << lines[k];
    }
}

TEST_F(Outputs, PvdListsEveryFrameAndEachExists)
{
    const std::string pvd = read_text(m_out / "frames.pvd");
    const std::regex dataset("<DataSet timestep=\"([^\"]+)\" part=\"0\" file=\"([^\"]+)\"/>");
    std::vector<std::pair<double, std::string>> frames;
    for (auto it = std::sregex_iterator(pvd.begin(), pvd.end(), dataset);
         it != std::sregex_iterator(); ++it)
        frames.emplace_back(std::stod((*it)[1]), (*it)[2]);
    ASSERT_EQ(frames.size(), static_cast<std::size_t>(NUM_FRAMES)) << pvd;
    for (int i = 0; i < NUM_FRAMES; ++i) {
        EXPECT_NEAR(frames[i].first, FRAME_DT * i, 1e-12) << pvd;
        EXPECT_EQ(frames[i].second, frame_name("frame_%05d.vtu", i));
        EXPECT_TRUE(fs::is_regular_file(m_out / frames[i].second)) << m_out / frames[i].second;
    }
    // Nothing else: no frame file the .pvd does not list.
    int vtu_files = 0;
    for (const auto& entry : fs::directory_iterator(m_out))
        vtu_files += entry.path().extension() == ".vtu";
    EXPECT_EQ(vtu_files, NUM_FRAMES);
}

TEST_F(Outputs, VtuCountsAndArraysAreRight)
{
    const int nv = m_box.num_vertices();
    const int nt = m_box.num_tets();
    ASSERT_EQ(nv, 16);
    ASSERT_EQ(nt, 18);
    const std::vector<int> material = expected_materials(m_box);
    ASSERT_EQ(std::set<int>(material.begin(), material.end()), (std::set<int>{0, 1}));

    std::vector<double> rest;
    for (int i = 0; i < NUM_FRAMES; ++i) {
        const fs::path path = m_out / frame_name("frame_%05d.vtu", i);
        SCOPED_TRACE(path.string());
        const Vtu vtu = read_vtu(path);
        ASSERT_EQ(vtu.num_points, nv);
        ASSERT_EQ(vtu.num_cells, nt);

        const DataArray& points = array_of(vtu, "Points");
        EXPECT_EQ(points.section, "Points");
        EXPECT_EQ(points.type, "Float64");
        ASSERT_EQ(points.components, 3);
        ASSERT_EQ(points.values.size(), 3u * nv);

        // Cells: exactly the box's tets, as VTK_TETRA (10) with offsets 4, 8, ….
        const DataArray& connectivity = array_of(vtu, "connectivity");
        const DataArray& offsets = array_of(vtu, "offsets");
        const DataArray& types = array_of(vtu, "types");
        ASSERT_EQ(connectivity.values.size(), 4u * nt);
        ASSERT_EQ(offsets.values.size(), static_cast<std::size_t>(nt));
        ASSERT_EQ(types.values.size(), static_cast<std::size_t>(nt));
        for (int e = 0; e < nt; ++e) {
            for (int a = 0; a < 4; ++a)
                EXPECT_EQ(connectivity.values[4 * e + a], m_box.T(e, a)) << "tet " << e;
            EXPECT_EQ(offsets.values[e], 4 * (e + 1));
            EXPECT_EQ(types.values[e], 10);
        }

        const DataArray& displacement = array_of(vtu, "displacement");
        const DataArray& velocity = array_of(vtu, "velocity");
        EXPECT_EQ(displacement.section, "PointData");
        EXPECT_EQ(velocity.section, "PointData");
        ASSERT_EQ(displacement.components, 3);
        ASSERT_EQ(velocity.components, 3);
        ASSERT_EQ(displacement.values.size(), 3u * nv);
        ASSERT_EQ(velocity.values.size(), 3u * nv);
        const DataArray& J = array_of(vtu, "J");
        const DataArray& psi = array_of(vtu, "energy_density");
        const DataArray& materials = array_of(vtu, "material");
        const DataArray& region = array_of(vtu, "region");
        for (const DataArray* cell : {&J, &psi, &materials, &region}) {
            EXPECT_EQ(cell->section, "CellData");
            EXPECT_EQ(cell->components, 1);
            ASSERT_EQ(cell->values.size(), static_cast<std::size_t>(nt));
        }
        EXPECT_EQ(materials.type, "Int32");
        for (int e = 0; e < nt; ++e) {
            EXPECT_EQ(materials.values[e], material[e]) << "tet " << e;
            EXPECT_EQ(region.values[e], 0) << "tet " << e;
            EXPECT_GT(J.values[e], 0) << "tet " << e;
            EXPECT_GE(psi.values[e], 0) << "tet " << e;
        }

        if (i == 0) {
            // Frame 0 is the rest shape: the box's grid (vertex (i, j, k) has index
            // i + 4 (j + 2 k) and position (0.1 i, 0.1 j, 0.1 k)), at rest.
            for (int v = 0; v < nv; ++v) {
                const int gi = v % 4, gj = (v / 4) % 2, gk = v / 8;
                const Vec3 expected(0.1 * gi, 0.1 * gj, 0.1 * gk);
                for (int c = 0; c < 3; ++c) {
                    EXPECT_NEAR(points.values[3 * v + c], expected[c], 1e-15) << "vertex " << v;
                    EXPECT_EQ(points.values[3 * v + c], m_box.X(v, c)) << "vertex " << v;
                }
            }
            for (double u : displacement.values) EXPECT_EQ(u, 0.0);
            for (double w : velocity.values) EXPECT_EQ(w, 0.0);
            for (int e = 0; e < nt; ++e) {
                EXPECT_NEAR(J.values[e], 1.0, 1e-12);
                EXPECT_NEAR(psi.values[e], 0.0, 1e-9);
            }
            rest = points.values;
        } else {
            // Displacement is position − rest position; the clamped end stays; the rest sags.
            ASSERT_EQ(rest.size(), points.values.size());
            double lowest = 0;
            for (int v = 0; v < nv; ++v)
                for (int c = 0; c < 3; ++c) {
                    EXPECT_NEAR(displacement.values[3 * v + c],
                                points.values[3 * v + c] - rest[3 * v + c], 1e-15);
                    if (rest[3 * v] == 0) {
                        EXPECT_EQ(displacement.values[3 * v + c], 0.0) << "clamped vertex " << v;
                    }
                }
            for (int v = 0; v < nv; ++v) lowest = std::min(lowest, displacement.values[3 * v + 1]);
            EXPECT_LT(lowest, 0) << "gravity should have pulled the free end down";
            EXPECT_GT(norm(velocity.values), 0);
        }
    }
}

TEST_F(Outputs, ObjSurfacesAreTheClosedBoundary)
{
    // The box's boundary: all 16 vertices, 2 triangles per boundary square (2 (3 + 3 + 1)
    // squares), every edge shared by two triangles, V − E + F = 2, facing outward.
    constexpr int V = 16, F = 28, E = 42;
    ASSERT_EQ(mesh::boundary_faces(m_box.T).rows(), F);
    for (int i = 0; i < NUM_FRAMES; ++i) {
        const fs::path path = m_out / frame_name("surface_%05d.obj", i);
        SCOPED_TRACE(path.string());
        const Obj obj = read_obj(path);
        ASSERT_EQ(obj.vertices.size(), static_cast<std::size_t>(V));
        ASSERT_EQ(obj.faces.size(), static_cast<std::size_t>(F));
        std::map<std::pair<int, int>, int> edges;
        for (const auto& f : obj.faces)
            for (int a = 0; a < 3; ++a) {
                ASSERT_GE(f[a], 0);
                ASSERT_LT(f[a], V);
                const int p = f[a], q = f[(a + 1) % 3];
                ++edges[{std::min(p, q), std::max(p, q)}];
            }
        EXPECT_EQ(static_cast<int>(edges.size()), E);
        EXPECT_EQ(V - static_cast<int>(edges.size()) + F, 2) << "Euler characteristic";
        for (const auto& [edge, count] : edges)
            EXPECT_EQ(count, 2) << "edge " << edge.first << "–" << edge.second;

        // The surface encloses exactly the tets' volume in the same frame's .vtu.
        const Vtu vtu = read_vtu(m_out / frame_name("frame_%05d.vtu", i));
        const std::vector<double>& x = array_of(vtu, "Points").values;
        ASSERT_EQ(x.size(), 3u * V);
        double tet_volume = 0;
        for (int e = 0; e < m_box.num_tets(); ++e) {
            auto p = [&](int a) {
                return Vec3(x[3 * m_box.T(e, a)], x[3 * m_box.T(e, a) + 1],
                            x[3 * m_box.T(e, a) + 2]);
            };
            tet_volume += (p(1) - p(0)).dot((p(2) - p(0)).cross(p(3) - p(0))) / 6;
        }
        EXPECT_NEAR(enclosed_volume(obj), tet_volume, 1e-8 * tet_volume)
            << "surface and tets disagree";
        if (i == 0) {
            EXPECT_NEAR(enclosed_volume(obj), 0.3 * 0.1 * 0.1, 1e-9);
            // Vertices in increasing order of their mesh index: here all of them, so the grid.
            for (int v = 0; v < V; ++v)
                EXPECT_NEAR((obj.vertices[v] - Vec3(m_box.X.row(v).transpose())).norm(), 0, 1e-9)
                    << "vertex " << v;
        }
    }
}

TEST_F(Outputs, NoTemporaryFilesAreLeft)
{
    std::set<std::string> names;
    for (const auto& entry : fs::directory_iterator(m_out)) {
        const std::string name = entry.path().filename().string();
        EXPECT_NE(name.front(), '.') << "temporary file left behind: " << entry.path();
        names.insert(name);
    }
    std::set<std::string> expected = {"frames.pvd", "stats.csv", "summary.json"};
    for (int i = 0; i < NUM_FRAMES; ++i) {
        expected.insert(frame_name("frame_%05d.vtu", i));
        expected.insert(frame_name("surface_%05d.obj", i));
    }
    EXPECT_EQ(names, expected);
}

// Prints one JSON line per .vtu: counts and every array, as meshio reads them.
const char* const VTU_SUMMARY_SNIPPET = R"(
import json, sys
import meshio
import numpy as np
for path in sys.argv[1:]:
    m = meshio.read(path)
    tetra = np.concatenate([c.data for c in m.cells if c.type == "tetra"])
    cells = sum(len(c.data) for c in m.cells)
    cell_data = {k: np.concatenate(v).ravel().tolist() for k, v in m.cell_data.items()}
    print(json.dumps({
        "points": m.points.shape[0], "cells": cells, "tetra": tetra.ravel().tolist(),
        "positions": m.points.ravel().tolist(),
        "point_data": {k: np.asarray(v).ravel().tolist() for k, v in m.point_data.items()},
        "cell_data": cell_data,
        "norms": {k: float(np.linalg.norm(v)) for k, v in m.point_data.items()},
    }))
)";

TEST_F(Outputs, MeshioReadsTheSameValues)
{
    if (!have_meshio())
        GTEST_SKIP()
            << "Debian's python3-meshio is not installed (/usr/bin/python3 -c 'import meshio' "
               "failed): apt install python3-meshio to cross-check the .vtu files with meshio";
    std::vector<std::string> command = {"/usr/bin/python3", "-c", VTU_SUMMARY_SNIPPET};
    for (int i = 0; i < NUM_FRAMES; ++i)
        command.push_back((m_out / frame_name("frame_%05d.vtu", i)).string());
    const ProcessResult r = run_process(command, std::chrono::seconds(60));
    ASSERT_TRUE(r.exited_normally()) << r.describe();
    ASSERT_EQ(r.exit_code, 0) << r.describe();

    std::istringstream lines(r.out);
    int i = 0;
    for (std::string line; std::getline(lines, line); ++i) {
        ASSERT_LT(i, NUM_FRAMES) << r.describe();
        SCOPED_TRACE(frame_name("frame_%05d.vtu", i));
        const nlohmann::json seen = nlohmann::json::parse(line);
        const Vtu vtu = read_vtu(m_out / frame_name("frame_%05d.vtu", i));
        EXPECT_EQ(seen["points"], vtu.num_points);
        EXPECT_EQ(seen["cells"], vtu.num_cells);
        EXPECT_EQ(seen["tetra"].get<std::vector<double>>(), array_of(vtu, "connectivity").values);
        EXPECT_EQ(seen["positions"].get<std::vector<double>>(), array_of(vtu, "Points").values);
        for (const char* name : {"displacement", "velocity"}) {
            ASSERT_TRUE(seen["point_data"].contains(name)) << line;
            EXPECT_EQ(seen["point_data"][name].get<std::vector<double>>(),
                      array_of(vtu, name).values)
                << name;
            EXPECT_NEAR(seen["norms"][name].get<double>(), norm(array_of(vtu, name).values),
                        1e-12 * (1 + norm(array_of(vtu, name).values)))
                << name;
        }
        for (const char* name : {"energy_density", "J", "region", "material"}) {
            ASSERT_TRUE(seen["cell_data"].contains(name)) << line;
            EXPECT_EQ(seen["cell_data"][name].get<std::vector<double>>(),
                      array_of(vtu, name).values)
                << name;
        }
    }
    EXPECT_EQ(i, NUM_FRAMES) << r.describe();
}

}  // namespace
}  // namespace sinew::testing
