#include <sinew/distributed/partition.hpp>

#include <algorithm>
#include <limits>

#include <sinew/common/error.hpp>

namespace sinew::distributed {

namespace {

/// Splits elements[begin, end) among ranks [first_rank, first_rank + ranks).
void bisect(const std::vector<Vec3>& centroid, std::vector<int>& elements, long begin, long end, int first_rank,
            int ranks, ElementPartition& partition)
{
    if (ranks == 1) {
        std::vector<int>& mine = partition.elements[static_cast<std::size_t>(first_rank)];
        mine.assign(elements.begin() + begin, elements.begin() + end);
        std::sort(mine.begin(), mine.end());
        for (int e : mine) partition.rank_of_element[static_cast<std::size_t>(e)] = first_rank;
        return;
    }
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (long i = begin; i < end; ++i) {
        lo = lo.cwiseMin(centroid[static_cast<std::size_t>(elements[static_cast<std::size_t>(i)])]);
        hi = hi.cwiseMax(centroid[static_cast<std::size_t>(elements[static_cast<std::size_t>(i)])]);
    }
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    const int left_ranks = ranks / 2;
    // Element counts stay proportional to rank counts: shares differ by at most one overall.
    const long total = end - begin;
    const long middle = begin + total * left_ranks / ranks;
    std::nth_element(elements.begin() + begin, elements.begin() + middle, elements.begin() + end, [&](int a, int b) {
        const double ca = centroid[static_cast<std::size_t>(a)][axis];
        const double cb = centroid[static_cast<std::size_t>(b)][axis];
        return ca < cb || (ca == cb && a < b);
    });
    bisect(centroid, elements, begin, middle, first_rank, left_ranks, partition);
    bisect(centroid, elements, middle, end, first_rank + left_ranks, ranks - left_ranks, partition);
}

}  // namespace

ElementPartition partition_elements(const Points& X, const Tets& T, int num_ranks)
{
    if (num_ranks < 1) fail("partition_elements: num_ranks must be ≥ 1, got {}", num_ranks);
    const int nt = static_cast<int>(T.rows());
    std::vector<Vec3> centroid(static_cast<std::size_t>(nt));
    for (int e = 0; e < nt; ++e) {
        Vec3 c = Vec3::Zero();
        for (int a = 0; a < 4; ++a) c += X.row(T(e, a)).transpose();
        centroid[static_cast<std::size_t>(e)] = c / 4;
    }
    std::vector<int> elements(static_cast<std::size_t>(nt));
    for (int e = 0; e < nt; ++e) elements[static_cast<std::size_t>(e)] = e;
    ElementPartition partition;
    partition.num_ranks = num_ranks;
    partition.rank_of_element.assign(static_cast<std::size_t>(nt), 0);
    partition.elements.resize(static_cast<std::size_t>(num_ranks));
    bisect(centroid, elements, 0, nt, 0, num_ranks, partition);
    return partition;
}

DofOwnership dof_ownership(const Tets& T, int num_vertices, const ElementPartition& partition,
                           const fem::DofMap& dofs)
{
    if (dofs.num_full() != 3 * num_vertices)
        fail("dof_ownership: the DOF map has {} DOFs, the mesh 3×{} vertices", dofs.num_full(), num_vertices);
    const int P = partition.num_ranks;
    DofOwnership own;
    own.owner_of_vertex.assign(static_cast<std::size_t>(num_vertices), P);
    own.vertices.resize(static_cast<std::size_t>(P));
    std::vector<char> touched(static_cast<std::size_t>(num_vertices));
    for (int r = 0; r < P; ++r) {
        std::fill(touched.begin(), touched.end(), 0);
        for (int e : partition.elements[static_cast<std::size_t>(r)])
            for (int a = 0; a < 4; ++a) touched[static_cast<std::size_t>(T(e, a))] = 1;
        std::vector<int>& verts = own.vertices[static_cast<std::size_t>(r)];
        for (int v = 0; v < num_vertices; ++v) {
            if (!touched[static_cast<std::size_t>(v)]) continue;
            verts.push_back(v);
            int& owner = own.owner_of_vertex[static_cast<std::size_t>(v)];
            owner = std::min(owner, r);
        }
    }
    // A vertex of no element (a mesh file's spare node) is rank 0's, and one of its vertices, so
    // that the vertex terms' gradients there (gravity, a spring) reach the sums (VertexSum).
    // Rank 0 owns every vertex of its elements (the lowest rank), so its vertices are then
    // those it owns.
    bool spare = false;
    for (int& owner : own.owner_of_vertex)
        if (owner == P) owner = 0, spare = true;
    if (spare && P > 0) {
        std::vector<int>& first = own.vertices.front();
        first.clear();
        for (int v = 0; v < num_vertices; ++v)
            if (own.owner_of_vertex[static_cast<std::size_t>(v)] == 0) first.push_back(v);
    }

    // Rank by rank, the owned vertices in increasing index: contiguous ranges.
    const int nf = dofs.num_free();
    own.global_of_dof.assign(static_cast<std::size_t>(dofs.num_full()), -1);
    own.dof_of_global.assign(static_cast<std::size_t>(nf), -1);
    own.ranges.assign(static_cast<std::size_t>(P + 1), 0);
    int next = 0;
    for (int r = 0; r < P; ++r) {
        own.ranges[static_cast<std::size_t>(r)] = next;
        for (int v = 0; v < num_vertices; ++v) {
            if (own.owner_of_vertex[static_cast<std::size_t>(v)] != r) continue;
            for (int c = 0; c < 3; ++c) {
                const int i = 3 * v + c;
                if (dofs.is_fixed(i)) continue;
                own.global_of_dof[static_cast<std::size_t>(i)] = next;
                own.dof_of_global[static_cast<std::size_t>(next)] = i;
                ++next;
            }
        }
    }
    own.ranges[static_cast<std::size_t>(P)] = next;

    own.ghosts.resize(static_cast<std::size_t>(P));
    for (int r = 0; r < P; ++r) {
        std::vector<int>& ghosts = own.ghosts[static_cast<std::size_t>(r)];
        for (int v : own.vertices[static_cast<std::size_t>(r)]) {
            if (own.owner_of_vertex[static_cast<std::size_t>(v)] == r) continue;
            for (int c = 0; c < 3; ++c) {
                const int g = own.global_of_dof[static_cast<std::size_t>(3 * v + c)];
                if (g >= 0) ghosts.push_back(g);
            }
        }
        std::sort(ghosts.begin(), ghosts.end());
    }
    return own;
}

RankNumbering rank_numbering(const DofOwnership& ownership, const fem::DofMap& dofs, int rank)
{
    const std::vector<int>& global_of_dof = ownership.global_of_dof;
    if (dofs.num_full() != static_cast<int>(global_of_dof.size()))
        fail("rank_numbering: the DOF map has {} DOFs, the distributed numbering {}", dofs.num_full(),
             global_of_dof.size());
    RankNumbering numbering;
    numbering.begin = ownership.ranges.at(static_cast<std::size_t>(rank));
    numbering.end = ownership.ranges.at(static_cast<std::size_t>(rank + 1));
    numbering.size = ownership.ranges.back();
    for (std::size_t i = 0; i + 2 < global_of_dof.size() && numbering.whole_vertices; i += 3) {
        const int free_count = (global_of_dof[i] >= 0) + (global_of_dof[i + 1] >= 0) + (global_of_dof[i + 2] >= 0);
        numbering.whole_vertices = free_count == 0 || free_count == 3;
    }
    numbering.global_of_free.resize(static_cast<std::size_t>(dofs.num_free()));
    numbering.free_of_owned.assign(static_cast<std::size_t>(numbering.end - numbering.begin), -1);
    for (int k = 0; k < dofs.num_free(); ++k) {
        const int g = global_of_dof[static_cast<std::size_t>(dofs.full_index(k))];
        if (g < 0) fail("rank_numbering: free DOF {} of the rank's DOF map is fixed in the body's", dofs.full_index(k));
        numbering.global_of_free[static_cast<std::size_t>(k)] = g;
        if (g >= numbering.begin && g < numbering.end)
            numbering.free_of_owned[static_cast<std::size_t>(g - numbering.begin)] = k;
    }
    for (std::size_t row = 0; row < numbering.free_of_owned.size(); ++row)
        if (numbering.free_of_owned[row] < 0)
            fail("rank_numbering: DOF {} that rank {} owns is not free in its DOF map",
                 ownership.dof_of_global[static_cast<std::size_t>(numbering.begin) + row], rank);
    return numbering;
}

fem::HessianShare hessian_share(const ElementPartition& partition, const DofOwnership& ownership, int rank)
{
    fem::HessianShare share;
    share.elements = partition.elements.at(static_cast<std::size_t>(rank));
    share.vertex_blocks.resize(ownership.owner_of_vertex.size());
    for (std::size_t v = 0; v < ownership.owner_of_vertex.size(); ++v)
        share.vertex_blocks[v] = ownership.owner_of_vertex[v] == rank;
    return share;
}

}  // namespace sinew::distributed
