#include <sinew/energies/gravity.hpp>

#include <utility>

#include <sinew/common/parallel.hpp>

namespace sinew::energies {

Gravity::Gravity(VecX vertex_masses, const Vec3& g) : m_vertex_masses(std::move(vertex_masses)), m_g(g) {}

double Gravity::value(const VecX& x) const
{
    return -m_scale * deterministic_sum(static_cast<std::size_t>(x.size()), [&](std::size_t i) {
               return force(static_cast<Eigen::Index>(i)) * x[static_cast<Eigen::Index>(i)];
           });
}

void Gravity::add_gradient(const VecX&, double weight, VecX& gradient) const
{
    const double w = weight * m_scale;
    for (Eigen::Index k = 0; k < gradient.size(); ++k) gradient[k] -= w * force(k);
}

void Gravity::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                   const fem::HessianPattern&, std::span<double>, PsdProjection) const
{
    add_gradient(x, weight, gradient);
}

}  // namespace sinew::energies
