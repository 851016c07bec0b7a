#pragma once
/// @file
/// The sum over the ranks of 3#V vectors that each rank fills on the vertices of its own
/// elements (a gradient's element contributions). The contributions are assembled into a
/// PETSc vector distributed by vertex owner, with the rank's other vertices as ghosts: a
/// ghost's contribution travels to its owner alone (a neighbour exchange), which adds it to
/// its own. Every rank then receives the owners' sums (one all-gather of the owned blocks), so
/// it holds the whole sum, bit for bit the same everywhere (each entry was added once, on its
/// owner); or only the sums of its own vertices (add_to_own_vertices: the owners' sums sent
/// back to the ghosts, again a neighbour exchange), which is all a step objective reads. That keeps the ranks' line-search and stopping decisions identical
/// (docs/distributed.md). On one rank the sum is the rank's own vector, and nothing is built.

#include <memory>
#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>

namespace sinew::distributed {

class VertexSum {
public:
    /// @param session, ownership  outlive this (ownership.vertices: each rank's vertices;
    /// owner_of_vertex: whose sum each vertex is). Collective (creates the distributed vector).
    VertexSum(const Session& session, const DofOwnership& ownership);
    ~VertexSum();
    VertexSum(const VertexSum&) = delete;
    VertexSum& operator=(const VertexSum&) = delete;

    /// total += Σ over ranks of each rank's `local` (3#V, read on its vertices only). Collective.
    void add(const VecX& local, VecX& total) const;
    /// The same on the rank's own vertices alone (those of its elements: the owners' sums come
    /// back to the ghosts by the forward ghost update, with no all-gather); total's other
    /// entries are left as they are. Collective.
    void add_to_own_vertices(const VecX& local, VecX& total) const;

    /// What the sums cost this rank so far: calls, seconds (filling the vector, the ghosts'
    /// exchange, the owners' sums sent to every rank and added in) and doubles received (the
    /// ghost contributions to the vertices it owns, and every other rank's sums), for the rank
    /// report.
    int calls() const { return m_calls; }
    double seconds() const { return m_seconds; }
    double doubles_received() const { return m_doubles_received; }

private:
    const Session& m_session;
    const std::vector<int>& m_vertices;  // the rank's element vertices: where `local` is read
    /// For each of m_vertices, its entry (vertex) in the distributed vector's local form: the
    /// owned vertices first, in increasing index, then the ghosts.
    std::vector<int> m_local_slot;
    int m_local_size = 0;            // vertices in the local form (owned and ghosts)
    int m_num_owned = 0;             // vertices this rank owns (the local form's first)
    std::vector<int> m_owned_counts;  // per rank, 3 × the vertices it owns
    std::vector<int> m_layout_slot;  // #V: each vertex's place in the vertex-owner numbering
    double m_doubles_per_call = 0;        // add()'s
    double m_doubles_per_own_call = 0;    // add_to_own_vertices()'s: the ghost contributions, then the ghosts' sums
    struct Vectors;  // PETSc's, which the headers that include this one need not know
    std::unique_ptr<Vectors> m_petsc;
    /// The rank's contributions into the local form, each ghost's then added on its owner.
    void sum_on_owners(const VecX& local) const;
    mutable int m_calls = 0;
    mutable double m_seconds = 0;
    mutable double m_doubles_received = 0;
};

}  // namespace sinew::distributed
