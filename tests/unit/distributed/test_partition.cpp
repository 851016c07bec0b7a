// The partition and ownership maps: every element on exactly one rank, every free DOF owned by
// exactly one rank in a rank-contiguous numbering, and the ghosts exactly the DOFs of a rank's
// elements that others own.

#include <algorithm>
#include <set>

#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/distributed/partition.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include "unit/distributed/partition_case.hpp"

namespace sinew::distributed {
namespace {

using testing::box_case;
using Case = testing::PartitionCase;

TEST(Partition, EveryElementOnExactlyOneRankInNearlyEqualShares)
{
    const Case c = box_case();
    const int nt = c.mesh.num_tets();
    for (int ranks : {1, 2, 3, 5}) {
        const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, ranks);
        ASSERT_EQ(p.num_ranks, ranks);
        ASSERT_EQ(static_cast<int>(p.elements.size()), ranks);
        std::vector<int> seen(static_cast<std::size_t>(nt), 0);
        std::size_t smallest = SIZE_MAX, largest = 0;
        for (int r = 0; r < ranks; ++r) {
            const std::vector<int>& mine = p.elements[static_cast<std::size_t>(r)];
            EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
            smallest = std::min(smallest, mine.size());
            largest = std::max(largest, mine.size());
            for (int e : mine) {
                ++seen[static_cast<std::size_t>(e)];
                EXPECT_EQ(p.rank_of_element[static_cast<std::size_t>(e)], r);
            }
        }
        EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; })) << ranks << " ranks";
        EXPECT_LE(largest - smallest, 1u) << ranks << " ranks";
    }
}

TEST(Partition, EveryFreeDofOwnedOnceInContiguousRanges)
{
    const Case c = box_case();
    const int nf = c.dofs.num_free();
    for (int ranks : {1, 2, 3, 5}) {
        const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, ranks);
        const DofOwnership own = dof_ownership(c.mesh.T, c.mesh.num_vertices(), p, c.dofs);
        ASSERT_EQ(own.ranges.size(), static_cast<std::size_t>(ranks + 1));
        EXPECT_EQ(own.ranges.front(), 0);
        EXPECT_EQ(own.ranges.back(), nf);
        EXPECT_TRUE(std::is_sorted(own.ranges.begin(), own.ranges.end()));
        // global_of_dof numbers the free DOFs 0..nf−1 (the fixed −1), and dof_of_global is its
        // inverse.
        std::vector<int> sorted;
        for (int k = 0; k < nf; ++k) sorted.push_back(own.global_of_dof[static_cast<std::size_t>(c.dofs.full_index(k))]);
        std::sort(sorted.begin(), sorted.end());
        for (int k = 0; k < nf; ++k) {
            ASSERT_EQ(sorted[static_cast<std::size_t>(k)], k);
            const int i = c.dofs.full_index(k);
            EXPECT_EQ(own.dof_of_global[static_cast<std::size_t>(own.global_of_dof[static_cast<std::size_t>(i)])], i);
        }
        for (int i = 0; i < c.dofs.num_full(); ++i)
            if (c.dofs.is_fixed(i)) {
                EXPECT_EQ(own.global_of_dof[static_cast<std::size_t>(i)], -1);
            }
        for (int k = 0; k < nf; ++k) {
            // The range holding a DOF is its vertex owner's, and that owner has an element on it.
            const int v = c.dofs.full_index(k) / 3;
            const int owner = own.owner_of_vertex[static_cast<std::size_t>(v)];
            const int g = own.global_of_dof[static_cast<std::size_t>(c.dofs.full_index(k))];
            EXPECT_GE(g, own.ranges[static_cast<std::size_t>(owner)]);
            EXPECT_LT(g, own.ranges[static_cast<std::size_t>(owner + 1)]);
            const std::vector<int>& verts = own.vertices[static_cast<std::size_t>(owner)];
            EXPECT_TRUE(std::binary_search(verts.begin(), verts.end(), v));
        }
    }
}

TEST(Partition, GhostsAreTheDofsOfOwnElementsOwnedElsewhere)
{
    const Case c = box_case();
    const int ranks = 3;
    const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, ranks);
    const DofOwnership own = dof_ownership(c.mesh.T, c.mesh.num_vertices(), p, c.dofs);
    int total_ghosts = 0;
    for (int r = 0; r < ranks; ++r) {
        // Brute force from the definition.
        std::set<int> expected;
        std::set<int> vertices;
        for (int e : p.elements[static_cast<std::size_t>(r)])
            for (int a = 0; a < 4; ++a) {
                const int v = c.mesh.T(e, a);
                vertices.insert(v);
                // The owner is the lowest rank with an element on the vertex.
                int lowest = ranks;
                for (int f = 0; f < c.mesh.num_tets(); ++f)
                    for (int b = 0; b < 4; ++b)
                        if (c.mesh.T(f, b) == v) lowest = std::min(lowest, p.rank_of_element[static_cast<std::size_t>(f)]);
                ASSERT_EQ(own.owner_of_vertex[static_cast<std::size_t>(v)], lowest);
                if (lowest == r) continue;
                for (int d = 0; d < 3; ++d) {
                    const int k = c.dofs.free_index(3 * v + d);
                    if (k >= 0) expected.insert(own.global_of_dof[static_cast<std::size_t>(c.dofs.full_index(k))]);
                }
            }
        const std::vector<int>& ghosts = own.ghosts[static_cast<std::size_t>(r)];
        EXPECT_EQ(std::vector<int>(expected.begin(), expected.end()), ghosts) << "rank " << r;
        EXPECT_EQ(std::vector<int>(vertices.begin(), vertices.end()), own.vertices[static_cast<std::size_t>(r)]);
        for (int g : ghosts) {
            EXPECT_FALSE(g >= own.ranges[static_cast<std::size_t>(r)] && g < own.ranges[static_cast<std::size_t>(r + 1)]);
        }
        total_ghosts += static_cast<int>(ghosts.size());
    }
    EXPECT_EQ(own.ghosts[0].size(), 0u) << "rank 0 owns every vertex it touches";
    EXPECT_GT(total_ghosts, 0);
}

// The ranks' Hessian shares: each rank its own elements, each vertex block with exactly one
// rank, the vertex's owner, which has an element on it (so its share pattern holds the block).
TEST(Partition, HessianSharesSplitTheElementsAndGiveEachVertexBlockToItsOwner)
{
    const Case c = box_case();
    const int ranks = 3;
    const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, ranks);
    const DofOwnership own = dof_ownership(c.mesh.T, c.mesh.num_vertices(), p, c.dofs);
    std::vector<int> blocks(static_cast<std::size_t>(c.mesh.num_vertices()), 0);
    for (int r = 0; r < ranks; ++r) {
        const fem::HessianShare share = hessian_share(p, own, r);
        EXPECT_EQ(share.elements, p.elements[static_cast<std::size_t>(r)]);
        ASSERT_EQ(share.vertex_blocks.size(), static_cast<std::size_t>(c.mesh.num_vertices()));
        for (int v = 0; v < c.mesh.num_vertices(); ++v) {
            if (!share.vertex_blocks[static_cast<std::size_t>(v)]) continue;
            ++blocks[static_cast<std::size_t>(v)];
            const std::vector<int>& mine = own.vertices[static_cast<std::size_t>(r)];
            EXPECT_TRUE(std::binary_search(mine.begin(), mine.end(), v)) << "vertex " << v << ", rank " << r;
        }
    }
    for (int v = 0; v < c.mesh.num_vertices(); ++v) EXPECT_EQ(blocks[static_cast<std::size_t>(v)], 1) << "vertex " << v;
    EXPECT_THROW(hessian_share(p, own, ranks), std::out_of_range);
}

TEST(Partition, TwoPiecesOfABeamMeetInAFewCrossSections)
{
    // A 40-cell beam cut in two is cut across its length: the pieces share a cross section or
    // two of vertices, not a plane along the beam (41 × 3 vertices) or a scattered set.
    const mesh::TetMesh beam = mesh::box_mesh(Vec3(0, 0, 0), Vec3(4, 0.1, 0.1), Vec3i(40, 2, 2));
    const fem::DofMap dofs(std::vector<bool>(static_cast<std::size_t>(3 * beam.num_vertices()), false));
    const ElementPartition p = partition_elements(beam.X, beam.T, 2);
    const DofOwnership own = dof_ownership(beam.T, beam.num_vertices(), p, dofs);
    const int cross_section_dofs = 3 * 3 * 3;
    EXPECT_GT(own.ghosts[1].size(), 0u);
    EXPECT_LE(own.ghosts[1].size(), static_cast<std::size_t>(4 * cross_section_dofs));
}

// A vertex of no element (a spare node of a mesh file) is rank 0's and one of its vertices, so
// that a vertex term's gradient there (gravity, a spring) is summed; the others' are unchanged.
TEST(Partition, AVertexOfNoElementIsTheFirstRanksToSum)
{
    const Case c = box_case();
    const int nv = c.mesh.num_vertices(), ranks = 3;
    std::vector<bool> fixed(static_cast<std::size_t>(3 * (nv + 1)), false);
    for (int k = 0; k < 3 * nv; ++k) fixed[static_cast<std::size_t>(k)] = c.dofs.free_index(k) < 0;
    const fem::DofMap dofs(fixed);
    const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, ranks);
    const DofOwnership without = dof_ownership(c.mesh.T, nv, p, c.dofs);
    const DofOwnership with = dof_ownership(c.mesh.T, nv + 1, p, dofs);
    EXPECT_EQ(with.owner_of_vertex.back(), 0);
    std::vector<int> first = without.vertices[0];
    first.push_back(nv);
    EXPECT_EQ(with.vertices[0], first);
    for (int r = 1; r < ranks; ++r) {
        EXPECT_EQ(with.vertices[static_cast<std::size_t>(r)], without.vertices[static_cast<std::size_t>(r)]);
        // The same ghosts; those of ranks after rank 0 numbered after its three more DOFs.
        std::vector<int> shifted = without.ghosts[static_cast<std::size_t>(r)];
        for (int& g : shifted) g += g >= without.ranges[1] ? 3 : 0;
        EXPECT_EQ(with.ghosts[static_cast<std::size_t>(r)], shifted);
    }
    for (int d = 0; d < 3; ++d) EXPECT_LT(with.global_of_dof[static_cast<std::size_t>(3 * nv + d)], with.ranges[1]);
}

// A rank's DOF map frees its elements' vertices alone; its numbering maps those to the body's
// distributed numbering, and each row it owns back, with the length of what it holds.
TEST(Partition, ARanksNumberingMapsTheDofsItHoldsToTheBodysNumbering)
{
    const Case c = box_case();
    const int ranks = 3;
    const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, ranks);
    const DofOwnership own = dof_ownership(c.mesh.T, c.mesh.num_vertices(), p, c.dofs);
    const auto held_dofs = [&](int r) {
        std::vector<bool> fixed(static_cast<std::size_t>(c.dofs.num_full()), true);
        for (int v : own.vertices[static_cast<std::size_t>(r)])
            for (int d = 0; d < 3; ++d) fixed[static_cast<std::size_t>(3 * v + d)] = c.dofs.is_fixed(3 * v + d);
        return fem::DofMap(fixed);
    };
    bool whole_vertices = true;
    for (int v = 0; v < c.mesh.num_vertices(); ++v) {
        const int free = !c.dofs.is_fixed(3 * v) + !c.dofs.is_fixed(3 * v + 1) + !c.dofs.is_fixed(3 * v + 2);
        whole_vertices = whole_vertices && (free == 0 || free == 3);
    }
    for (int r = 0; r < ranks; ++r) {
        const fem::DofMap dofs = held_dofs(r);
        const RankNumbering n = rank_numbering(own, dofs, r);
        EXPECT_EQ(n.begin, own.ranges[static_cast<std::size_t>(r)]);
        EXPECT_EQ(n.end, own.ranges[static_cast<std::size_t>(r + 1)]);
        EXPECT_EQ(n.size, c.dofs.num_free());
        EXPECT_EQ(n.whole_vertices, whole_vertices) << "judged on the body, not on what the rank holds";
        // Owned and ghost DOFs, fewer than the body's.
        ASSERT_EQ(static_cast<std::size_t>(dofs.num_free()),
                  static_cast<std::size_t>(n.end - n.begin) + own.ghosts[static_cast<std::size_t>(r)].size());
        EXPECT_LT(dofs.num_free(), c.dofs.num_free());
        ASSERT_EQ(n.global_of_free.size(), static_cast<std::size_t>(dofs.num_free()));
        for (int k = 0; k < dofs.num_free(); ++k)
            EXPECT_EQ(n.global_of_free[static_cast<std::size_t>(k)],
                      own.global_of_dof[static_cast<std::size_t>(dofs.full_index(k))]);
        ASSERT_EQ(n.free_of_owned.size(), static_cast<std::size_t>(n.end - n.begin));
        for (int g = n.begin; g < n.end; ++g)
            EXPECT_EQ(dofs.full_index(n.free_of_owned[static_cast<std::size_t>(g - n.begin)]),
                      own.dof_of_global[static_cast<std::size_t>(g)]);
    }
    // Another rank's DOF map leaves some of rank 1's rows out; the whole body's frees DOFs that
    // are fixed nowhere else but has them all, so it is a valid (whole-length) numbering.
    EXPECT_THROW(rank_numbering(own, held_dofs(0), 1), Error);
    EXPECT_EQ(rank_numbering(own, c.dofs, 1).global_of_free.size(), static_cast<std::size_t>(c.dofs.num_free()));
    // A DOF map that frees a DOF the body fixes.
    const fem::DofMap all_free(std::vector<bool>(static_cast<std::size_t>(c.dofs.num_full()), false));
    ASSERT_LT(c.dofs.num_free(), all_free.num_free()) << "the case fixes some DOFs";
    EXPECT_THROW(rank_numbering(own, all_free, 0), Error);
}

TEST(Partition, RejectsBadArguments)
{
    const Case c = box_case();
    EXPECT_THROW(partition_elements(c.mesh.X, c.mesh.T, 0), Error);
    const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, 2);
    EXPECT_THROW(dof_ownership(c.mesh.T, c.mesh.num_vertices() + 1, p, c.dofs), Error);
}

}  // namespace
}  // namespace sinew::distributed
