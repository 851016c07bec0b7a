#include <sinew/distributed/vertex_sum.hpp>

#include <chrono>

#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

VertexSum::VertexSum(const Session& session, const DofOwnership& ownership)
    : m_session(session), m_ownership(ownership)
{
    for (const std::vector<int>& vertices : ownership.vertices) m_counts.push_back(3 * static_cast<int>(vertices.size()));
}

void VertexSum::add(const VecX& local, VecX& total) const
{
    const auto start = std::chrono::steady_clock::now();
    const std::vector<int>& mine = m_ownership.vertices[static_cast<std::size_t>(m_session.rank())];
    std::vector<double> packed;
    packed.reserve(3 * mine.size());
    for (int v : mine)
        for (int c = 0; c < 3; ++c) packed.push_back(local[3 * v + c]);
    const std::vector<double> all = m_session.gather_all(packed, m_counts);
    // Rank by rank, so the sum has the same order (and bits) everywhere.
    std::size_t at = 0;
    for (const std::vector<int>& vertices : m_ownership.vertices)
        for (int v : vertices)
            for (int c = 0; c < 3; ++c) total[3 * v + c] += all[at++];
    ++m_calls;
    m_seconds += detail::seconds_since(start);
    m_doubles_received += static_cast<double>(all.size() - packed.size());
}

}  // namespace sinew::distributed
