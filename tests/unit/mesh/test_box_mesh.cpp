#include <sinew/mesh/box_mesh.hpp>

#include <map>
#include <utility>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/mesh/boundary_faces.hpp>
#include <sinew/mesh/tet_geometry.hpp>
#include <sinew/mesh/validate_mesh.hpp>

namespace sinew::mesh {
namespace {

TEST(BoxMesh, CountsVolumeOrientationAndClosedOutwardBoundary)
{
    const Vec3 lo(-1, 0, 2), hi(2, 0.5, 4);
    for (const Vec3i& cells : {Vec3i(1, 1, 1), Vec3i(3, 2, 4), Vec3i(5, 1, 2)}) {
        SCOPED_TRACE(::testing::Message() << cells.transpose());
        const int nx = cells.x(), ny = cells.y(), nz = cells.z();
        TetMesh mesh = box_mesh(lo, hi, cells);
        EXPECT_EQ(mesh.num_vertices(), (nx + 1) * (ny + 1) * (nz + 1));
        EXPECT_EQ(mesh.num_tets(), 6 * nx * ny * nz);
        EXPECT_EQ(mesh.region, VecXi::Zero(mesh.num_tets()));
        EXPECT_EQ(Vec3(mesh.X.colwise().minCoeff()), lo);
        EXPECT_EQ(Vec3(mesh.X.colwise().maxCoeff()), hi) << "the far corner is exact";

        const double box_volume = 3.0 * 0.5 * 2.0;
        double volume = 0;
        for (Eigen::Index t = 0; t < mesh.T.rows(); ++t) {
            const double v = signed_volume(mesh.X, mesh.T, t);
            ASSERT_GT(v, 0) << "tet " << t;
            EXPECT_NEAR(v, box_volume / mesh.num_tets(), 1e-14);
            volume += v;
        }
        EXPECT_NEAR(volume, box_volume, 1e-13);
        EXPECT_EQ(validate_mesh(mesh, "box"), 0);

        // Conforming: every cell face on the box is 2 triangles and no interior face is
        // reported (a non-matching subdivision would leave interior faces used once).
        const Triangles F = boundary_faces(mesh.T);
        EXPECT_EQ(F.rows(), 2 * 2 * (nx * ny + ny * nz + nx * nz));

        // Closed: every boundary edge is used by exactly two boundary faces, once in each
        // direction (consistent orientation).
        std::map<std::pair<int, int>, int> directed;
        for (Eigen::Index f = 0; f < F.rows(); ++f)
            for (int k = 0; k < 3; ++k) ++directed[{F(f, k), F(f, (k + 1) % 3)}];
        for (const auto& [edge, count] : directed) {
            EXPECT_EQ(count, 1) << edge.first << "-" << edge.second;
            EXPECT_EQ(directed.count({edge.second, edge.first}), 1u);
        }

        // Outward: divergence theorem, V = Σ_f (a · (b × c)) / 6 over outward faces.
        double enclosed = 0;
        for (Eigen::Index f = 0; f < F.rows(); ++f) {
            const Vec3 a = mesh.X.row(F(f, 0)), b = mesh.X.row(F(f, 1)), c = mesh.X.row(F(f, 2));
            enclosed += a.dot(b.cross(c)) / 6;
        }
        EXPECT_NEAR(enclosed, volume, 1e-12);
    }
}

TEST(BoxMesh, VertexNumberingIsTheDocumentedOne)
{
    const TetMesh mesh = box_mesh(Vec3(0, 0, 0), Vec3(2, 3, 4), Vec3i(2, 3, 4));
    // Vertex (i, j, k) = i + 3 (j + 4 k) sits at (i, j, k) for unit cells.
    EXPECT_EQ(Vec3(mesh.X.row(1 + 3 * (2 + 4 * 3))), Vec3(1, 2, 3));
}

TEST(BoxMesh, RejectsBadArguments)
{
    EXPECT_THROW(box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(0, 1, 1)), Error);
    EXPECT_THROW(box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(1, -2, 1)), Error);
    EXPECT_THROW(box_mesh(Vec3(0, 0, 0), Vec3(1, 0, 1), Vec3i(1, 1, 1)), Error);
    EXPECT_THROW(box_mesh(Vec3(0, 0, 2), Vec3(1, 1, 1), Vec3i(1, 1, 1)), Error);
    EXPECT_THROW(box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(2000, 2000, 2000)), Error)
        << "more tets than an int can index";
    try {
        box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(0, 1, 1));
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("cells must be at least 1"), std::string::npos);
    }
}

}  // namespace
}  // namespace sinew::mesh
