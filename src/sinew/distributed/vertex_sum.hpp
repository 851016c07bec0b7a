#pragma once
/// @file
/// The sum over the ranks of 3#V vectors that each rank fills on the vertices of its own
/// elements (a gradient's element contributions): every rank gets the whole sum, bit for bit
/// the same, because each vertex's contributions are added in rank order everywhere. That
/// keeps the ranks' line-search and stopping decisions identical (docs/distributed.md).

#include <vector>

#include <sinew/common/types.hpp>
#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>

namespace sinew::distributed {

class VertexSum {
public:
    /// @param session, ownership  outlive this (ownership.vertices: each rank's vertices)
    VertexSum(const Session& session, const DofOwnership& ownership);

    /// total += Σ over ranks of each rank's `local` (3#V, read on its vertices only). Collective.
    void add(const VecX& local, VecX& total) const;

    /// What the sums cost this rank so far: calls, seconds (packing, the gather and the sum)
    /// and doubles received, for the rank report.
    int calls() const { return m_calls; }
    double seconds() const { return m_seconds; }
    double doubles_received() const { return m_doubles_received; }

private:
    const Session& m_session;
    const DofOwnership& m_ownership;
    std::vector<int> m_counts;  // 3·(vertices of each rank)
    mutable int m_calls = 0;
    mutable double m_seconds = 0;
    mutable double m_doubles_received = 0;
};

}  // namespace sinew::distributed
