#include <sinew/distributed/distributed_elastic.hpp>

#include <chrono>

#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::seconds_since;
using Clock = std::chrono::steady_clock;

DistributedElastic::DistributedElastic(const Session& session, const energies::ElasticEnergy& body, const Points& X,
                                       const Tets& T, const ElementPartition& partition,
                                       const DofOwnership& ownership, const fem::DofMap& dofs,
                                       DistributedHessian& hessian)
    : m_session(session), m_vertex_sum(session, ownership), m_hessian(hessian)
{
    const std::vector<int>& mine = partition.elements[static_cast<std::size_t>(session.rank())];
    const int n = static_cast<int>(mine.size());
    m_local_T.resize(n, 4);
    std::vector<int> local_of(static_cast<std::size_t>(T.rows()), -1);
    fem::RestShape rest;
    rest.Dm_inv.resize(static_cast<std::size_t>(n));
    rest.volume.resize(n);
    for (int k = 0; k < n; ++k) {
        const int e = mine[static_cast<std::size_t>(k)];
        local_of[static_cast<std::size_t>(e)] = k;
        m_local_T.row(k) = T.row(e);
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
    const int nv = static_cast<int>(X.rows());
    m_local = std::make_unique<energies::ElasticEnergy>(X, m_local_T, std::move(rest), std::move(blocks));
    m_local_pattern = std::make_unique<fem::HessianPattern>(m_local_T, nv, dofs);
    m_local_H = m_local_pattern->make_matrix();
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
                                              const fem::HessianPattern& /*pattern*/, std::span<double> /*values*/,
                                              materials::PsdProjection projection) const
{
    const auto start = Clock::now();
    VecX local = VecX::Zero(gradient.size());
    std::span<double> local_values(m_local_H.valuePtr(), static_cast<std::size_t>(m_local_H.nonZeros()));
    std::fill(local_values.begin(), local_values.end(), 0.0);
    m_local->add_gradient_hessian(x, weight, local, *m_local_pattern, local_values, projection);
    m_element_seconds += seconds_since(start);
    m_vertex_sum.add(local, gradient);
    m_hessian.clear_element_part();
    m_hessian.add_element_part(m_local_H);
}

}  // namespace sinew::distributed
