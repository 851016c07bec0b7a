#include <sinew/energies/nodal_forces.hpp>

#include <algorithm>

#include <sinew/common/error.hpp>
#include <sinew/common/parallel.hpp>

namespace sinew::energies {

void NodalForces::add_force(int v, const Vec3& f)
{
    if (v < 0 || v >= num_vertices())
        fail("NodalForces: vertex {} is out of range (the mesh has {} vertices)", v, num_vertices());
    const auto at = std::lower_bound(m_vertices.begin(), m_vertices.end(), v);
    const auto i = static_cast<std::size_t>(at - m_vertices.begin());
    if (at == m_vertices.end() || *at != v) {
        m_vertices.insert(at, v);
        m_forces.insert(m_forces.begin() + static_cast<std::ptrdiff_t>(i), Vec3::Zero());
    }
    m_forces[i] += f;
}

Vec3 NodalForces::force(int v) const
{
    const auto at = std::lower_bound(m_vertices.begin(), m_vertices.end(), v);
    if (at == m_vertices.end() || *at != v) return Vec3::Zero();
    return m_forces[static_cast<std::size_t>(at - m_vertices.begin())];
}

VecX NodalForces::forces() const
{
    VecX all = VecX::Zero(3 * static_cast<Eigen::Index>(num_vertices()));
    for (std::size_t i = 0; i < m_vertices.size(); ++i) all.segment<3>(3 * m_vertices[i]) = m_forces[i];
    return all;
}

double NodalForces::value(const VecX& x) const
{
    // Each loaded vertex once, in increasing index; a process of a body spread over processes
    // counts the ones it owns.
    const bool some = counted_vertices() != nullptr;
    return -m_scale * deterministic_sum(m_vertices.size(), [&](std::size_t i) {
               const int v = m_vertices[i];
               return some && !counts(v) ? 0.0 : m_forces[i].dot(x.segment<3>(3 * v));
           });
}

void NodalForces::add_gradient(const VecX&, double weight, VecX& gradient) const
{
    const bool some = counted_vertices() != nullptr;
    for (std::size_t i = 0; i < m_vertices.size(); ++i) {
        const int v = m_vertices[i];
        if (!some || counts(v)) gradient.segment<3>(3 * v) -= (weight * m_scale) * m_forces[i];
    }
}

void NodalForces::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                       const fem::HessianPattern&, std::span<double>, PsdProjection) const
{
    add_gradient(x, weight, gradient);
}

}  // namespace sinew::energies
