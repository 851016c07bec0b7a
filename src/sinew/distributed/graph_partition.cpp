#include <sinew/distributed/graph_partition.hpp>

#include <algorithm>
#include <array>

#include <petscmat.h>

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::check;

ElementGraph element_graph(const Tets& T)
{
    const int nt = static_cast<int>(T.rows());
    // Every face as its sorted vertex triple and its tet; equal triples are shared faces.
    std::vector<std::array<int, 4>> faces;
    faces.reserve(4 * static_cast<std::size_t>(nt));
    for (int e = 0; e < nt; ++e)
        for (int skip = 0; skip < 4; ++skip) {
            std::array<int, 4> f{};
            int k = 0;
            for (int a = 0; a < 4; ++a)
                if (a != skip) f[static_cast<std::size_t>(k++)] = T(e, a);
            if (f[0] < 0 || f[1] < 0 || f[2] < 0) fail("element_graph: tet {} has a negative vertex index", e);
            std::sort(f.begin(), f.begin() + 3);
            f[3] = e;
            faces.push_back(f);
        }
    std::sort(faces.begin(), faces.end());
    // Straight into CSR (no list per element, which would cost more than the graph): count
    // each element's links, place them, then sort and deduplicate each row in place.
    const auto for_each_link = [&faces](const auto& link) {
        for (std::size_t i = 0; i < faces.size();) {
            std::size_t j = i + 1;
            while (j < faces.size() && std::equal(faces[i].begin(), faces[i].begin() + 3, faces[j].begin())) ++j;
            for (std::size_t a = i; a < j; ++a)
                for (std::size_t b = i; b < j; ++b)
                    if (a != b && faces[a][3] != faces[b][3]) link(faces[a][3], faces[b][3]);
            i = j;
        }
    };
    std::vector<int> start(static_cast<std::size_t>(nt) + 1, 0);
    for_each_link([&start](int e, int) { ++start[static_cast<std::size_t>(e) + 1]; });
    for (std::size_t e = 1; e < start.size(); ++e) start[e] += start[e - 1];
    std::vector<int> links(static_cast<std::size_t>(start.back()));
    std::vector<int> next(start.begin(), start.end() - 1);
    for_each_link([&](int e, int f) { links[static_cast<std::size_t>(next[static_cast<std::size_t>(e)]++)] = f; });
    std::vector<std::array<int, 4>>().swap(faces);
    ElementGraph graph;
    graph.offsets.assign(1, 0);
    graph.offsets.reserve(static_cast<std::size_t>(nt) + 1);
    std::size_t kept = 0;
    for (int e = 0; e < nt; ++e) {
        const auto first = links.begin() + start[static_cast<std::size_t>(e)];
        const auto last = links.begin() + start[static_cast<std::size_t>(e) + 1];
        std::sort(first, last);
        const auto unique_end = std::unique(first, last);
        for (auto it = first; it != unique_end; ++it) links[kept++] = *it;
        graph.offsets.push_back(static_cast<int>(kept));
    }
    links.resize(kept);
    graph.neighbours = std::move(links);
    return graph;
}

long edge_cut(const ElementGraph& graph, const ElementPartition& partition)
{
    long cut = 0;
    const std::vector<int>& rank = partition.rank_of_element;
    for (std::size_t e = 0; e + 1 < graph.offsets.size(); ++e)
        for (int p = graph.offsets[e]; p < graph.offsets[e + 1]; ++p) {
            const auto f = static_cast<std::size_t>(graph.neighbours[static_cast<std::size_t>(p)]);
            if (e < f && rank[e] != rank[f]) ++cut;
        }
    return cut;
}

ElementPartition partition_from_ranks(std::vector<int> rank_of_element, int num_ranks)
{
    if (num_ranks < 1) fail("partition_from_ranks: num_ranks must be ≥ 1, got {}", num_ranks);
    ElementPartition partition;
    partition.num_ranks = num_ranks;
    partition.elements.resize(static_cast<std::size_t>(num_ranks));
    for (std::size_t e = 0; e < rank_of_element.size(); ++e) {
        const int r = rank_of_element[e];
        if (r < 0 || r >= num_ranks) fail("partition_from_ranks: element {} is on rank {} of {}", e, r, num_ranks);
        partition.elements[static_cast<std::size_t>(r)].push_back(static_cast<int>(e));
    }
    partition.rank_of_element = std::move(rank_of_element);
    return partition;
}

bool has_ptscotch()
{
#ifdef PETSC_HAVE_PTSCOTCH
    return true;
#else
    return false;
#endif
}

ElementPartition graph_partition(const Session& session, const Tets& T, int num_parts, std::string* type)
{
    if (num_parts < 1) fail("graph_partition: num_parts must be ≥ 1, got {}", num_parts);
    const ElementGraph graph = element_graph(T);
    const long nt = static_cast<long>(T.rows());
    // This rank's rows of the graph: a contiguous block of elements by index. The partitioner
    // only needs the graph spread somehow; where the elements end up is its answer.
    const auto begin = static_cast<PetscInt>(nt * session.rank() / session.size());
    const auto end = static_cast<PetscInt>(nt * (session.rank() + 1) / session.size());
    const auto first = static_cast<std::size_t>(graph.offsets[static_cast<std::size_t>(begin)]);
    const auto last = static_cast<std::size_t>(graph.offsets[static_cast<std::size_t>(end)]);
    // MatCreateMPIAdj takes the arrays over and frees them with PetscFree.
    PetscInt* ia = nullptr;
    PetscInt* ja = nullptr;
    check(PetscMalloc1(end - begin + 1, &ia), "PetscMalloc1");
    check(PetscMalloc1(std::max<std::size_t>(last - first, 1), &ja), "PetscMalloc1");
    for (PetscInt i = begin; i <= end; ++i)
        ia[i - begin] = static_cast<PetscInt>(static_cast<std::size_t>(graph.offsets[static_cast<std::size_t>(i)]) - first);
    for (std::size_t p = first; p < last; ++p) ja[p - first] = graph.neighbours[p];
    Mat adjacency = nullptr;
    check(MatCreateMPIAdj(PETSC_COMM_WORLD, end - begin, static_cast<PetscInt>(nt), ia, ja, nullptr, &adjacency),
          "MatCreateMPIAdj");

    MatPartitioning partitioning = nullptr;
    IS part = nullptr;
    IS all = nullptr;
    std::vector<int> rank_of_element(static_cast<std::size_t>(nt));
    const char* used = "";
    check(MatPartitioningCreate(PETSC_COMM_WORLD, &partitioning), "MatPartitioningCreate");
    check(MatPartitioningSetAdjacency(partitioning, adjacency), "MatPartitioningSetAdjacency");
    check(MatPartitioningSetNParts(partitioning, num_parts), "MatPartitioningSetNParts");
#ifdef PETSC_HAVE_PTSCOTCH
    check(MatPartitioningSetType(partitioning, MATPARTITIONINGPTSCOTCH), "MatPartitioningSetType");
#endif
    check(MatPartitioningSetFromOptions(partitioning), "MatPartitioningSetFromOptions (-mat_partitioning_type)");
    check(MatPartitioningGetType(partitioning, &used), "MatPartitioningGetType");
    const std::string used_type = used != nullptr ? used : "";
    check(MatPartitioningApply(partitioning, &part), "MatPartitioningApply");
    check(ISAllGather(part, &all), "ISAllGather");
    PetscInt n = 0;
    const PetscInt* indices = nullptr;
    check(ISGetLocalSize(all, &n), "ISGetLocalSize");
    if (n != static_cast<PetscInt>(nt)) fail("MatPartitioningApply ({}): {} parts for {} elements", used_type, n, nt);
    check(ISGetIndices(all, &indices), "ISGetIndices");
    for (PetscInt e = 0; e < n; ++e) rank_of_element[static_cast<std::size_t>(e)] = static_cast<int>(indices[e]);
    check(ISRestoreIndices(all, &indices), "ISRestoreIndices");
    ISDestroy(&all);
    ISDestroy(&part);
    MatPartitioningDestroy(&partitioning);
    MatDestroy(&adjacency);

    ElementPartition partition = partition_from_ranks(std::move(rank_of_element), num_parts);
    if (type != nullptr) *type = used_type;
    if (session.rank() == 0)
        info("partitioned {} elements into {} parts with PETSc's MatPartitioning ({}): {} shared faces cut", nt,
             num_parts, used_type, edge_cut(graph, partition));
    return partition;
}

}  // namespace sinew::distributed
