#include <sinew/distributed/distributed_elastic.hpp>

#include <chrono>

#include <sinew/common/error.hpp>
#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::seconds_since;
using Clock = std::chrono::steady_clock;

DistributedElastic::DistributedElastic(const Session& session, const energies::ElasticEnergy& body, const Points& X,
                                       const fem::HessianPattern& pattern, const DofOwnership& ownership)
    : m_session(session), m_vertex_sum(session, ownership), m_pattern(pattern)
{
    const int num_elements = static_cast<int>(body.rest_shape().volume.size());
    const int n = static_cast<int>(pattern.tets().rows());
    std::vector<int> local_of(static_cast<std::size_t>(num_elements), -1);
    fem::RestShape rest;
    rest.Dm_inv.resize(static_cast<std::size_t>(n));
    rest.volume.resize(n);
    for (int k = 0; k < n; ++k) {
        const int e = pattern.mesh_element(k);
        local_of[static_cast<std::size_t>(e)] = k;
        rest.Dm_inv[static_cast<std::size_t>(k)] = body.rest_shape().Dm_inv[static_cast<std::size_t>(e)];
        rest.volume[k] = body.rest_shape().volume[e];
    }
    std::vector<energies::MaterialBlock> blocks;
    for (const energies::MaterialBlock& block : body.blocks()) {
        energies::MaterialBlock local;
        local.material = block.material;
        std::vector<int> rows;
        for (std::size_t i = 0; i < block.elements.size(); ++i) {
            const int k = local_of[static_cast<std::size_t>(block.elements[i])];
            if (k < 0) continue;
            local.elements.push_back(k);
            rows.push_back(static_cast<int>(i));
        }
        if (rows.empty()) continue;
        local.parameters.resize(static_cast<Eigen::Index>(rows.size()), block.parameters.cols());
        for (std::size_t i = 0; i < rows.size(); ++i)
            local.parameters.row(static_cast<Eigen::Index>(i)) = block.parameters.row(rows[i]);
        blocks.push_back(std::move(local));
    }
    m_local = std::make_unique<energies::ElasticEnergy>(X, pattern.tets(), std::move(rest), std::move(blocks));
}

double DistributedElastic::value(const VecX& x) const
{
    const auto start = Clock::now();
    const double local = m_local->value(x);
    m_element_seconds += seconds_since(start);
    return m_session.sum(local);
}

void DistributedElastic::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    const auto start = Clock::now();
    VecX local = VecX::Zero(gradient.size());
    m_local->add_gradient(x, weight, local);
    m_element_seconds += seconds_since(start);
    m_vertex_sum.add(local, gradient);
}

void DistributedElastic::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                              const fem::HessianPattern& pattern, std::span<double> values,
                                              materials::PsdProjection projection) const
{
    if (&pattern != &m_pattern)
        fail("DistributedElastic: its Hessian goes into the rank's share pattern, not another one");
    const auto start = Clock::now();
    VecX local = VecX::Zero(gradient.size());
    m_local->add_gradient_hessian(x, weight, local, m_pattern, values, projection);
    m_element_seconds += seconds_since(start);
    m_vertex_sum.add(local, gradient);
}

}  // namespace sinew::distributed
