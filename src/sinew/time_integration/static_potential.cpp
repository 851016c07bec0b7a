#include <sinew/time_integration/static_potential.hpp>

#include <cmath>

namespace sinew::time_integration {

StaticPotential::StaticPotential(const MechanicalSystem& system, const VecX& q_fixed)
    : m_system(system), m_x(q_fixed)
{
}

const VecX& StaticPotential::positions(const VecX& x_free)
{
    m_system.dofs().scatter_free(x_free, m_x);
    return m_x;
}

double StaticPotential::value(const VecX& x_free) { return m_system.potential->value(positions(x_free)); }

void StaticPotential::gradient(const VecX& x_free, VecX& g)
{
    VecX g_full = VecX::Zero(m_x.size());
    if (m_system.potential->part_sums() != nullptr) {
        VecX part = VecX::Zero(m_x.size());
        m_system.potential->add_part_gradient(positions(x_free), 1.0, part);
        add_part_sums(m_system, part, g_full);
    } else {
        m_system.potential->add_gradient(positions(x_free), 1.0, g_full);
    }
    g = m_system.dofs().restrict_to_free(g_full);
}

void StaticPotential::gradient_hessian(const VecX& x_free, VecX& g, optimization::SparseMatrix& H)
{
    assemble(x_free, g, H, m_system.first_projection());
}

bool StaticPotential::convexified_hessian(const VecX& x_free, optimization::SparseMatrix& H)
{
    if (!m_system.can_convexify()) return false;
    VecX g;
    assemble(x_free, g, H, m_system.projection);
    return true;
}

void StaticPotential::assemble(const VecX& x_free, VecX& g, optimization::SparseMatrix& H,
                               materials::PsdProjection projection)
{
    const fem::HessianPattern& pattern = *m_system.pattern;
    if (H.rows() != num_variables() || H.nonZeros() != pattern.num_nonzeros()) H = pattern.make_matrix();
    std::span<double> values(H.valuePtr(), static_cast<std::size_t>(H.nonZeros()));
    std::fill(values.begin(), values.end(), 0.0);
    VecX g_full = VecX::Zero(m_x.size());
    if (m_system.potential->part_sums() != nullptr) {
        // The Hessian stays the process's part: the linear solver sums the processes' matrices.
        VecX part = VecX::Zero(m_x.size());
        m_system.potential->add_part_gradient_hessian(positions(x_free), 1.0, part, pattern, values, projection);
        add_part_sums(m_system, part, g_full);
    } else {
        m_system.potential->add_gradient_hessian(positions(x_free), 1.0, g_full, pattern, values, projection);
    }
    g = m_system.dofs().restrict_to_free(g_full);
}

double StaticPotential::max_step_size(const VecX& x_free, const VecX& dx_free)
{
    VecX dx = VecX::Zero(m_x.size());
    m_system.dofs().scatter_free(dx_free, dx);
    return m_system.potential->max_step_size(positions(x_free), dx);
}

double StaticPotential::stopping_measure(const VecX&, const VecX& g)
{
    return residual_measure(m_system, g, 1.0 / m_system.frequency_scale_squared());
}

double StaticPotential::value_scale(const VecX& x_free, double value)
{
    double scale = 0;
    for (double term : m_system.potential->term_values(positions(x_free))) scale += std::abs(term);
    return std::max(scale, std::abs(value));
}

}  // namespace sinew::time_integration
