#include <sinew/energies/nodal_forces.hpp>

#include <sinew/common/parallel.hpp>

namespace sinew::energies {

double NodalForces::value(const VecX& x) const
{
    return -m_scale * deterministic_sum(static_cast<std::size_t>(x.size()),
                                        [&](std::size_t i) { return m_force[i] * x[i]; });
}

void NodalForces::add_gradient(const VecX&, double weight, VecX& gradient) const
{
    gradient -= (weight * m_scale) * m_force;
}

void NodalForces::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                       const fem::HessianPattern&, std::span<double>, PsdProjection) const
{
    add_gradient(x, weight, gradient);
}

}  // namespace sinew::energies
