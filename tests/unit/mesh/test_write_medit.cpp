#include <sinew/mesh/write_medit.hpp>

#include <gtest/gtest.h>

#include <sinew/mesh/read_medit.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

using fixtures::two_tets_T;
using fixtures::two_tets_X;

TEST(WriteMedit, WriteThenReadGivesTheSameMesh)
{
    TetMesh mesh;
    mesh.X = two_tets_X();
    mesh.X(4, 0) = 0.1 + 0.2;  // a value whose shortest decimal form has 17 digits
    mesh.X(3, 2) = -1e-300;
    mesh.T = two_tets_T();
    mesh.region = (VecXi(2) << -4, 12).finished();
    const auto path = testing::temp_dir("round_trip") / "sub" / "m.mesh";
    write_medit(path, mesh);
    const TetMesh back = read_medit(path);
    EXPECT_EQ(back.X, mesh.X);
    EXPECT_EQ(back.T, mesh.T);
    EXPECT_EQ(back.region, mesh.region);
}

}  // namespace
}  // namespace sinew::mesh
