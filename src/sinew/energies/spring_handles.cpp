#include <sinew/energies/spring_handles.hpp>

#include <cmath>

#include <sinew/common/error.hpp>

namespace sinew::energies {

double SpringHandles::value(const VecX& x) const
{
    double sum = 0;
    for (const auto& [id, h] : m_handles)
        if (counts(h.vertex)) sum += 0.5 * h.stiffness * (x.segment<3>(3 * h.vertex) - h.target).squaredNorm();
    return sum;
}

void SpringHandles::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    for (const auto& [id, h] : m_handles)
        if (counts(h.vertex)) gradient.segment<3>(3 * h.vertex) += weight * h.stiffness * (x.segment<3>(3 * h.vertex) - h.target);
}

void SpringHandles::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                         const fem::HessianPattern& pattern,
                                         std::span<double> values, PsdProjection) const
{
    add_gradient(x, weight, gradient);
    for (const auto& [id, h] : m_handles)
        if (counts(h.vertex)) pattern.add_vertex_block(h.vertex, weight * h.stiffness * Mat3::Identity(), values);
}

int SpringHandles::attach(int vertex, const Vec3& target, double stiffness)
{
    if (!(stiffness > 0) || !std::isfinite(stiffness))
        fail("spring stiffness must be a positive finite number, got {}", stiffness);
    if (!target.allFinite()) fail("spring target must be finite");
    if (vertex < 0 || vertex >= num_vertices())
        fail("spring vertex {} is out of range (the mesh has {} vertices)", vertex, num_vertices());
    m_handles[m_next_id] = {vertex, target, stiffness};
    return m_next_id++;
}

void SpringHandles::move(int id, const Vec3& target)
{
    auto it = m_handles.find(id);
    if (it == m_handles.end()) fail("no spring handle with id {}", id);
    if (!target.allFinite()) fail("spring target must be finite");
    it->second.target = target;
}

void SpringHandles::release(int id)
{
    if (m_handles.erase(id) == 0) fail("no spring handle with id {}", id);
}

}  // namespace sinew::energies
