#include <sinew/mesh/boundary_faces.hpp>

#include <algorithm>
#include <chrono>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/tet_geometry.hpp>

#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

TEST(BoundaryFaces, LocalFacesPointOutOfAPositiveTet)
{
    const Points X = fixtures::two_tets_X().topRows(4);
    const Vec3 centroid = X.colwise().mean();
    for (const auto& face : TET_FACES) {
        const Vec3 a = X.row(face[0]), b = X.row(face[1]), c = X.row(face[2]);
        EXPECT_GT((b - a).cross(c - a).dot(a - centroid), 0);
    }
}

TEST(BoundaryFaces, OneTetAndTwoTetsSharingAFace)
{
    Tets one(1, 4);
    one << 0, 1, 2, 3;
    Triangles F = boundary_faces(one);
    ASSERT_EQ(F.rows(), 4);
    EXPECT_EQ(F.row(0), (Eigen::RowVector3i(1, 2, 3))) << "in TET_FACES order";
    EXPECT_EQ(F.row(3), (Eigen::RowVector3i(0, 2, 1)));

    // The two tets share face {1, 2, 3}; the order is by owning tet, then local face.
    F = boundary_faces(fixtures::two_tets_T());
    Triangles expected(6, 3);
    expected << 0, 3, 2, 0, 1, 3, 0, 2, 1, 2, 3, 4, 1, 4, 3, 1, 2, 4;
    EXPECT_EQ(F, expected);
    EXPECT_EQ(boundary_vertices(fixtures::two_tets_T()), (VecXi(5) << 0, 1, 2, 3, 4).finished());
}

TEST(BoundaryFaces, EmptyAndInvalidInput)
{
    EXPECT_EQ(boundary_faces(Tets(0, 4)).rows(), 0);
    EXPECT_EQ(boundary_vertices(Tets(0, 4)).size(), 0);
    Tets bad(1, 4);
    bad << 0, 1, -2, 3;
    EXPECT_THROW(boundary_faces(bad), Error);
}

TEST(BoundaryFaces, BoxBoundaryVerticesAreTheGridsOuterLayer)
{
    const int n = 4;
    const TetMesh mesh = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(n, n, n));
    const VecXi B = boundary_vertices(mesh.T);
    EXPECT_EQ(B.size(), (n + 1) * (n + 1) * (n + 1) - (n - 1) * (n - 1) * (n - 1));
    EXPECT_TRUE(std::is_sorted(B.data(), B.data() + B.size()));
    for (Eigen::Index i = 0; i < B.size(); ++i) {
        const Vec3 x = mesh.X.row(B(i));
        EXPECT_TRUE((x.array() == 0).any() || (x.array() == 1).any()) << x.transpose();
    }
}

TEST(BoundaryFaces, ScalesToHundredsOfThousandsOfTets)
{
    // 384,000 tets. Not a benchmark: the bound only catches an accidentally quadratic method.
    const int n = 40;
    const TetMesh mesh = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(n, n, n));
    const auto start = std::chrono::steady_clock::now();
    const Triangles F = boundary_faces(mesh.T);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_EQ(F.rows(), 2 * 2 * 3 * n * n);
    EXPECT_LT(seconds, 1.0);
}

}  // namespace
}  // namespace sinew::mesh
