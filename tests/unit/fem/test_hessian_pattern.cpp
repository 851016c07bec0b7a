#include <sinew/fem/hessian_pattern.hpp>

#include <random>
#include <set>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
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

// A distributed run assembles the Hessian in shares, one per rank: its elements and the
// vertex blocks of the vertices it owns. Whatever the partition, the shares' matrices (element
// matrices, vertex blocks every share is handed, both masses) sum to the whole pattern's, and
// each share's structure covers only its own elements' vertices.
TEST(HessianPattern, SharesOfAPartitionSumToTheWholeMatrix)
{
    const auto mesh = testing::jittered_block(3, 2, 2, 0.1, 11);
    const int n = static_cast<int>(mesh.X.rows());
    const int num_tets = static_cast<int>(mesh.T.rows());
    std::mt19937 rng(13);
    std::vector<Mat12> K(static_cast<std::size_t>(num_tets));
    for (auto& k : K) {
        Mat12 A = Mat12::NullaryExpr([&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
        k = A + A.transpose();
    }
    std::vector<Mat3> blocks(static_cast<std::size_t>(n));
    for (auto& b : blocks) {
        Mat3 A = Mat3::NullaryExpr([&] { return std::uniform_real_distribution<double>(-1, 1)(rng); });
        b = A + A.transpose();
    }
    VecX volume = VecX::Constant(num_tets, 1e-3), density = VecX::LinSpaced(num_tets, 900, 1100);
    std::vector<bool> fixed(static_cast<std::size_t>(3 * n), false);
    for (int i = 0; i < 3 * n; i += 7) fixed[static_cast<std::size_t>(i)] = true;  // rollers
    for (int k = 0; k < 3; ++k) fixed[static_cast<std::size_t>(3 * 5 + k)] = true;  // a whole vertex
    const DofMap dofs(fixed);

    for (MassLumping lumping : {MassLumping::LUMPED, MassLumping::CONSISTENT}) {
        const Mass mass(mesh.T, n, volume, density, lumping);
        auto assemble = [&](const HessianPattern& pattern) {
            Eigen::SparseMatrix<double> H = pattern.make_matrix();
            std::span<double> values(H.valuePtr(), static_cast<std::size_t>(H.nonZeros()));
            for (Eigen::Index e = 0; e < pattern.tets().rows(); ++e)
                pattern.add_element(static_cast<int>(e), K[static_cast<std::size_t>(pattern.mesh_element(static_cast<int>(e)))],
                                    values);
            for (int v = 0; v < n; ++v) pattern.add_vertex_block(v, blocks[static_cast<std::size_t>(v)], values);
            mass.add_to_hessian(pattern, 2.5, values);
            return H;
        };
        const HessianPattern whole(mesh.T, n, dofs);
        EXPECT_TRUE(whole.is_whole());
        const MatX expected = MatX(assemble(whole));

        // Three shares of interleaved elements (so each share's elements are scattered and
        // most vertices sit on an interface); a vertex's blocks go to the lowest share using it.
        constexpr int shares = 3;
        std::vector<int> owner(static_cast<std::size_t>(n), shares);
        for (int e = 0; e < num_tets; ++e)
            for (int a = 0; a < 4; ++a) owner[static_cast<std::size_t>(mesh.T(e, a))] =
                std::min(owner[static_cast<std::size_t>(mesh.T(e, a))], e % shares);
        MatX sum = MatX::Zero(dofs.num_free(), dofs.num_free());
        for (int r = 0; r < shares; ++r) {
            HessianShare share;
            for (int e = r; e < num_tets; e += shares) share.elements.push_back(e);
            share.vertex_blocks.resize(static_cast<std::size_t>(n));
            for (int v = 0; v < n; ++v) share.vertex_blocks[static_cast<std::size_t>(v)] = owner[static_cast<std::size_t>(v)] == r;
            const HessianPattern pattern(mesh.T, n, dofs, share);
            EXPECT_FALSE(pattern.is_whole());
            ASSERT_EQ(pattern.tets().rows(), static_cast<Eigen::Index>(share.elements.size()));
            EXPECT_LT(pattern.num_nonzeros(), whole.num_nonzeros());
            const Eigen::SparseMatrix<double> H = assemble(pattern);
            // Its entries couple only vertices of its own elements.
            std::set<int> used;
            for (Eigen::Index e = 0; e < pattern.tets().rows(); ++e)
                for (int a = 0; a < 4; ++a) used.insert(pattern.tets()(e, a));
            for (Eigen::Index j = 0; j < H.outerSize(); ++j)
                for (int p = H.outerIndexPtr()[j]; p < H.outerIndexPtr()[j + 1]; ++p) {
                    EXPECT_TRUE(used.count(dofs.full_index(H.innerIndexPtr()[p]) / 3)) << "share " << r;
                    EXPECT_TRUE(used.count(dofs.full_index(static_cast<int>(j)) / 3)) << "share " << r;
                }
            sum += MatX(H);
        }
        EXPECT_LT((sum - expected).norm(), 1e-12 * expected.norm()) << "lumping " << static_cast<int>(lumping);
    }
}

TEST(HessianPattern, AShareNamingElementsOrVerticesTheMeshHasNotIsRefused)
{
    const auto mesh = testing::jittered_block(1, 1, 1, 0.0, 1);
    const int n = static_cast<int>(mesh.X.rows());
    const DofMap dofs(std::vector<bool>(static_cast<std::size_t>(3 * n), false));
    EXPECT_THROW(HessianPattern(mesh.T, n, dofs, HessianShare{{0, 6}, std::vector<char>(static_cast<std::size_t>(n), 1)}),
                 Error);
    EXPECT_THROW(HessianPattern(mesh.T, n, dofs, HessianShare{{0}, std::vector<char>(3, 1)}), Error);
    // A consistent mass refuses a whole pattern of another mesh's elements.
    const Mass mass(mesh.T, n, VecX::Constant(mesh.T.rows(), 1e-3), VecX::Constant(mesh.T.rows(), 1e3),
                    MassLumping::CONSISTENT);
    const Tets fewer = mesh.T.topRows(2);
    const HessianPattern other(fewer, n, dofs);
    Eigen::SparseMatrix<double> H = other.make_matrix();
    EXPECT_THROW(mass.add_to_hessian(other, 1.0, std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros()))),
                 Error);
}

// The mass alone (for accelerations) is the mass the whole Hessian pattern holds.
TEST(MassMatrix, FreeMatrixIsTheMassOfTheWholeHessianPattern)
{
    const auto mesh = testing::jittered_block(2, 2, 1, 0.1, 3);
    const int n = static_cast<int>(mesh.X.rows());
    std::vector<bool> fixed(static_cast<std::size_t>(3 * n), false);
    for (int i = 0; i < 3 * n; i += 4) fixed[static_cast<std::size_t>(i)] = true;
    const DofMap dofs(fixed);
    const HessianPattern pattern(mesh.T, n, dofs);
    const VecX volume = VecX::LinSpaced(mesh.T.rows(), 1e-3, 2e-3), density = VecX::Constant(mesh.T.rows(), 1e3);
    for (MassLumping lumping : {MassLumping::LUMPED, MassLumping::CONSISTENT}) {
        const Mass mass(mesh.T, n, volume, density, lumping);
        Eigen::SparseMatrix<double> H = pattern.make_matrix();
        mass.add_to_hessian(pattern, 1.0, std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())));
        const Eigen::SparseMatrix<double> M = mass.free_matrix(dofs);
        ASSERT_EQ(M.rows(), dofs.num_free());
        const MatX expected = MatX(H);
        EXPECT_LT((MatX(M) - expected).norm(), 1e-14 * expected.norm()) << "lumping " << static_cast<int>(lumping);
        EXPECT_EQ(MatX(M).triangularView<Eigen::StrictlyLower>().toDenseMatrix().norm(), 0.0);
    }
}

// Processes that each count their part of ½ (v − u)ᵀ M (v − u) and of M (v − u) (a distributed
// run's ranks: a lumped mass's rows of the vertices each owns, a consistent mass's blocks of each
// one's elements) have parts that sum to the whole. A lumped part touches only its vertices'
// rows, a consistent one only its elements' vertices.
TEST(MassMatrix, PartsOfTheProcessesSumToTheWholeKineticEnergyAndMomentum)
{
    const auto mesh = testing::jittered_block(2, 2, 1, 0.1, 3);
    const int n = static_cast<int>(mesh.X.rows());
    const int num_tets = static_cast<int>(mesh.T.rows());
    const VecX volume = VecX::LinSpaced(num_tets, 1e-3, 2e-3), density = VecX::LinSpaced(num_tets, 900, 1100);
    const VecX v = VecX::LinSpaced(3 * n, -1, 2), u = VecX::LinSpaced(3 * n, 0.5, -0.25).array().sin();
    const DofMap dofs(std::vector<bool>(static_cast<std::size_t>(3 * n), false));
    // Two processes: every third element and vertex, and the others.
    std::vector<HessianPattern> shares;
    std::vector<std::vector<int>> vertices(2);
    for (int r = 0; r < 2; ++r) {
        HessianShare share;
        for (int e = 0; e < num_tets; ++e)
            if ((e % 3 == 0) == (r == 0)) share.elements.push_back(e);
        share.vertex_blocks.assign(static_cast<std::size_t>(n), 0);
        shares.emplace_back(mesh.T, n, dofs, share);
    }
    for (int i = 0; i < n; ++i) vertices[i % 3 == 0 ? 0 : 1].push_back(i);
    for (MassLumping lumping : {MassLumping::LUMPED, MassLumping::CONSISTENT}) {
        SCOPED_TRACE(lumping == MassLumping::LUMPED ? "lumped" : "consistent");
        const Mass mass(mesh.T, n, volume, density, lumping);
        for (const VecX* reference : {&u, static_cast<const VecX*>(nullptr)}) {
            const VecX w = reference != nullptr ? VecX(v - u) : v;
            const double whole = mass.kinetic_energy(w);
            const VecX expected = 2.0 * mass.multiply(w);
            const VecX held = VecX::Constant(3 * n, 7.0);
            double sum = 0;
            VecX momentum = VecX::Zero(3 * n);
            for (int r = 0; r < 2; ++r) {
                const double part = mass.part_kinetic_energy(v, reference, vertices[static_cast<std::size_t>(r)],
                                                             shares[static_cast<std::size_t>(r)]);
                EXPECT_NE(part, 0.0);
                sum += part;
                VecX of_part = held;
                mass.add_part_momentum(v, reference, 2.0, vertices[static_cast<std::size_t>(r)],
                                       shares[static_cast<std::size_t>(r)], of_part);
                momentum += of_part - held;
                // What the part touches: its vertices (lumped), its elements' vertices (consistent).
                std::vector<bool> touched(static_cast<std::size_t>(n), false);
                if (lumping == MassLumping::LUMPED)
                    for (int i : vertices[static_cast<std::size_t>(r)]) touched[static_cast<std::size_t>(i)] = true;
                else
                    for (Eigen::Index e = 0; e < shares[static_cast<std::size_t>(r)].tets().rows(); ++e)
                        for (int a = 0; a < 4; ++a)
                            touched[static_cast<std::size_t>(shares[static_cast<std::size_t>(r)].tets()(e, a))] = true;
                for (int i = 0; i < n; ++i) {
                    if (!touched[static_cast<std::size_t>(i)]) {
                        EXPECT_EQ(of_part.segment<3>(3 * i), held.segment<3>(3 * i)) << "vertex " << i;
                    }
                }
            }
            EXPECT_NEAR(sum, whole, 1e-14 * whole);
            EXPECT_LT((momentum - expected).norm(), 1e-14 * expected.norm());
        }
        const HessianPattern nothing(mesh.T, n, dofs, HessianShare{{}, std::vector<char>(static_cast<std::size_t>(n), 0)});
        EXPECT_EQ(mass.part_kinetic_energy(v, &u, {}, nothing), 0.0);

        // A mass built for its parts alone (a distributed run's rank) gives the same parts and
        // shares, bit for bit, and refuses what needs a consistent mass's whole matrix.
        const Mass parts_only(mesh.T, n, volume, density, lumping, false);
        for (int r = 0; r < 2; ++r) {
            const HessianPattern& share = shares[static_cast<std::size_t>(r)];
            const std::vector<int>& own = vertices[static_cast<std::size_t>(r)];
            EXPECT_EQ(parts_only.part_kinetic_energy(v, &u, own, share), mass.part_kinetic_energy(v, &u, own, share));
            VecX a = VecX::Zero(3 * n), b = VecX::Zero(3 * n);
            parts_only.add_part_momentum(v, &u, 1.0, own, share, a);
            mass.add_part_momentum(v, &u, 1.0, own, share, b);
            EXPECT_EQ(a, b);
            Eigen::SparseMatrix<double> H_parts = share.make_matrix(), H = share.make_matrix();
            parts_only.add_to_hessian(share, 1.0, std::span<double>(H_parts.valuePtr(), static_cast<std::size_t>(H_parts.nonZeros())));
            mass.add_to_hessian(share, 1.0, std::span<double>(H.valuePtr(), static_cast<std::size_t>(H.nonZeros())));
            EXPECT_EQ(MatX(H_parts), MatX(H));
        }
        EXPECT_EQ(parts_only.vertex_masses(), mass.vertex_masses());
        if (lumping == MassLumping::CONSISTENT) {
            EXPECT_THROW(static_cast<void>(parts_only.multiply(v)), Error);
            EXPECT_THROW(static_cast<void>(parts_only.kinetic_energy(v)), Error);
            EXPECT_THROW(static_cast<void>(parts_only.free_matrix(dofs)), Error);
            EXPECT_THROW(static_cast<void>(parts_only.consistent_matrix()), Error);
        } else {
            EXPECT_EQ(parts_only.multiply(v), mass.multiply(v)) << "a lumped mass has no whole matrix to leave out";
        }
    }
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
