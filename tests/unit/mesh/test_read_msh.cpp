#include <sinew/mesh/read_msh.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/tet_geometry.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

using fixtures::region_counts;
using fixtures::two_tets_T;
using fixtures::two_tets_X;
using fixtures::write_bytes;

// The message of the InputError that reading `path` throws ("" when none is thrown).
std::string read_error(const std::filesystem::path& path)
{
    try {
        read_msh(path);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

TEST(ReadMsh, FourEncodingsOfOneMeshAgree)
{
    SINEW_REQUIRE_SHARED_MESH(ascii22, "polyfem_msh_test_22_ascii.msh");
    SINEW_REQUIRE_SHARED_MESH(binary22, "polyfem_msh_test_22_binary.msh");
    SINEW_REQUIRE_SHARED_MESH(ascii41, "polyfem_msh_test_41_ascii.msh");
    SINEW_REQUIRE_SHARED_MESH(binary41, "polyfem_msh_test_41_binary.msh");
    const TetMesh reference = read_msh(ascii22);
    EXPECT_EQ(region_counts(reference), (std::map<int, int>{{1, 1}, {2, 3}, {3, 1}}));
    for (const auto& path : {binary22, ascii41, binary41}) {
        SCOPED_TRACE(path.filename().string());
        const TetMesh mesh = read_msh(path);
        EXPECT_EQ(mesh.X, reference.X);
        EXPECT_EQ(mesh.T, reference.T);
        EXPECT_EQ(mesh.region, reference.region);
    }
}

// Each tet as its four vertex positions (sorted) and its region: a description of the mesh
// that does not depend on how the file numbers vertices and elements.
std::vector<std::pair<std::array<std::array<double, 3>, 4>, int>> geometric_tets(const TetMesh& m)
{
    std::vector<std::pair<std::array<std::array<double, 3>, 4>, int>> tets;
    for (Eigen::Index t = 0; t < m.T.rows(); ++t) {
        std::array<std::array<double, 3>, 4> corners;
        for (int k = 0; k < 4; ++k)
            corners[k] = {m.X(m.T(t, k), 0), m.X(m.T(t, k), 1), m.X(m.T(t, k), 2)};
        std::sort(corners.begin(), corners.end());
        tets.push_back({corners, m.region(t)});
    }
    std::sort(tets.begin(), tets.end());
    return tets;
}

TEST(ReadMsh, CubesInFormats22And41Agree)
{
    SINEW_REQUIRE_SHARED_MESH(v22, "polyfem_cubes_v22.msh");
    SINEW_REQUIRE_SHARED_MESH(v41, "polyfem_cubes_v41.msh");
    const TetMesh a = read_msh(v22);
    const TetMesh b = read_msh(v41);
    const std::map<int, int> expected{{1, 12'285}, {2, 8'726}, {3, 11'970}};
    EXPECT_EQ(region_counts(a), expected);
    EXPECT_EQ(region_counts(b), expected);
    // The 4.1 file numbers its nodes differently (tags up to 11,755), so compare geometry.
    ASSERT_EQ(a.num_vertices(), b.num_vertices());
    EXPECT_TRUE(geometric_tets(a) == geometric_tets(b));
}

TEST(ReadMsh, PhysicalNamesOfVolumesBecomeRegionNames)
{
    SINEW_REQUIRE_SHARED_MESH(path, "polyfem_gmsh_physical_sides_3d_v41.msh");
    const TetMesh mesh = read_msh(path);
    EXPECT_EQ(mesh.region_names, (std::map<int, std::string>{{41, "upper"}, {42, "lower"}}));
    EXPECT_EQ(region_counts(mesh), (std::map<int, int>{{41, 1}, {42, 1}}));
}

TEST(ReadMsh, BarWithMixedElementsAndNoPhysicalTags)
{
    SINEW_REQUIRE_SHARED_MESH(path, "polyfem_bar_bin41.msh");
    const TetMesh mesh = read_msh(path);
    EXPECT_EQ(mesh.num_tets(), 3'646);
    EXPECT_EQ(region_counts(mesh), (std::map<int, int>{{0, 3'646}}));
    EXPECT_TRUE(mesh.region_names.empty());
    const Vec3 extent = mesh.X.colwise().maxCoeff() - mesh.X.colwise().minCoeff();
    EXPECT_NEAR(extent.x(), 10.0, 1e-9);
}

TEST(ReadMsh, SparseNodeTagsSkippedElementsAndUnknownSections22)
{
    // Node tags 10…40 and 100000 (too sparse for a lookup table), a point, a line and a
    // triangle to skip, tets out of tag order, a $Comments section that mentions $Nodes.
    const TetMesh mesh = read_msh(testing::test_data("mesh/sparse_tags_22.msh"));
    EXPECT_EQ(mesh.X, two_tets_X());
    EXPECT_EQ(mesh.T, two_tets_T());
    EXPECT_EQ(mesh.region, (VecXi(2) << 1, 7).finished());
    EXPECT_EQ(mesh.region_names,
              (std::map<int, std::string>{{1, "soft tissue"}, {7, "bone"}}))
        << "only 3-D names are region names";
}

TEST(ReadMsh, ParametricNodesUnsortedTagsAndEntities41)
{
    const TetMesh mesh = read_msh(testing::test_data("mesh/parametric_41.msh"));
    EXPECT_EQ(mesh.X, two_tets_X());
    EXPECT_EQ(mesh.T, two_tets_T());
    EXPECT_EQ(mesh.region, (VecXi(2) << 5, 0).finished())
        << "tet 2 lies in volume 1 (physical 5), tet 4 in volume 2 (no physical tag)";
    EXPECT_EQ(mesh.region_names, (std::map<int, std::string>{{5, "jelly"}}));
}

TEST(ReadMsh, BinaryFilesInBothByteOrders)
{
    const auto dir = testing::temp_dir("binary");
    for (bool big_endian : {false, true}) {
        SCOPED_TRACE(big_endian ? "big-endian" : "little-endian");
        const TetMesh v22 =
            read_msh(write_bytes(dir / "v22.msh", fixtures::two_tets_msh22_binary(big_endian)));
        EXPECT_EQ(v22.X, two_tets_X());
        EXPECT_EQ(v22.T, two_tets_T());
        EXPECT_EQ(v22.region, (VecXi(2) << 5, 6).finished());

        const TetMesh v41 =
            read_msh(write_bytes(dir / "v41.msh", fixtures::two_tets_msh41_binary(big_endian)));
        EXPECT_EQ(v41.X, two_tets_X());
        EXPECT_EQ(v41.T, two_tets_T());
        EXPECT_EQ(v41.region, (VecXi(2) << 5, 5).finished());
        EXPECT_EQ(v41.region_names, (std::map<int, std::string>{{5, "jelly"}}));
    }
}

TEST(ReadMsh, BinaryErrors)
{
    const auto dir = testing::temp_dir("binary_errors");
    const std::string good = fixtures::two_tets_msh22_binary();
    const std::size_t nodes_start = good.find("$Nodes\n5\n") + 9;

    // Cut inside the third node (28 bytes per node).
    const std::string message =
        read_error(write_bytes(dir / "truncated.msh", good.substr(0, nodes_start + 2 * 28 + 10)));
    EXPECT_NE(message.find("truncated.msh: unexpected end of file in $Nodes: 2 of 5 nodes read"),
              std::string::npos)
        << message << "\n(binary data has no line numbers)";

    const std::string size4 =
        read_error(write_bytes(dir / "size4.msh", fixtures::two_tets_msh22_binary(false, 1, 4)));
    EXPECT_NE(size4.find("size4.msh:2: binary data size 4 is not supported"), std::string::npos)
        << size4;
    const std::string check =
        read_error(write_bytes(dir / "check.msh", fixtures::two_tets_msh22_binary(false, 7)));
    EXPECT_NE(check.find("check.msh:3: the binary endianness check must be the integer 1, found 7"),
              std::string::npos)
        << check;

    // A hostile node count in a 4.1 header: rejected without allocating for it.
    std::string huge = fixtures::two_tets_msh41_binary();
    const std::size_t header = huge.find("$Nodes\n") + 7 + 8;
    const std::uint64_t count = std::uint64_t{1} << 40;
    huge.replace(header, 8, reinterpret_cast<const char*>(&count), 8);
    const std::string huge_error = read_error(write_bytes(dir / "huge.msh", huge));
    EXPECT_NE(huge_error.find("the number of nodes is too large"), std::string::npos) << huge_error;

    // An element block longer than the file.
    const std::string v41 = fixtures::two_tets_msh41_binary();
    const std::string cut = v41.substr(0, v41.find("$EndElements") - 20);
    const std::string cut_error = read_error(write_bytes(dir / "cut41.msh", cut));
    EXPECT_NE(cut_error.find("unexpected end of file in $Elements"), std::string::npos)
        << cut_error;
}

TEST(ReadMsh, ReadMeshDispatchesAndValidates)
{
    const TetMesh mesh = read_mesh(testing::test_data("mesh/sparse_tags_22.msh"));
    EXPECT_EQ(mesh.num_tets(), 2);
    for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
        EXPECT_GT(signed_volume(mesh.X, mesh.T, t), 0);
}

}  // namespace
}  // namespace sinew::mesh
