#include <sinew/time_integration/rayleigh_damping.hpp>

#include <algorithm>
#include <cmath>

#include <sinew/common/error.hpp>

namespace sinew::time_integration {

RayleighDamping::RayleighDamping(double alpha, double beta, const fem::Mass& mass,
                                 const energies::PotentialTerm& stiffness, const Tets& T, int num_vertices,
                                 const fem::HessianPattern& free_pattern)
    : m_alpha(alpha), m_beta(beta), m_mass(mass), m_stiffness(stiffness), m_T(T), m_num_vertices(num_vertices),
      m_free_pattern(free_pattern)
{
    if (!(alpha >= 0) || !(beta >= 0) || !std::isfinite(alpha) || !std::isfinite(beta))
        fail("Rayleigh damping coefficients must be finite and ≥ 0, got α = {}, β = {}", alpha, beta);
}

void RayleighDamping::begin_step(const VecX& q)
{
    if (m_beta == 0) return;
    if (!m_full_pattern) {
        m_full_pattern = std::make_unique<fem::HessianPattern>(
            m_T, m_num_vertices, fem::DofMap(std::vector<bool>(3 * static_cast<std::size_t>(m_num_vertices), false)));
        m_K = m_full_pattern->make_matrix();
        // Where each nonzero of the free pattern sits in the full one: free DOFs keep the
        // order of the full DOFs, so a free (row, column) is the full (row, column) of their
        // full indices.
        const Eigen::SparseMatrix<double> free = m_free_pattern.make_matrix();
        const fem::DofMap& dofs = m_free_pattern.dofs();
        m_free_to_full_entry.resize(static_cast<std::size_t>(free.nonZeros()));
        for (Eigen::Index column = 0; column < free.outerSize(); ++column) {
            const int full_column = dofs.full_index(static_cast<int>(column));
            const int* begin = m_K.innerIndexPtr() + m_K.outerIndexPtr()[full_column];
            const int* end = m_K.innerIndexPtr() + m_K.outerIndexPtr()[full_column + 1];
            for (Eigen::Index k = free.outerIndexPtr()[column]; k < free.outerIndexPtr()[column + 1]; ++k) {
                const int full_row = dofs.full_index(free.innerIndexPtr()[k]);
                const int* found = std::lower_bound(begin, end, full_row);
                if (found == end || *found != full_row)
                    fail("RayleighDamping: the free pattern is not part of the full one");
                m_free_to_full_entry[static_cast<std::size_t>(k)] = m_K.outerIndexPtr()[full_column] + (found - begin);
            }
        }
    }
    std::span<double> values(m_K.valuePtr(), static_cast<std::size_t>(m_K.nonZeros()));
    std::fill(values.begin(), values.end(), 0.0);
    VecX unused_gradient = VecX::Zero(q.size());
    m_stiffness.add_gradient_hessian(q, 1.0, unused_gradient, *m_full_pattern, values,
                                     materials::PsdProjection::CLAMP);
}

VecX RayleighDamping::stiffness_times(const VecX& v) const
{
    if (!m_full_pattern) fail("RayleighDamping: its stiffness K is evaluated before the first begin_step()");
    return m_K.selfadjointView<Eigen::Upper>() * v;
}

double RayleighDamping::value(const VecX& v, double s) const
{
    double quadratic = 0;
    if (m_alpha != 0) quadratic += m_alpha * v.dot(m_mass.multiply(v));
    if (m_beta != 0) quadratic += m_beta * v.dot(stiffness_times(v));
    return 0.5 * s * quadratic;
}

double RayleighDamping::stiffness_value_on(const VecX& v, double s, const std::vector<int>& vertices) const
{
    if (m_beta == 0) return 0;
    // (K v)ᵢ of a vertex in the list reads v on its elements' vertices, all in the list.
    const VecX Kv = stiffness_times(v);
    double quadratic = 0;
    for (int vertex : vertices) quadratic += v.segment<3>(3 * vertex).dot(Kv.segment<3>(3 * vertex));
    return 0.5 * s * m_beta * quadratic;
}

void RayleighDamping::add_gradient(const VecX& v, double s, VecX& g) const
{
    if (m_alpha != 0) g += (s * m_alpha) * m_mass.multiply(v);
    if (m_beta != 0) g += (s * m_beta) * stiffness_times(v);
}

void RayleighDamping::add_hessian(double s, std::span<double> values) const
{
    if (m_alpha != 0) m_mass.add_to_hessian(m_free_pattern, s * m_alpha, values);
    if (m_beta != 0) {
        if (!m_full_pattern) fail("RayleighDamping: its stiffness K is evaluated before the first begin_step()");
        const double* K = m_K.valuePtr();
        for (std::size_t k = 0; k < values.size(); ++k) values[k] += s * m_beta * K[m_free_to_full_entry[k]];
    }
}

}  // namespace sinew::time_integration
