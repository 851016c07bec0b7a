#include <sinew/distributed/distributed_damping.hpp>

#include <chrono>

#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

DistributedDamping::DistributedDamping(const Session& session, double alpha, double beta, const fem::Mass& mass,
                                       const DistributedElastic& elastic, const VertexSum& vertex_sum,
                                       const std::vector<int>& own_vertices, const std::vector<int>& held_vertices)
    : m_session(session), m_vertex_sum(vertex_sum), m_alpha(alpha), m_mass(mass), m_own_vertices(own_vertices),
      m_held_vertices(held_vertices),
      m_share(elastic.local_pattern()),
      m_mass_share(alpha, 0.0, mass, elastic.local_energy(), elastic.local_tets(),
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

double DistributedDamping::part_value(const VecX& v, double s) const
{
    double part = s * m_alpha * m_mass.part_kinetic_energy(v, nullptr, m_own_vertices, m_share);
    part += m_stiffness_part.stiffness_value_on(v, s, m_held_vertices);
    return part;
}

void DistributedDamping::add_part_gradient(const VecX& v, double s, VecX& part) const
{
    if (m_alpha != 0) m_mass.add_part_momentum(v, nullptr, s * m_alpha, m_own_vertices, m_share, part);
    if (m_stiffness_part.beta() != 0) m_stiffness_part.add_gradient(v, s, part);
}

double DistributedDamping::value(const VecX& v, double s) const { return m_session.sum(part_value(v, s)); }

void DistributedDamping::add_gradient(const VecX& v, double s, VecX& g) const
{
    VecX part = VecX::Zero(m_num_dofs);
    add_part_gradient(v, s, part);
    m_vertex_sum.add(part, g);
}

void DistributedDamping::add_hessian(double s, std::span<double> values) const
{
    m_mass_share.add_hessian(s, values);
    m_stiffness_part.add_hessian(s, values);
}

}  // namespace sinew::distributed
