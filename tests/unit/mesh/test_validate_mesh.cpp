#include <sinew/mesh/validate_mesh.hpp>

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/tet_geometry.hpp>

#include "support/paths.hpp"
#include "unit/mesh/mesh_test_support.hpp"

namespace sinew::mesh {
namespace {

TetMesh two_tets()
{
    TetMesh mesh;
    mesh.X = fixtures::two_tets_X();
    mesh.T = fixtures::two_tets_T();
    return mesh;
}

// The problem of the InputError that validate_mesh throws ("" when none).
std::string validation_error(TetMesh mesh)
{
    try {
        validate_mesh(mesh, "source.mesh");
    } catch (const InputError& e) {
        EXPECT_EQ(e.file(), "source.mesh");
        EXPECT_EQ(e.line(), 0);
        return e.problem();
    }
    return "";
}

TEST(ValidateMesh, NegativeTetInAFileIsReorientedWithOneWarning)
{
    ScopedLogCapture log;
    const TetMesh mesh = read_mesh(testing::test_data("mesh/negative_tet.mesh"));
    EXPECT_EQ(mesh.T.row(0), (Eigen::RowVector4i(0, 2, 3, 1)))
        << "the last two vertices of the inverted tet are swapped";
    EXPECT_EQ(mesh.T.row(1), (Eigen::RowVector4i(1, 2, 3, 4))) << "the positive tet is kept";
    for (Eigen::Index t = 0; t < mesh.T.rows(); ++t)
        EXPECT_GT(signed_volume(mesh.X, mesh.T, t), 0);
    EXPECT_NE(log.text().find("warning: "), std::string::npos) << log.text();
    EXPECT_NE(log.text().find("negative_tet.mesh: reoriented 1 of 2 tets"), std::string::npos)
        << log.text();
    EXPECT_EQ(std::count(log.text().begin(), log.text().end(), '\n'), 1) << "one warning only";
}

TEST(ValidateMesh, ReturnsTheNumberReorientedAndFillsRegions)
{
    TetMesh mesh = two_tets();
    mesh.T.row(0) << 1, 0, 2, 3;
    mesh.T.row(1) << 2, 1, 3, 4;
    ScopedLogCapture log;
    EXPECT_EQ(validate_mesh(mesh, "m"), 2);
    EXPECT_NE(log.text().find("reoriented 2 of 2 tets"), std::string::npos) << log.text();
    EXPECT_EQ(mesh.region, VecXi::Zero(2));
    EXPECT_EQ(validate_mesh(mesh, "m"), 0) << "a second pass finds nothing to do";
}

TEST(ValidateMesh, RejectsWhatCannotBeRepaired)
{
    EXPECT_NE(validation_error(TetMesh{}).find("no vertices"), std::string::npos);

    TetMesh no_tets = two_tets();
    no_tets.T.resize(0, 4);
    EXPECT_NE(validation_error(no_tets).find("no tetrahedra"), std::string::npos);

    TetMesh nan = two_tets();
    nan.X(3, 1) = std::numeric_limits<double>::quiet_NaN();
    EXPECT_NE(validation_error(nan).find("vertex 3 (counting from 0) has a coordinate that is "
                                         "not a finite number"),
              std::string::npos);

    TetMesh out_of_range = two_tets();
    out_of_range.T(1, 2) = 5;
    EXPECT_NE(validation_error(out_of_range).find("tet 1 (vertices 1, 2, 5, 4; indices from 0) "
                                                  "refers to vertex 5 but the mesh has 5 vertices"),
              std::string::npos);

    TetMesh negative = two_tets();
    negative.T(0, 0) = -1;
    EXPECT_NE(validation_error(negative).find("refers to vertex -1"), std::string::npos);

    TetMesh repeated = two_tets();
    repeated.T(1, 3) = 1;
    EXPECT_NE(validation_error(repeated).find("uses vertex 1 twice"), std::string::npos);

    TetMesh regions = two_tets();
    regions.region = VecXi::Zero(3);
    EXPECT_NE(validation_error(regions).find("2 tets but 3 region tags"), std::string::npos);
}

TEST(ValidateMesh, DegenerateThresholdIsRelativeToTheTetSize)
{
    // A tet of height h over a unit right triangle has volume h/6 and mean edge ≈ 1.
    const auto flat = [](double scale, double height) {
        TetMesh mesh;
        mesh.X.resize(4, 3);
        mesh.X << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, height;
        mesh.X *= scale;
        mesh.T.resize(1, 4);
        mesh.T << 0, 1, 2, 3;
        return mesh;
    };
    for (double scale : {1e-6, 1.0, 1e6}) {
        SCOPED_TRACE(scale);
        EXPECT_EQ(validation_error(flat(scale, 1e-9)), "") << "thin but not degenerate";
        const std::string message = validation_error(flat(scale, 1e-13));
        EXPECT_NE(message.find("tet 0 (vertices 0, 1, 2, 3; indices from 0) is degenerate"),
                  std::string::npos)
            << message;
        EXPECT_NE(validation_error(flat(scale, 0.0)).find("degenerate"), std::string::npos);
    }
}

TEST(ValidateMesh, FailureLeavesTheMeshUnchanged)
{
    TetMesh mesh = two_tets();
    mesh.T.row(0) << 1, 0, 2, 3;  // inverted, would be repaired
    mesh.X.row(4) = mesh.X.row(1) + mesh.X.row(2) - mesh.X.row(3);  // makes tet 1 flat
    const Tets before = mesh.T;
    EXPECT_THROW(validate_mesh(mesh, "m"), InputError);
    EXPECT_EQ(mesh.T, before);
}

}  // namespace
}  // namespace sinew::mesh
