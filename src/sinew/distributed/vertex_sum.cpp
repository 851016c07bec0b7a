#include <sinew/distributed/vertex_sum.hpp>

#include <algorithm>
#include <chrono>
#include <span>

#include <petscvec.h>

#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::check;

struct VertexSum::Vectors {
    Vec by_owner = nullptr;  // 3 entries per vertex, owned by the vertex's owner; ghosts
    ~Vectors() { VecDestroy(&by_owner); }
};

VertexSum::VertexSum(const Session& session, const DofOwnership& ownership)
    : m_session(session), m_vertices(ownership.vertices.at(static_cast<std::size_t>(session.rank())))
{
    if (session.size() == 1) return;
    const int rank = session.rank();
    const std::vector<int>& owner = ownership.owner_of_vertex;
    const int num_vertices = static_cast<int>(owner.size());
    // The vertex-owner numbering: rank by rank, each rank's vertices in increasing index.
    std::vector<int> owned_by(static_cast<std::size_t>(session.size()) + 1, 0);
    for (int r : owner) ++owned_by[static_cast<std::size_t>(r) + 1];
    for (std::size_t r = 1; r < owned_by.size(); ++r) owned_by[r] += owned_by[r - 1];
    m_layout_slot.resize(owner.size());
    std::vector<int> next(owned_by.begin(), owned_by.end() - 1);
    for (int v = 0; v < num_vertices; ++v) m_layout_slot[static_cast<std::size_t>(v)] = next[static_cast<std::size_t>(owner[static_cast<std::size_t>(v)])]++;
    const int first_owned = owned_by[static_cast<std::size_t>(rank)];
    const int num_owned = owned_by[static_cast<std::size_t>(rank) + 1] - first_owned;
    m_num_owned = num_owned;
    for (std::size_t r = 0; r + 1 < owned_by.size(); ++r) m_owned_counts.push_back(3 * (owned_by[r + 1] - owned_by[r]));

    std::vector<PetscInt> ghosts;
    m_local_slot.reserve(m_vertices.size());
    for (int v : m_vertices) {
        if (owner[static_cast<std::size_t>(v)] == rank) {
            m_local_slot.push_back(m_layout_slot[static_cast<std::size_t>(v)] - first_owned);
        } else {
            m_local_slot.push_back(num_owned + static_cast<int>(ghosts.size()));
            ghosts.push_back(m_layout_slot[static_cast<std::size_t>(v)]);
        }
    }
    m_local_size = num_owned + static_cast<int>(ghosts.size());
    // What reaches this rank per sum: the other ranks' contributions to the vertices it owns,
    // and every other rank's owned sums.
    int ghost_contributions = 0;
    for (std::size_t r = 0; r < ownership.vertices.size(); ++r)
        if (static_cast<int>(r) != rank)
            for (int v : ownership.vertices[r]) ghost_contributions += owner[static_cast<std::size_t>(v)] == rank;
    m_doubles_per_call = 3.0 * (ghost_contributions + num_vertices - num_owned);
    m_doubles_per_own_call = 3.0 * (ghost_contributions + static_cast<double>(ghosts.size()));

    m_petsc = std::make_unique<Vectors>();
    check(VecCreateGhostBlock(PETSC_COMM_WORLD, 3, 3 * num_owned, 3 * num_vertices, static_cast<PetscInt>(ghosts.size()),
                              ghosts.data(), &m_petsc->by_owner),
          "VecCreateGhostBlock of the vertex sums");
}

VertexSum::~VertexSum() = default;

void VertexSum::sum_on_owners(const VecX& local) const
{
    // The rank's contributions into the local form (its owned vertices, then its ghosts); an
    // owned vertex in none of its elements (one in no element at all) contributes nothing.
    Vec local_form = nullptr;
    check(VecGhostGetLocalForm(m_petsc->by_owner, &local_form), "VecGhostGetLocalForm");
    PetscScalar* entries = nullptr;
    check(VecGetArray(local_form, &entries), "VecGetArray");
    std::fill(entries, entries + 3 * static_cast<std::ptrdiff_t>(m_local_size), 0.0);
    for (std::size_t i = 0; i < m_vertices.size(); ++i)
        for (int c = 0; c < 3; ++c) entries[3 * m_local_slot[i] + c] = local[3 * m_vertices[i] + c];
    check(VecRestoreArray(local_form, &entries), "VecRestoreArray");
    check(VecGhostRestoreLocalForm(m_petsc->by_owner, &local_form), "VecGhostRestoreLocalForm");
    check(VecGhostUpdateBegin(m_petsc->by_owner, ADD_VALUES, SCATTER_REVERSE), "VecGhostUpdateBegin");
    check(VecGhostUpdateEnd(m_petsc->by_owner, ADD_VALUES, SCATTER_REVERSE), "VecGhostUpdateEnd");
}

void VertexSum::add(const VecX& local, VecX& total) const
{
    const auto start = std::chrono::steady_clock::now();
    ++m_calls;
    if (!m_petsc) {  // one rank: its contributions are the sum
        for (int v : m_vertices)
            for (int c = 0; c < 3; ++c) total[3 * v + c] += local[3 * v + c];
        m_seconds += detail::seconds_since(start);
        return;
    }
    // Each ghost's contribution added on its owner, then every owner's sums to every rank.
    sum_on_owners(local);
    const PetscScalar* owned = nullptr;
    check(VecGetArrayRead(m_petsc->by_owner, &owned), "VecGetArrayRead");
    const std::vector<double> sums =
        m_session.gather_all(std::span<const double>(owned, 3 * static_cast<std::size_t>(m_num_owned)), m_owned_counts);
    check(VecRestoreArrayRead(m_petsc->by_owner, &owned), "VecRestoreArrayRead");
    for (std::size_t v = 0; v < m_layout_slot.size(); ++v)
        for (int c = 0; c < 3; ++c) total[3 * static_cast<Eigen::Index>(v) + c] += sums[3 * static_cast<std::size_t>(m_layout_slot[v]) + c];
    m_seconds += detail::seconds_since(start);
    m_doubles_received += m_doubles_per_call;
}

void VertexSum::add_to_own_vertices(const VecX& local, VecX& total) const
{
    const auto start = std::chrono::steady_clock::now();
    ++m_calls;
    if (!m_petsc) {
        for (int v : m_vertices)
            for (int c = 0; c < 3; ++c) total[3 * v + c] += local[3 * v + c];
        m_seconds += detail::seconds_since(start);
        return;
    }
    // Each ghost's contribution added on its owner, then the owners' sums to their ghosts.
    sum_on_owners(local);
    check(VecGhostUpdateBegin(m_petsc->by_owner, INSERT_VALUES, SCATTER_FORWARD), "VecGhostUpdateBegin");
    check(VecGhostUpdateEnd(m_petsc->by_owner, INSERT_VALUES, SCATTER_FORWARD), "VecGhostUpdateEnd");
    Vec local_form = nullptr;
    check(VecGhostGetLocalForm(m_petsc->by_owner, &local_form), "VecGhostGetLocalForm");
    const PetscScalar* entries = nullptr;
    check(VecGetArrayRead(local_form, &entries), "VecGetArrayRead");
    for (std::size_t i = 0; i < m_vertices.size(); ++i)
        for (int c = 0; c < 3; ++c) total[3 * m_vertices[i] + c] += entries[3 * m_local_slot[i] + c];
    check(VecRestoreArrayRead(local_form, &entries), "VecRestoreArrayRead");
    check(VecGhostRestoreLocalForm(m_petsc->by_owner, &local_form), "VecGhostRestoreLocalForm");
    m_seconds += detail::seconds_since(start);
    m_doubles_received += m_doubles_per_own_call;
}

}  // namespace sinew::distributed
