#include <sinew/mesh/read_tetgen.hpp>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

using fixtures::two_tets_T;
using fixtures::two_tets_X;

TEST(ReadTetgen, OneBasedWithAttributesMarkersAndRegions)
{
    for (const char* file : {"mesh/two_tets.node", "mesh/two_tets.ele"}) {
        SCOPED_TRACE(file);
        const TetMesh mesh = read_tetgen(testing::test_data(file));
        EXPECT_EQ(mesh.X, two_tets_X());
        EXPECT_EQ(mesh.T, two_tets_T());
        EXPECT_EQ(mesh.region, (VecXi(2) << 3, 5).finished()) << "region attribute of .ele";
    }
}

TEST(ReadTetgen, ZeroBasedSharedMeshFromEitherFile)
{
    SINEW_REQUIRE_SHARED_MESH(node, "csc417_arma_6.node");
    SINEW_REQUIRE_SHARED_MESH(ele, "csc417_arma_6.ele");
    const TetMesh a = read_tetgen(node);
    const TetMesh b = read_tetgen(ele);
    EXPECT_EQ(a.X, b.X);
    EXPECT_EQ(a.T, b.T);
    // First tet of the file: "0 60 23 27 21", indices already 0-based.
    EXPECT_EQ(a.T.row(0), (Eigen::RowVector4i(60, 23, 27, 21)));
    EXPECT_EQ(a.T.minCoeff(), 0);
    EXPECT_EQ(a.region, VecXi::Zero(627));
}

TEST(ReadTetgen, NonIntegerRegionAttributeIsAnError)
{
    const auto dir = testing::temp_dir("attr");
    fixtures::write_bytes(dir / "m.node", "4 3\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
    fixtures::write_bytes(dir / "m.ele", "1 4 1\n0 0 1 2 3 1.5\n");
    try {
        read_tetgen(dir / "m.node");
        FAIL() << "expected an InputError";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("m.ele:2: the region attribute must be an integer"),
                  std::string::npos)
            << e.what();
    }
}

}  // namespace
}  // namespace sinew::mesh
