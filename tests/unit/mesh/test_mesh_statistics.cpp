#include <sinew/mesh/mesh_statistics.hpp>

#include <cmath>

#include <gtest/gtest.h>

#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/read_msh.hpp>

#include "support/paths.hpp"

namespace sinew::mesh {
namespace {

TEST(MeshStatistics, BoxWithAnUnusedVertexAndTwoRegions)
{
    TetMesh mesh = box_mesh(Vec3(0, 0, 0), Vec3(2, 1, 1), Vec3i(2, 1, 1));
    mesh.X.conservativeResize(mesh.X.rows() + 1, 3);
    mesh.X.row(mesh.X.rows() - 1) << 5, -1, 0;  // used by no tet, but widens the box
    mesh.region.tail(6).setConstant(7);
    mesh.region_names[7] = "right half";

    const MeshStatistics s = mesh_statistics(mesh);
    EXPECT_EQ(s.num_vertices, 13);
    EXPECT_EQ(s.num_tets, 12);
    EXPECT_EQ(s.num_boundary_faces, 2 * 2 * (2 + 1 + 2));
    EXPECT_EQ(s.num_unused_vertices, 1);
    EXPECT_EQ(s.bbox_min, Vec3(0, -1, 0));
    EXPECT_EQ(s.bbox_max, Vec3(5, 1, 1));
    EXPECT_NEAR(s.total_volume, 2.0, 1e-14);
    EXPECT_NEAR(s.min_volume, 1.0 / 6, 1e-15);
    EXPECT_NEAR(s.max_volume, 1.0 / 6, 1e-15);
    EXPECT_NEAR(s.mean_volume, 1.0 / 6, 1e-15);
    const double kuhn_quality = 12 * std::cbrt(0.25) / 10;  // see test_tet_geometry
    EXPECT_NEAR(s.min_quality, kuhn_quality, 1e-14);
    EXPECT_NEAR(s.mean_quality, kuhn_quality, 1e-14);
    ASSERT_EQ(s.regions.size(), 2u);
    EXPECT_EQ(s.regions[0].tag, 0);
    EXPECT_EQ(s.regions[0].num_tets, 6);
    EXPECT_EQ(s.regions[0].name, "");
    EXPECT_EQ(s.regions[1].tag, 7);
    EXPECT_EQ(s.regions[1].num_tets, 6);
    EXPECT_EQ(s.regions[1].name, "right half");
}

TEST(MeshStatistics, EmptyMeshIsAllZeros)
{
    const MeshStatistics s = mesh_statistics(TetMesh{});
    EXPECT_EQ(s.num_vertices, 0);
    EXPECT_EQ(s.num_tets, 0);
    EXPECT_EQ(s.total_volume, 0);
    EXPECT_TRUE(s.regions.empty());
}

TEST(MeshStatistics, NamedRegionsOfARealMesh)
{
    SINEW_REQUIRE_SHARED_MESH(path, "polyfem_gmsh_physical_sides_3d_v41.msh");
    const MeshStatistics s = mesh_statistics(read_msh(path));
    ASSERT_EQ(s.regions.size(), 2u);
    EXPECT_EQ(s.regions[0].name, "upper");
    EXPECT_EQ(s.regions[1].name, "lower");
    EXPECT_GT(s.min_quality, 0);
    EXPECT_LE(s.mean_quality, 1);
}

}  // namespace
}  // namespace sinew::mesh
