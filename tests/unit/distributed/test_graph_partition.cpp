// The graph partitioners, PETSc's (PT-Scotch) and METIS: the dual graph and edge cut against
// brute force, the partition and ownership invariants of the coordinate bisection also for
// graph parts, their balance, their interface against RCB's on a real mesh, and two-rank runs
// with them against the serial run.

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <set>

#include <fmt/format.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <sinew/common/error.hpp>
#include <sinew/distributed/graph_partition.hpp>
#include <sinew/mesh/box_mesh.hpp>
#include <sinew/mesh/read_mesh.hpp>
#include <sinew/mesh/read_vtk.hpp>
#include <sinew/scene/json_reader.hpp>

#include "support/paths.hpp"
#include "support/run_process.hpp"
#include "unit/distributed/mpirun.hpp"
#include "unit/distributed/partition_case.hpp"

namespace sinew::distributed {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

/// One PETSc for every test of this file that runs in this process (PETSc starts once per
/// process; MPI cannot restart after it finalizes).
const Session& session()
{
    setenv("OMPI_MCA_btl", "self,vader", 0);  // singleton MPI: loopback only
    static const Session s("", "");
    return s;
}

using testing::box_case;
using Case = testing::PartitionCase;

int shared_vertices(const Tets& T, int e, int f)
{
    int shared = 0;
    for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) shared += T(e, a) == T(f, b);
    return shared;
}

/// Σ over ranks of the ghost DOFs: the interface each Newton solve exchanges.
long total_ghosts(const DofOwnership& own)
{
    long total = 0;
    for (const std::vector<int>& g : own.ghosts) total += static_cast<long>(g.size());
    return total;
}

TEST(ElementGraph, NeighboursAreTheTetsSharingAFace)
{
    const Case c = box_case();
    const ElementGraph graph = element_graph(c.mesh.T);
    const int nt = c.mesh.num_tets();
    ASSERT_EQ(graph.offsets.size(), static_cast<std::size_t>(nt + 1));
    long edges = 0;
    for (int e = 0; e < nt; ++e) {
        std::vector<int> expected;
        for (int f = 0; f < nt; ++f)
            if (f != e && shared_vertices(c.mesh.T, e, f) == 3) expected.push_back(f);
        const std::vector<int> neighbours(graph.neighbours.begin() + graph.offsets[static_cast<std::size_t>(e)],
                                          graph.neighbours.begin() + graph.offsets[static_cast<std::size_t>(e + 1)]);
        EXPECT_EQ(neighbours, expected) << "element " << e;
        edges += static_cast<long>(expected.size());
    }
    EXPECT_GT(edges, 0);

    // The cut of a partition: the face-sharing pairs on different ranks.
    const ElementPartition p = partition_elements(c.mesh.X, c.mesh.T, 3);
    long cut = 0;
    for (int e = 0; e < nt; ++e)
        for (int f = e + 1; f < nt; ++f)
            cut += shared_vertices(c.mesh.T, e, f) == 3 &&
                   p.rank_of_element[static_cast<std::size_t>(e)] != p.rank_of_element[static_cast<std::size_t>(f)];
    EXPECT_GT(cut, 0);
    EXPECT_EQ(edge_cut(graph, p), cut);
    EXPECT_EQ(edge_cut(graph, partition_elements(c.mesh.X, c.mesh.T, 1)), 0);
}

TEST(ElementGraph, PartitionFromRanksListsEachRanksElements)
{
    const ElementPartition p = partition_from_ranks({1, 0, 1, 2}, 3);
    EXPECT_EQ(p.elements, (std::vector<std::vector<int>>{{1}, {0, 2}, {3}}));
    EXPECT_THROW(partition_from_ranks({0, 3}, 3), Error);
    EXPECT_THROW(partition_from_ranks({0, -1}, 3), Error);
}

/// Every element on exactly one of `parts` ranks, each rank's list increasing and non-empty,
/// the largest within `tolerance` of the mean (and one element).
void expect_balanced_parts(const ElementPartition& p, int nt, int parts, double tolerance)
{
    ASSERT_EQ(p.num_ranks, parts);
    ASSERT_EQ(p.elements.size(), static_cast<std::size_t>(parts));
    std::vector<int> seen(static_cast<std::size_t>(nt), 0);
    std::size_t largest = 0;
    for (int r = 0; r < parts; ++r) {
        const std::vector<int>& mine = p.elements[static_cast<std::size_t>(r)];
        EXPECT_TRUE(std::is_sorted(mine.begin(), mine.end()));
        EXPECT_FALSE(mine.empty());
        largest = std::max(largest, mine.size());
        for (int e : mine) {
            ++seen[static_cast<std::size_t>(e)];
            EXPECT_EQ(p.rank_of_element[static_cast<std::size_t>(e)], r);
        }
    }
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
    EXPECT_LE(static_cast<double>(largest), (1 + tolerance) * nt / parts + 1);
}

TEST(PetscPartition, EveryElementOnExactlyOneRankInBalancedShares)
{
    const Case c = box_case();
    const int nt = c.mesh.num_tets();
    for (int parts : {1, 2, 3, 5}) {
        SCOPED_TRACE(fmt::format("{} parts", parts));
        std::string type;
        const ElementPartition p = graph_partition(session(), c.mesh.T, parts, &type);
        if (has_ptscotch()) {
            EXPECT_EQ(type, "ptscotch");
        }
        EXPECT_FALSE(type.empty());
        // PT-Scotch's imbalance tolerance is 1 %; allow 5 % and one element.
        expect_balanced_parts(p, nt, parts, 0.05);
    }
}

TEST(MetisPartition, EveryElementOnExactlyOneRankInBalancedSharesTheSameEachTime)
{
    if (!has_metis()) GTEST_SKIP() << "this build has no METIS (Debian: libmetis-dev)";
    const Case c = box_case();
    const int nt = c.mesh.num_tets();
    for (int parts : {1, 2, 3, 5}) {
        SCOPED_TRACE(fmt::format("{} parts", parts));
        const ElementPartition p = metis_partition(session(), c.mesh.T, parts);
        // METIS's default imbalance tolerance is 3 %; allow 5 % and one element.
        expect_balanced_parts(p, nt, parts, 0.05);
        // A fixed seed: a rerun (or another run of the scene) gets the same parts.
        EXPECT_EQ(metis_partition(session(), c.mesh.T, parts).rank_of_element, p.rank_of_element);
        if (parts > 1) {
            EXPECT_GT(edge_cut(element_graph(c.mesh.T), p), 0);
        }
    }
    EXPECT_THROW(metis_partition(session(), c.mesh.T, 0), Error);
}

TEST(MetisPartition, MorePartsThanElementsLeavesSomeRanksEmpty)
{
    if (!has_metis()) GTEST_SKIP() << "this build has no METIS (Debian: libmetis-dev)";
    const mesh::TetMesh cube = mesh::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec3i(1, 1, 1));
    const ElementPartition p = metis_partition(session(), cube.T, 8);
    ASSERT_EQ(p.elements.size(), 8u);
    std::vector<int> seen(static_cast<std::size_t>(cube.num_tets()), 0);
    for (const std::vector<int>& mine : p.elements)
        for (int e : mine) ++seen[static_cast<std::size_t>(e)];
    EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }));
}

TEST(PetscPartition, OwnershipRulesAndGhostsAsForCoordinateBisection)
{
    const Case c = box_case();
    const int nf = c.dofs.num_free();
    const int parts = 3;
    const ElementPartition p = graph_partition(session(), c.mesh.T, parts);
    const DofOwnership own = dof_ownership(c.mesh.T, c.mesh.num_vertices(), p, c.dofs);
    ASSERT_EQ(own.ranges.size(), static_cast<std::size_t>(parts + 1));
    EXPECT_EQ(own.ranges.front(), 0);
    EXPECT_EQ(own.ranges.back(), nf);
    EXPECT_TRUE(std::is_sorted(own.ranges.begin(), own.ranges.end()));
    std::vector<int> sorted;
    for (int k = 0; k < nf; ++k) sorted.push_back(own.global_of_dof[static_cast<std::size_t>(c.dofs.full_index(k))]);
    std::sort(sorted.begin(), sorted.end());
    for (int k = 0; k < nf; ++k) {
        ASSERT_EQ(sorted[static_cast<std::size_t>(k)], k) << "owned once";
        const int i = c.dofs.full_index(k);
        EXPECT_EQ(own.dof_of_global[static_cast<std::size_t>(own.global_of_dof[static_cast<std::size_t>(i)])], i);
    }
    for (int i = 0; i < c.dofs.num_full(); ++i)
        if (c.dofs.is_fixed(i)) {
            EXPECT_EQ(own.global_of_dof[static_cast<std::size_t>(i)], -1);
        }
    for (int r = 0; r < parts; ++r) {
        // Brute force from the definition: the owner is the lowest rank with an element on a
        // vertex; a rank's ghosts are the free DOFs of its elements owned elsewhere.
        std::set<int> expected;
        for (int e : p.elements[static_cast<std::size_t>(r)])
            for (int a = 0; a < 4; ++a) {
                const int v = c.mesh.T(e, a);
                int lowest = parts;
                for (int f = 0; f < c.mesh.num_tets(); ++f)
                    for (int b = 0; b < 4; ++b)
                        if (c.mesh.T(f, b) == v) lowest = std::min(lowest, p.rank_of_element[static_cast<std::size_t>(f)]);
                ASSERT_EQ(own.owner_of_vertex[static_cast<std::size_t>(v)], lowest);
                const int g_begin = own.ranges[static_cast<std::size_t>(lowest)];
                const int g_end = own.ranges[static_cast<std::size_t>(lowest + 1)];
                for (int d = 0; d < 3; ++d) {
                    const int k = c.dofs.free_index(3 * v + d);
                    if (k < 0) continue;
                    const int g = own.global_of_dof[static_cast<std::size_t>(c.dofs.full_index(k))];
                    EXPECT_TRUE(g >= g_begin && g < g_end) << "a DOF in its owner's range";
                    if (lowest != r) expected.insert(g);
                }
            }
        EXPECT_EQ(std::vector<int>(expected.begin(), expected.end()), own.ghosts[static_cast<std::size_t>(r)])
            << "rank " << r;
    }
    EXPECT_GT(total_ghosts(own), 0);
}

/// Ghost DOFs (all vertices free) and edge cut of a partition.
struct Interface {
    long ghosts, cut;
};

Interface interface_of(const mesh::TetMesh& mesh, const ElementPartition& p)
{
    const fem::DofMap dofs(std::vector<bool>(static_cast<std::size_t>(3 * mesh.num_vertices()), false));
    return {total_ghosts(dof_ownership(mesh.T, mesh.num_vertices(), p, dofs)), edge_cut(element_graph(mesh.T), p)};
}

/// On a real mesh, in 2 and 4 parts, a graph partitioner's cut (printed with RCB's) against
/// the planes': it minimizes the cut, so it should not be much worse.
void expect_cut_no_worse_than_rcb(const mesh::TetMesh& mesh, const char* name,
                                  const std::function<ElementPartition(const Tets&, int)>& partition)
{
    for (int parts : {2, 4}) {
        const Interface rcb = interface_of(mesh, partition_elements(mesh.X, mesh.T, parts));
        const Interface graph = interface_of(mesh, partition(mesh.T, parts));
        std::printf("%d tets, %d parts: ghost DOFs RCB %ld, %s %ld; faces cut RCB %ld, %s %ld\n", mesh.num_tets(),
                    parts, rcb.ghosts, name, graph.ghosts, rcb.cut, name, graph.cut);
        EXPECT_LE(graph.cut, 1.25 * static_cast<double>(rcb.cut)) << parts << " parts";
        EXPECT_GT(graph.cut, 0);
    }
}

TEST(PetscPartition, InterfaceOfARealMeshAgainstCoordinateBisection)
{
    SINEW_REQUIRE_SHARED_MESH(path, "polyfem_bunny.msh");
    expect_cut_no_worse_than_rcb(mesh::read_mesh(path), "PT-Scotch",
                                 [](const Tets& T, int parts) { return graph_partition(session(), T, parts); });
}

TEST(MetisPartition, InterfaceOfARealMeshAgainstCoordinateBisection)
{
    if (!has_metis()) GTEST_SKIP() << "this build has no METIS (Debian: libmetis-dev)";
    SINEW_REQUIRE_SHARED_MESH(path, "polyfem_bunny.msh");
    expect_cut_no_worse_than_rcb(mesh::read_mesh(path), "METIS",
                                 [](const Tets& T, int parts) { return metis_partition(session(), T, parts); });
}

/// The distributed cantilever with `partitioner`, written into `tmp` (the scene's path), after
/// its serial run into tmp/serial.
fs::path cantilever_partitioned_by(const std::string& partitioner, const fs::path& tmp)
{
    const fs::path cantilever = testing::test_data("distributed/cantilever.json");
    nlohmann::json scene_json = scene::read_json_file(cantilever);
    scene_json["solver"]["partitioner"] = partitioner;
    const fs::path scene = tmp / (partitioner + ".json");
    std::ofstream(scene) << scene_json.dump(2);
    const testing::ProcessResult serial =
        testing::run_sinew({"run", cantilever.string(), "-o", (tmp / "serial").string(), "--threads", "1"});
    EXPECT_EQ(serial.exit_code, 0) << serial.describe();
    return scene;
}

TEST(PetscPartition, TwoRanksUnderMpirunMatchTheSerialRun)
{
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_petsc_partitioner");
    const fs::path scene = cantilever_partitioned_by("petsc", tmp);
    auto mpirun = [&](const std::vector<std::string>& extra) {
        std::vector<std::string> arguments = {"run", scene.string()};
        arguments.insert(arguments.end(), extra.begin(), extra.end());
        return testing::run_sinew_on_ranks(2, arguments, std::chrono::seconds(60));
    };
    const testing::ProcessResult mpi = mpirun({"-o", (tmp / "mpi").string()});
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    const std::string log = mpi.err + mpi.out;
    EXPECT_THAT(log, HasSubstr("partitioned 288 elements into 2 parts with PETSc's MatPartitioning (")) << log;
    if (has_ptscotch()) {
        EXPECT_THAT(log, HasSubstr("(ptscotch)")) << log;
    }
    const Points x_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu").X;
    const Points x_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu").X;
    ASSERT_EQ(x_mpi.rows(), x_serial.rows());
    EXPECT_LT((x_serial - x_mpi).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_EQ(mesh::read_vtu(tmp / "serial" / "frame_00005.vtu").T, mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu").T);
    // The same Newton iterations per step (stats.csv's "iterations" column).
    EXPECT_EQ(nlohmann::json::parse(std::ifstream(tmp / "mpi" / "summary.json"))["mean_iterations"],
              nlohmann::json::parse(std::ifstream(tmp / "serial" / "summary.json"))["mean_iterations"]);

    // PETSc's own option picks another MatPartitioning type.
    const testing::ProcessResult current =
        mpirun({"-o", (tmp / "current").string(), "--steps", "1", "--petsc-options", "-mat_partitioning_type current"});
    EXPECT_EQ(current.exit_code, 0) << current.describe();
    EXPECT_THAT(current.err + current.out, HasSubstr("MatPartitioning (current)")) << current.describe();
}

TEST(MetisPartition, TwoRanksUnderMpirunMatchTheSerialRun)
{
    if (!has_metis()) GTEST_SKIP() << "this build has no METIS (Debian: libmetis-dev)";
    SINEW_REQUIRE_CLI();
    const fs::path tmp = testing::temp_dir("distributed_metis_partitioner");
    const fs::path scene = cantilever_partitioned_by("metis", tmp);
    const testing::ProcessResult mpi = testing::run_sinew_on_ranks(
        2, {"run", scene.string(), "-o", (tmp / "mpi").string()}, std::chrono::seconds(60));
    ASSERT_EQ(mpi.exit_code, 0) << mpi.describe();
    EXPECT_THAT(mpi.err + mpi.out, HasSubstr("partitioned 288 elements into 2 parts with METIS: ")) << mpi.describe();
    const mesh::TetMesh frame_serial = mesh::read_vtu(tmp / "serial" / "frame_00005.vtu");
    const mesh::TetMesh frame_mpi = mesh::read_vtu(tmp / "mpi" / "frame_00005.vtu");
    ASSERT_EQ(frame_mpi.X.rows(), frame_serial.X.rows());
    EXPECT_LT((frame_serial.X - frame_mpi.X).cwiseAbs().maxCoeff(), testing::TWO_RANK_POSITION_TOLERANCE);
    EXPECT_GE(testing::expect_same_element_fields(frame_serial, frame_mpi), 6);
    EXPECT_EQ(nlohmann::json::parse(std::ifstream(tmp / "mpi" / "summary.json"))["mean_iterations"],
              nlohmann::json::parse(std::ifstream(tmp / "serial" / "summary.json"))["mean_iterations"]);
}

}  // namespace
}  // namespace sinew::distributed
