// The smoothness term of per-element fits: zero on constant fields, a weighted graph Laplacian
// over face-adjacent tets (weights checked by hand on two tets), the prior's volume weights,
// the continuum limit β/2·⟨|L∇θ|²⟩ on a linear field, and bad weights refused.

#include <sinew/common/error.hpp>
#include <sinew/fitting/regularizer.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/boundary_faces.hpp>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numeric>

namespace sinew::testing {
namespace {

std::vector<int> identity_parameters(int n)
{
    std::vector<int> own(static_cast<std::size_t>(n));
    std::iota(own.begin(), own.end(), 0);
    return own;
}

VecX centroid_x(const mesh::TetMesh& mesh)
{
    VecX x(mesh.num_tets());
    for (int e = 0; e < mesh.num_tets(); ++e) {
        x[e] = 0;
        for (int a = 0; a < 4; ++a) x[e] += mesh.X(mesh.T(e, a), 0) / 4;
    }
    return x;
}

TEST(Regularizer, ConstantFieldsCostNothingAndPairsAreTheInteriorFaces)
{
    const mesh::TetMesh mesh = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 2, 1), Vec3i(3, 4, 2));
    const int n = mesh.num_tets();
    const VecX theta0 = VecX::Constant(n, std::log(3e4));
    const fitting::Regularizer R(mesh, identity_parameters(n), n, theta0, 2.0, 0.1);
    // Every interior face once: (4·#T − #boundary faces) / 2.
    const int boundary = static_cast<int>(mesh::boundary_faces(mesh.T).rows());
    EXPECT_EQ(static_cast<int>(R.pairs().size()), (4 * n - boundary) / 2);
    EXPECT_EQ(R.num_residuals(), static_cast<int>(R.pairs().size()) + n);
    EXPECT_LT(R.residuals(theta0).norm(), 1e-12);
    // Any constant: the Laplacian part is zero, the prior's is α/2 c² (its weights sum to 1).
    const double c = 0.7;
    const VecX r = R.residuals(theta0.array() + c);
    EXPECT_LT(r.head(static_cast<Eigen::Index>(R.pairs().size())).norm(), 1e-12);
    EXPECT_NEAR(0.5 * r.tail(n).squaredNorm(), 0.5 * 0.1 * c * c, 1e-12);
    // J·1 = 0 on the smoothness rows: the constant is its null space.
    const VecX ones = VecX::Ones(n);
    EXPECT_LT((R.jacobian() * ones).head(static_cast<Eigen::Index>(R.pairs().size())).norm(), 1e-12);
    // A field that is not constant costs something.
    EXPECT_GT(R.residuals(theta0 + centroid_x(mesh)).head(static_cast<Eigen::Index>(R.pairs().size())).norm(), 0.1);
}

TEST(Regularizer, TwoTetsHaveTheWeightOfTheirSharedFace)
{
    mesh::TetMesh mesh;
    mesh.X.resize(5, 3);
    mesh.X << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 1, 1, 1;
    mesh.T.resize(2, 4);
    mesh.T << 0, 1, 2, 3, 1, 2, 3, 4;
    const double beta = 3.0;
    const fitting::Regularizer R(mesh, {0, 1}, 2, VecX::Zero(2), beta, 0.0);
    ASSERT_EQ(R.pairs().size(), 1u);
    // By hand: face (1, 2, 3) of area √3/2; centroids (¼, ¼, ¼) and (½, ½, ½); V = ⅙ + ⅓.
    const double area = std::sqrt(3.0) / 2;
    const double distance = std::sqrt(3.0) / 4;
    const double volume = 1.0 / 6 + 1.0 / 3;
    const double L2 = 3.0;  // the bounding box is the unit cube
    const double w = std::sqrt(L2 / volume * area / distance);
    EXPECT_NEAR(R.pairs()[0].weight, w, 1e-12);
    const VecX r = R.residuals(Eigen::Vector2d(0.2, -0.3));
    ASSERT_EQ(r.size(), 1);
    EXPECT_NEAR(std::abs(r[0]), std::sqrt(beta) * w * 0.5, 1e-12);
    // Linear in θ: the Jacobian reproduces it.
    EXPECT_NEAR((R.jacobian() * Eigen::Vector2d(0.2, -0.3))[0], r[0], 1e-14);
}

// On a linear field θ = g x the term approximates β/2 L² g² (the volume mean of |L∇θ|²): the
// two-point flux over tets whose centroid line is not normal to the face is not exact, and the
// boundary tets miss part of their flux; the ratio tends to 1 as the box is refined.
TEST(Regularizer, LinearFieldsCostAboutTheContinuumValueOnEveryRefinement)
{
    const double beta = 1.0;
    const double g = 0.8;
    std::vector<double> ratios;
    for (int cells : {2, 4, 8}) {
        const mesh::TetMesh mesh = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(cells, cells, cells));
        const int n = mesh.num_tets();
        const fitting::Regularizer R(mesh, identity_parameters(n), n, VecX::Zero(n), beta, 0.0);
        const double L2 = 3.0;
        const double cost = 0.5 * R.residuals(g * centroid_x(mesh)).squaredNorm();
        ratios.push_back(cost / (0.5 * beta * L2 * g * g));
        std::printf("measured: %d³ cells, cost / continuum = %.4f\n", cells, ratios.back());
    }
    // Measured: 0.806, 0.959, 1.036 (the boundary tets' share of the error shrinks with h).
    for (double ratio : ratios) {
        EXPECT_GT(ratio, 0.75);
        EXPECT_LT(ratio, 1.1);
    }
    EXPECT_NEAR(ratios.back(), 1.0, 0.05);
    EXPECT_LT(std::abs(ratios[1] - 1), std::abs(ratios[0] - 1));
}

TEST(Regularizer, OnlyTetsWithTheirOwnParameterArePaired)
{
    const mesh::TetMesh mesh = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(2, 2, 2));
    std::vector<int> own(static_cast<std::size_t>(mesh.num_tets()), -1);
    own[0] = 0;
    own[1] = 1;
    const fitting::Regularizer R(mesh, own, 3, VecX::Zero(3), 1.0, 0.0);
    for (const fitting::Regularizer::Pair& pair : R.pairs()) {
        EXPECT_LE(pair.a, 1);
        EXPECT_LE(pair.b, 1);
    }
    // Parameter 2 (shared by other tets) has no column entries.
    EXPECT_EQ(R.jacobian().col(2).norm(), 0.0);
}

TEST(Regularizer, RefusesNegativeWeights)
{
    const mesh::TetMesh mesh = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(1, 1, 1));
    const int n = mesh.num_tets();
    EXPECT_THROW(fitting::Regularizer(mesh, identity_parameters(n), n, VecX::Zero(n), -1.0, 0.0), Error);
    EXPECT_THROW(fitting::Regularizer(mesh, identity_parameters(n), n, VecX::Zero(n), 1.0, -1e-3), Error);
    EXPECT_THROW(fitting::Regularizer(mesh, identity_parameters(n), n, VecX::Zero(n), std::nan(""), 0.0), Error);
}

}  // namespace
}  // namespace sinew::testing
