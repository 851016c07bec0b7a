#include <sinew/energies/gravity.hpp>

#include <sinew/common/parallel.hpp>

namespace sinew::energies {

Gravity::Gravity(VecX vertex_masses, const Vec3& g) : m_force(3 * vertex_masses.size())
{
    for (Eigen::Index i = 0; i < vertex_masses.size(); ++i)
        m_force.segment<3>(3 * i) = vertex_masses[i] * g;
}

double Gravity::value(const VecX& x) const
{
    return -m_scale * deterministic_sum(static_cast<std::size_t>(x.size()),
                                        [&](std::size_t i) { return m_force[i] * x[i]; });
}

void Gravity::add_gradient(const VecX&, double weight, VecX& gradient) const
{
    gradient -= (weight * m_scale) * m_force;
}

void Gravity::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                   const fem::HessianPattern&, std::span<double>, PsdProjection) const
{
    add_gradient(x, weight, gradient);
}

}  // namespace sinew::energies
