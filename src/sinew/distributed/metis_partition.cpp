// METIS's k-way partitioning of the element graph (graph_partition.hpp).

#include <sinew/common/error.hpp>
#include <sinew/common/log.hpp>
#include <sinew/distributed/graph_partition.hpp>

#ifdef SINEW_HAVE_METIS
#include <metis.h>
#endif

namespace sinew::distributed {

bool has_metis()
{
#ifdef SINEW_HAVE_METIS
    return true;
#else
    return false;
#endif
}

namespace {

#ifdef SINEW_HAVE_METIS
const char* metis_error(int status)
{
    switch (status) {
    case METIS_ERROR_INPUT: return "METIS_ERROR_INPUT (an input error)";
    case METIS_ERROR_MEMORY: return "METIS_ERROR_MEMORY (out of memory)";
    default: return "METIS_ERROR";
    }
}
#endif

/// Rank 0's part: the graph and METIS's answer, element by element, and the shared faces cut.
std::vector<int> metis_parts(const Tets& T, int num_parts, long& faces_cut)
{
#ifndef SINEW_HAVE_METIS
    (void)T, (void)num_parts, (void)faces_cut;
    fail("the partitioner \"metis\" needs METIS, which this build lacks (Debian: libmetis-dev, then rebuild)");
#else
    faces_cut = 0;
    std::vector<int> rank_of_element(static_cast<std::size_t>(T.rows()), 0);
    if (num_parts == 1 || T.rows() == 0) return rank_of_element;
    const ElementGraph graph = element_graph(T);
    std::vector<idx_t> offsets(graph.offsets.begin(), graph.offsets.end());
    std::vector<idx_t> neighbours(graph.neighbours.begin(), graph.neighbours.end());
    if (neighbours.empty()) neighbours.push_back(0);  // METIS reads the array even with no edges
    idx_t vertices = static_cast<idx_t>(T.rows());
    idx_t constraints = 1;
    idx_t parts = num_parts;
    idx_t options[METIS_NOPTIONS];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_NUMBERING] = 0;
    options[METIS_OPTION_SEED] = 1;  // the same parts on every run
    idx_t cut = 0;
    std::vector<idx_t> part(static_cast<std::size_t>(vertices));
    const int status = METIS_PartGraphKway(&vertices, &constraints, offsets.data(), neighbours.data(), nullptr,
                                           nullptr, nullptr, &parts, nullptr, nullptr, options, &cut, part.data());
    if (status != METIS_OK)
        fail("METIS_PartGraphKway failed on the {} elements' graph into {} parts: {}", T.rows(), num_parts,
             metis_error(status));
    for (std::size_t e = 0; e < part.size(); ++e) rank_of_element[e] = static_cast<int>(part[e]);
    faces_cut = cut;
    return rank_of_element;
#endif
}

}  // namespace

ElementPartition metis_partition(const Session& session, const Tets& T, int num_parts)
{
    if (num_parts < 1) fail("metis_partition: num_parts must be ≥ 1, got {}", num_parts);
    std::vector<int> rank_of_element;
    long faces_cut = 0;
    session.on_first_rank([&] { rank_of_element = metis_parts(T, num_parts, faces_cut); });
    rank_of_element.resize(static_cast<std::size_t>(T.rows()));
    session.broadcast(rank_of_element.data(), rank_of_element.size() * sizeof(int));
    ElementPartition partition = partition_from_ranks(std::move(rank_of_element), num_parts);
    if (session.rank() == 0)
        info("partitioned {} elements into {} parts with METIS: {} shared faces cut", T.rows(), num_parts, faces_cut);
    return partition;
}

}  // namespace sinew::distributed
