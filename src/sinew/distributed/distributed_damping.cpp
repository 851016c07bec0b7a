#include <sinew/distributed/distributed_damping.hpp>

#include <chrono>

#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

DistributedDamping::DistributedDamping(const Session& session, double alpha, double beta, const fem::Mass& mass,
                                       const DistributedElastic& elastic, const VertexSum& vertex_sum)
    : m_session(session), m_vertex_sum(vertex_sum),
      m_mass_part(alpha, 0.0, mass, elastic.local_energy(), elastic.local_tets(),
                  elastic.local_pattern().dofs().num_full() / 3, elastic.local_pattern()),
      m_stiffness_part(0.0, beta, mass, elastic.local_energy(), elastic.local_tets(),
                       elastic.local_pattern().dofs().num_full() / 3, elastic.local_pattern()),
      m_num_dofs(elastic.local_pattern().dofs().num_full())
{
}

void DistributedDamping::begin_step(const VecX& q)
{
    const auto start = std::chrono::steady_clock::now();
    m_stiffness_part.begin_step(q);
    m_stiffness_seconds += detail::seconds_since(start);
}

double DistributedDamping::value(const VecX& v, double s) const
{
    const double mass_part = m_mass_part.value(v, s);
    if (m_stiffness_part.beta() == 0) return mass_part;  // the same on every rank
    return mass_part + m_session.sum(m_stiffness_part.value(v, s));
}

void DistributedDamping::add_gradient(const VecX& v, double s, VecX& g) const
{
    m_mass_part.add_gradient(v, s, g);
    if (m_stiffness_part.beta() == 0) return;  // the same on every rank
    VecX local = VecX::Zero(m_num_dofs);
    m_stiffness_part.add_gradient(v, s, local);
    m_vertex_sum.add(local, g);
}

void DistributedDamping::add_hessian(double s, std::span<double> values) const
{
    m_mass_part.add_hessian(s, values);
    m_stiffness_part.add_hessian(s, values);
}

}  // namespace sinew::distributed
