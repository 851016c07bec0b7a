#include <sinew/mesh/read_surface.hpp>

#include <cctype>
#include <cmath>
#include <cstring>
#include <ostream>
#include <string>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/surface_mesh.hpp>
#include <sinew/mesh/tet_geometry.hpp>
#include <sinew/mesh/tetrahedralize.hpp>
#include <sinew/mesh/validate_mesh.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

using fixtures::Bytes;

void expect_unit_cube(const SurfaceMesh& s)
{
    EXPECT_EQ(s.num_vertices(), 8);
    EXPECT_EQ(s.num_triangles(), 12);
    const SurfaceEdges edges = surface_edges(s.F);
    EXPECT_EQ(edges.open, 0);
    EXPECT_EQ(edges.non_manifold, 0);
    EXPECT_NEAR(signed_volume(s), 1.0, 1e-6) << "outward, unit volume";
}

TEST(ReadSurface, ObjWithQuadsAndNormals) { expect_unit_cube(read_surface(testing::test_data("surface/cube.obj"))); }
TEST(ReadSurface, Off) { expect_unit_cube(read_surface(testing::test_data("surface/cube.off"))); }
TEST(ReadSurface, AsciiPlyDropsUnusedVertices)
{
    expect_unit_cube(read_surface(testing::test_data("surface/cube_ascii.ply")));
}
TEST(ReadSurface, AsciiStlIsWeldedWithinTolerance)
{
    expect_unit_cube(read_surface(testing::test_data("surface/cube_ascii.stl")));
    SurfaceReadOptions exact;
    exact.weld_tolerance = 0;
    const SurfaceMesh unwelded = read_surface(testing::test_data("surface/cube_ascii.stl"), exact);
    EXPECT_EQ(unwelded.num_vertices(), 9) << "one corner is off by 1e-9: only a tolerance merges it";
}

/// The cube as binary STL (little-endian, 50 bytes per triangle) or binary PLY.
std::string cube_binary(bool ply, bool big_endian = false)
{
    const SurfaceMesh cube = read_surface(testing::test_data("surface/cube.off"));
    Bytes b(big_endian);
    auto f32 = [&](double v) {
        const float f = static_cast<float>(v);
        std::int32_t bits;
        std::memcpy(&bits, &f, 4);
        b.i32(bits);
    };
    if (ply) {
        b.text(std::string("ply\nformat ") + (big_endian ? "binary_big_endian" : "binary_little_endian") +
               " 1.0\nelement vertex 8\nproperty float x\nproperty float y\nproperty float z\n"
               "element face 12\nproperty list uchar int vertex_indices\nend_header\n");
        for (int v = 0; v < 8; ++v)
            for (int k = 0; k < 3; ++k) f32(cube.V(v, k));
        for (int f = 0; f < 12; ++f) {
            b.text(std::string(1, '\x03'));
            for (int k = 0; k < 3; ++k) b.i32(cube.F(f, k));
        }
        return b.str();
    }
    b.text(std::string(80, ' '));
    b.i32(12);
    for (int f = 0; f < 12; ++f) {
        for (int k = 0; k < 3; ++k) f32(0);
        for (int c = 0; c < 3; ++c)
            for (int k = 0; k < 3; ++k) f32(cube.V(cube.F(f, c), k));
        b.text(std::string(2, '\0'));
    }
    return b.str();
}

TEST(ReadSurface, BinaryStlAndPly)
{
    const auto dir = testing::temp_dir("binary_surfaces");
    expect_unit_cube(read_surface(fixtures::write_bytes(dir / "cube.stl", cube_binary(false))));
    expect_unit_cube(read_surface(fixtures::write_bytes(dir / "cube.ply", cube_binary(true))));
    expect_unit_cube(read_surface(fixtures::write_bytes(dir / "cube_be.ply", cube_binary(true, true))));
}

TEST(ReadSurface, MalformedFilesGiveInputErrors)
{
    const auto dir = testing::temp_dir("bad_surfaces");
    const std::string stl = cube_binary(false);
    struct Bad {
        std::filesystem::path path;
        long line;
        const char* problem;
    };
    const Bad bad[] = {
        {testing::test_data("surface/truncated.off"), 2, "promises 8 vertices and 12 faces, but only 13 lines"},
        {testing::test_data("surface/huge_count.ply"), 0, "need at least 24000000013 bytes"},
        {fixtures::write_bytes(dir / "truncated.stl", stl.substr(0, stl.size() - 7)), 0,
         "byte offset 80: a binary STL with 12 triangles has 684 bytes, but this file has 677"},
        {fixtures::write_bytes(dir / "empty.obj", ""), 0, "the file is empty"},
        {fixtures::write_bytes(dir / "garbage.ply", "ply\nformat ascii 1.0\nelement vertex x\nend_header\n"), 3,
         "expected element count (an integer), found 'x'"},
        {testing::test_data("surface/index_out_of_range.off"), 12, "face uses vertex 9, but there are 8 (numbered from 0)"},
        // Found by fuzz/fuzz_read_surface: a misspelt 'property' left 2·10⁹ empty vertex
        // records, which Assimp read for minutes.
        {testing::test_data("surface/fuzz_misspelt_property.ply"), 4, "unknown PLY header line 'prope'"},
        // Found by fuzz/fuzz_read_surface: a face line shorter than its list length, after
        // which Assimp read a later number as a length and reserved 15 GB.
        {testing::test_data("surface/fuzz_list_length.ply"), 22,
         "PLY element 'face' entry 0 ends early: 3 more values expected on its line"},
        {fixtures::write_bytes(dir / "no_properties.ply",
                               "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nend_header\n"),
         3, "PLY element 'vertex' has 2000000000 entries but no properties"},
    };
    for (const Bad& b : bad) {
        SCOPED_TRACE(b.path.string());
        try {
            read_surface(b.path);
            ADD_FAILURE() << "expected an InputError";
        } catch (const InputError& e) {
            const std::string message = e.what();
            EXPECT_NE(message.find(b.path.filename().string()), std::string::npos) << message;
            EXPECT_NE(message.find(b.problem), std::string::npos) << message;
            EXPECT_EQ(e.line(), b.line) << message;
        }
    }
}

// Inputs found by fuzz/fuzz_read_surface that once ended the process (an assertion inside
// Assimp's triangulation): each must now read, or fail with an InputError, and never abort.
TEST(ReadSurface, FuzzFindingsReadOrFailCleanly)
{
    for (const char* file : {"surface/fuzz_comment_in_faces.ply"}) {
        SCOPED_TRACE(file);
        try {
            const SurfaceMesh surface = read_surface(testing::test_data(file));
            ASSERT_GT(surface.F.rows(), 0);
            EXPECT_GE(surface.F.minCoeff(), 0);
            EXPECT_LT(surface.F.maxCoeff(), surface.V.rows());
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("fuzz_"), std::string::npos) << e.what();
        }
    }
}

TEST(SurfaceMesh, OpenSurfacesAreRejectedBeforeMeshing)
{
    const SurfaceMesh open = read_surface(testing::test_data("surface/open_box.off"));
    EXPECT_EQ(surface_edges(open.F).open, 4);
    try {
        check_closed_surface(open, "open_box.off");
        FAIL();
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("4 open and 0 non-manifold edges"), std::string::npos) << e.what();
    }
}

// ---- Tetrahedralization (TetGen, optional) ---------------------------------------------------

#define SINEW_REQUIRE_TETGEN()                                                                   \
    if (!tetrahedralizer_available())                                                            \
    GTEST_SKIP() << "this build has no tetrahedral mesher (SINEW_WITH_TETGEN=OFF or "            \
                    "libtet1.5-dev absent)"

double total_volume(const TetMesh& mesh)
{
    double v = 0;
    for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) v += signed_volume(mesh.X, mesh.T, t);
    return v;
}

TEST(Tetrahedralize, CubeFillsItsVolumeWithQualityAndSizeBounds)
{
    SINEW_REQUIRE_TETGEN();
    const SurfaceMesh cube = read_surface(testing::test_data("surface/cube.obj"));
    TetrahedralizeOptions options;
    options.max_volume = 0.01;
    TetMesh mesh = tetrahedralize(cube, options, "cube.obj");
    EXPECT_EQ(validate_mesh(mesh, "cube.obj"), 0) << "TetGen's tets are positively oriented";
    EXPECT_NEAR(total_volume(mesh), 1.0, 1e-12);
    EXPECT_GE(mesh.num_tets(), 100) << "max volume 0.01 needs at least 100 tets";
    for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) ASSERT_LE(signed_volume(mesh.X, mesh.T, t), 0.01 + 1e-12);

    options.max_volume = 0;
    options.max_radius_edge_ratio = 0;
    options.preserve_surface = true;
    const TetMesh coarse = tetrahedralize(cube, options, "cube.obj");
    EXPECT_EQ(boundary_faces(coarse.T).rows(), 12) << "no refinement, surface kept";
    EXPECT_EQ(boundary_vertices(coarse.T).size(), 8);
}

TEST(Tetrahedralize, ReadMeshMeshesSurfacesAndCachesTheResult)
{
    SINEW_REQUIRE_TETGEN();
    const auto dir = testing::temp_dir("tet_cache");
    ReadOptions options;
    options.cache_directory = dir;
    options.tetrahedralize.max_volume = 0.05;
    const TetMesh first = read_mesh(testing::test_data("surface/cube.off"), options);
    const auto cached = tetrahedralization_cache_file(testing::test_data("surface/cube.off"), options);
    ASSERT_TRUE(std::filesystem::exists(cached));
    const TetMesh second = read_mesh(testing::test_data("surface/cube.off"), options);
    EXPECT_EQ(second.X, first.X) << "the cache stores coordinates exactly";
    EXPECT_EQ(second.T, first.T);
    options.tetrahedralize.max_volume = 0.02;
    EXPECT_NE(tetrahedralization_cache_file(testing::test_data("surface/cube.off"), options), cached)
        << "other options, other cache entry";
}

// ---- The shared surface meshes: README counts, and each one meshes ---------------------------

struct SharedSurface {
    const char* file;
    int vertices;   // after welding and dropping unused vertices
    int triangles;
    double volume;  // README's signed volume
};

const SharedSurface SHARED_SURFACES[] = {
    {"odedstein_spot_low_resolution.obj", 829, 1654, 0.680},
    {"odedstein_penguin.obj", 3362, 6720, 2.013},
    {"ftetwild_bunny.off", 3485, 6966, 7.54e-4},
    {"trimesh_featuretype.stl", 1722, 3476, 11.63},
    {"polyfem_octocat-coarse.ply", 1270, 2536, 23640},  // README: 1,416 in the file, 1,270 used
};

// What ctest prints for GetParam().
void PrintTo(const SharedSurface& surface, std::ostream* os) { *os << surface.file; }

class SharedSurfaceTest : public ::testing::TestWithParam<SharedSurface> {};

TEST_P(SharedSurfaceTest, ReadsWithTheReadmeCountsAndTetrahedralizes)
{
    const SharedSurface& expected = GetParam();
    SINEW_REQUIRE_SHARED_MESH(path, expected.file);
    const SurfaceMesh surface = read_surface(path);
    EXPECT_EQ(surface.num_vertices(), expected.vertices);
    EXPECT_EQ(surface.num_triangles(), expected.triangles);
    EXPECT_EQ(surface_edges(surface.F).open, 0);
    EXPECT_NEAR(signed_volume(surface), expected.volume, 2e-3 * expected.volume);

    SINEW_REQUIRE_TETGEN();
    TetrahedralizeOptions options;
    options.preserve_surface = true;
    TetMesh mesh = tetrahedralize(surface, options, path);
    validate_mesh(mesh, path);
    EXPECT_NEAR(total_volume(mesh), signed_volume(surface), 1e-9 * expected.volume);
    EXPECT_EQ(boundary_faces(mesh.T).rows(), expected.triangles) << "-Y keeps the surface";
}

INSTANTIATE_TEST_SUITE_P(ReadSurface, SharedSurfaceTest, ::testing::ValuesIn(SHARED_SURFACES),
                         [](const auto& param_info) {
                             std::string name = param_info.param.file;
                             for (char& c : name)
                                 if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                             return name;
                         });

}  // namespace
}  // namespace sinew::mesh
