#include <sinew/energies/gravity.hpp>

#include <utility>

#include <sinew/common/parallel.hpp>

namespace sinew::energies {

Gravity::Gravity(VecX vertex_masses, const Vec3& g)
    : VertexTerm(static_cast<int>(vertex_masses.size())), m_vertex_masses(std::move(vertex_masses)), m_g(g)
{
}

double Gravity::value(const VecX& x) const
{
    if (counted_vertices() != nullptr) return value_of_counted(x);
    return -m_scale * deterministic_sum(static_cast<std::size_t>(x.size()), [&](std::size_t i) {
               return force(static_cast<Eigen::Index>(i)) * x[static_cast<Eigen::Index>(i)];
           });
}

double Gravity::value_of_counted(const VecX& x) const
{
    const std::vector<int>& vertices = *counted_vertices();
    return -m_scale * deterministic_sum(vertices.size(), [&](std::size_t i) {
               const Eigen::Index k = 3 * static_cast<Eigen::Index>(vertices[i]);
               return force(k) * x[k] + force(k + 1) * x[k + 1] + force(k + 2) * x[k + 2];
           });
}

void Gravity::add_gradient(const VecX&, double weight, VecX& gradient) const
{
    const double w = weight * m_scale;
    if (const std::vector<int>* vertices = counted_vertices()) {
        for (int v : *vertices)
            for (Eigen::Index k = 3 * static_cast<Eigen::Index>(v); k < 3 * static_cast<Eigen::Index>(v) + 3; ++k)
                gradient[k] -= w * force(k);
        return;
    }
    for (Eigen::Index k = 0; k < gradient.size(); ++k) gradient[k] -= w * force(k);
}

void Gravity::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                   const fem::HessianPattern&, std::span<double>, PsdProjection) const
{
    add_gradient(x, weight, gradient);
}

}  // namespace sinew::energies
