#include <sinew/fem/hessian_pattern.hpp>

#include <random>
#include <set>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <sinew/fem/assembly_order.hpp>
#include <sinew/fem/mass_matrix.hpp>

#include "support/finite_difference.hpp"
#include "unit/fem/fem_fixtures.hpp"

namespace sinew::fem {
namespace {

// The scattered upper triangle equals a dense assembly restricted to the free DOFs, with
// whole vertices fixed, single coordinates fixed (rollers) and everything free.
TEST(HessianPattern, ScatterEqualsDenseAssemblyForAnyFixedSet)
{
    const auto mesh = testing::jittered_block(3, 2, 2, 0.1, 4);
    const int n = static_cast<int>(mesh.X.rows());
    std::mt19937 rng(5);
    std::vector<Mat12> K(mesh.T.rows());
    for (auto& k : K) {
        Mat12 A = Mat12::NullaryExpr([&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
        k = A + A.transpose();
    }
    for (int scenario = 0; scenario < 3; ++scenario) {
        std::vector<bool> fixed(3 * n, false);
        if (scenario == 1)
            for (int v = 0; v < n; v += 4) fixed[3 * v] = fixed[3 * v + 1] = fixed[3 * v + 2] = true;
        if (scenario == 2)
            for (int i = 0; i < 3 * n; i += 5) fixed[i] = true;
        const DofMap dofs(fixed);
        const HessianPattern pattern(mesh.T, n, dofs);
        Eigen::SparseMatrix<double> H = pattern.make_matrix();
        std::span<double> values(H.valuePtr(), static_cast<std::size_t>(H.nonZeros()));
        for (Eigen::Index e = 0; e < mesh.T.rows(); ++e) pattern.add_element(static_cast<int>(e), K[e], values);
        pattern.add_vertex_block(3, Mat3::Identity() * 7.0, values);

        MatX dense = MatX::Zero(3 * n, 3 * n);
        for (Eigen::Index e = 0; e < mesh.T.rows(); ++e)
            for (int a = 0; a < 4; ++a)
                for (int b = 0; b < 4; ++b)
                    dense.block<3, 3>(3 * mesh.T(e, a), 3 * mesh.T(e, b)) += K[e].block<3, 3>(3 * a, 3 * b);
        dense.block<3, 3>(9, 9) += Mat3::Identity() * 7.0;
        MatX reduced(dofs.num_free(), dofs.num_free());
        for (int i = 0; i < dofs.num_free(); ++i)
            for (int j = 0; j < dofs.num_free(); ++j) reduced(i, j) = dense(dofs.full_index(i), dofs.full_index(j));
        const MatX assembled = MatX(H).triangularView<Eigen::Upper>();
        const MatX expected = reduced.triangularView<Eigen::Upper>();
        EXPECT_LT((assembled - expected).norm(), 1e-12 * expected.norm()) << "scenario " << scenario;
        // Rows of each column sorted and only upper entries stored.
        for (Eigen::Index j = 0; j < H.outerSize(); ++j) {
            for (int p = H.outerIndexPtr()[j]; p < H.outerIndexPtr()[j + 1]; ++p) {
                ASSERT_LE(H.innerIndexPtr()[p], j);
                if (p > H.outerIndexPtr()[j]) {
                    ASSERT_LT(H.innerIndexPtr()[p - 1], H.innerIndexPtr()[p]);
                }
            }
        }
    }
}

TEST(AssemblyOrder, PartitionsOfAColourShareNoVertexAndEveryElementIsVisitedOnce)
{
    const auto mesh = testing::jittered_block(6, 4, 4, 0.1, 6);
    for (int size : {1, 7, 64, 10000}) {
        const AssemblyOrder order = assembly_order(mesh.X, mesh.T, size);
        std::vector<int> seen_elements(mesh.T.rows(), 0);
        for (int e : order.elements) ++seen_elements[e];
        for (int count : seen_elements) ASSERT_EQ(count, 1);
        int partitions = 0;
        for (const std::vector<int>& color : order.colors) {
            std::set<int> vertices;
            for (int p : color) {
                std::set<int> own;
                for (int i = order.partition_starts[p]; i < order.partition_starts[p + 1]; ++i)
                    for (int a = 0; a < 4; ++a) own.insert(mesh.T(order.elements[i], a));
                for (int v : own) EXPECT_TRUE(vertices.insert(v).second) << "size " << size << ": vertex " << v;
                ++partitions;
            }
        }
        EXPECT_EQ(partitions + 1, static_cast<int>(order.partition_starts.size()));
    }
    // Consecutive elements along the curve are close: the mean centroid jump is a few cells.
    const AssemblyOrder order = assembly_order(mesh.X, mesh.T, 64);
    auto centroid = [&](int e) {
        Vec3 c = Vec3::Zero();
        for (int a = 0; a < 4; ++a) c += mesh.X.row(mesh.T(e, a)).transpose() / 4;
        return c;
    };
    double jump = 0;
    for (std::size_t i = 1; i < order.elements.size(); ++i)
        jump += (centroid(order.elements[i]) - centroid(order.elements[i - 1])).norm();
    EXPECT_LT(jump / double(order.elements.size() - 1), 0.1);  // cell size 0.1
}

TEST(MassMatrix, LumpedAndConsistentCarryTheSameMassAndMoments)
{
    const auto mesh = testing::jittered_block(2, 3, 2, 0.15, 7);
    const int n = static_cast<int>(mesh.X.rows());
    VecX volume(mesh.T.rows());
    for (Eigen::Index e = 0; e < mesh.T.rows(); ++e) {
        Mat3 D;
        for (int c = 0; c < 3; ++c) D.col(c) = (mesh.X.row(mesh.T(e, c + 1)) - mesh.X.row(mesh.T(e, 0))).transpose();
        volume[e] = D.determinant() / 6;
    }
    const VecX density = VecX::LinSpaced(mesh.T.rows(), 900, 1100);
    const double total = density.dot(volume);
    const Mass lumped(mesh.T, n, volume, density, MassLumping::LUMPED);
    const Mass consistent(mesh.T, n, volume, density, MassLumping::CONSISTENT);
    EXPECT_NEAR(lumped.total(), total, 1e-12 * total);
    // A rigid translation has the same momentum and kinetic energy under both masses.
    VecX v(3 * n);
    for (int i = 0; i < n; ++i) v.segment<3>(3 * i) = Vec3(1, -2, 0.5);
    EXPECT_NEAR(consistent.kinetic_energy(v), lumped.kinetic_energy(v), 1e-12 * total);
    EXPECT_NEAR(consistent.kinetic_energy(v), 0.5 * total * 5.25, 1e-12 * total);
    // The consistent element mass is symmetric positive definite.
    const Mat12 Me = consistent_element_mass(1000, 1e-3);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<Mat12>(Me).eigenvalues().minCoeff(), 0);
}

}  // namespace
}  // namespace sinew::fem
