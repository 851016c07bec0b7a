#include <sinew/energies/nodal_forces.hpp>

#include <sinew/common/parallel.hpp>

namespace sinew::energies {

double NodalForces::value(const VecX& x) const
{
    if (const std::vector<int>* vertices = counted_vertices())
        return -m_scale * deterministic_sum(vertices->size(), [&](std::size_t i) {
                   const Eigen::Index k = 3 * static_cast<Eigen::Index>((*vertices)[i]);
                   return m_force.segment<3>(k).dot(x.segment<3>(k));
               });
    return -m_scale * deterministic_sum(static_cast<std::size_t>(x.size()),
                                        [&](std::size_t i) { return m_force[i] * x[i]; });
}

void NodalForces::add_gradient(const VecX&, double weight, VecX& gradient) const
{
    if (const std::vector<int>* vertices = counted_vertices()) {
        for (int v : *vertices) gradient.segment<3>(3 * v) -= (weight * m_scale) * m_force.segment<3>(3 * v);
        return;
    }
    gradient -= (weight * m_scale) * m_force;
}

void NodalForces::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                       const fem::HessianPattern&, std::span<double>, PsdProjection) const
{
    add_gradient(x, weight, gradient);
}

}  // namespace sinew::energies
