#include <sinew/time_integration/incremental_potential.hpp>

#include <algorithm>
#include <cmath>

#include <sinew/common/error.hpp>
#include <sinew/time_integration/rayleigh_damping.hpp>

namespace sinew::time_integration {

MassEntries mass_hessian_entries(const MechanicalSystem& system)
{
    std::vector<double> values(static_cast<std::size_t>(system.pattern->num_nonzeros()), 0.0);
    system.mass->add_to_hessian(*system.pattern, 1.0, values);
    MassEntries mass;
    const auto filled =
        static_cast<std::size_t>(std::count_if(values.begin(), values.end(), [](double v) { return v != 0.0; }));
    mass.positions.reserve(filled);  // held for the run: exactly the entries
    mass.values.reserve(filled);
    for (std::size_t k = 0; k < values.size(); ++k)
        if (values[k] != 0.0) {
            mass.positions.push_back(static_cast<int>(k));
            mass.values.push_back(values[k]);
        }
    return mass;
}

void MassEntries::assign_to(std::span<double> hessian_values) const
{
    if (!positions.empty() && static_cast<std::size_t>(positions.back()) >= hessian_values.size())
        fail("MassEntries: entry {} of a matrix of {} nonzeros (another pattern's mass)", positions.back(),
             hessian_values.size());
    std::fill(hessian_values.begin(), hessian_values.end(), 0.0);
    for (std::size_t k = 0; k < positions.size(); ++k)
        hessian_values[static_cast<std::size_t>(positions[k])] = values[k];
}

IncrementalPotential::IncrementalPotential(const MechanicalSystem& system, const VecX& q0,
                                           const VecX& v_tilde, double c, double w,
                                           const VecX& q_target, const MassEntries& mass)
    : m_system(system), m_q0(q0), m_v_tilde(v_tilde), m_c(c), m_w(w), m_mass(mass),
      m_v(v_tilde)
{
    // Fixed DOFs reach their targets exactly: v = (q_target − q₀)/c there.
    const fem::DofMap& dofs = system.dofs();
    for (int i = 0; i < dofs.num_full(); ++i)
        if (dofs.is_fixed(i)) m_v[i] = (q_target[i] - q0[i]) / c;
}

const energies::PartSums* IncrementalPotential::part_sums() const
{
    const energies::PartSums* sums = m_system.potential->part_sums();
    if (sums != nullptr && m_system.counted_vertices == nullptr)
        fail("IncrementalPotential: a potential of a process's part needs the vertices whose inertia it counts");
    return sums;
}

const VecX& IncrementalPotential::full_velocity(const VecX& v_free)
{
    m_system.dofs().scatter_free(v_free, m_v);
    return m_v;
}

VecX IncrementalPotential::positions(const VecX& v_free) { return m_q0 + m_c * full_velocity(v_free); }

double IncrementalPotential::value(const VecX& v_free)
{
    const VecX& v = full_velocity(v_free);
    m_x = m_q0 + m_c * v;
    if (const energies::PartSums* sums = part_sums()) {
        // The process's inertia, potential and damping parts, summed over the processes at once.
        double value = m_system.mass->part_kinetic_energy(v, &m_v_tilde, *m_system.counted_vertices, *m_system.pattern) +
                       m_w * m_system.potential->part_value(m_x);
        if (m_system.damping != nullptr) value += m_system.damping->part_value(v, m_w * m_c);
        sums->sum(std::span(&value, 1));
        return value;
    }
    const VecX dv = v - m_v_tilde;
    double value = 0.5 * dv.dot(m_system.mass->multiply(dv)) + m_w * m_system.potential->value(m_x);
    if (m_system.damping != nullptr) value += m_system.damping->value(v, m_w * m_c);
    return value;
}

void IncrementalPotential::gradient(const VecX& v_free, VecX& g)
{
    const VecX& v = full_velocity(v_free);
    m_x = m_q0 + m_c * v;
    VecX g_full;
    if (part_sums() != nullptr) {
        VecX part = VecX::Zero(v.size());
        m_system.mass->add_part_momentum(v, &m_v_tilde, 1.0, *m_system.counted_vertices, *m_system.pattern, part);
        m_system.potential->add_part_gradient(m_x, m_w * m_c, part);
        if (m_system.damping != nullptr) m_system.damping->add_part_gradient(v, m_w * m_c, part);
        g_full = VecX::Zero(v.size());
        add_part_sums(m_system, part, g_full);
    } else {
        g_full = m_system.mass->multiply(v - m_v_tilde);
        m_system.potential->add_gradient(m_x, m_w * m_c, g_full);
        if (m_system.damping != nullptr) m_system.damping->add_gradient(v, m_w * m_c, g_full);
    }
    g = m_system.dofs().restrict_to_free(g_full);
}

void IncrementalPotential::gradient_hessian(const VecX& v_free, VecX& g, optimization::SparseMatrix& H)
{
    assemble(v_free, g, H, m_system.first_projection());
}

bool IncrementalPotential::convexified_hessian(const VecX& v_free, optimization::SparseMatrix& H)
{
    if (!m_system.can_convexify()) return false;
    VecX g;
    assemble(v_free, g, H, m_system.projection);
    return true;
}

void IncrementalPotential::assemble(const VecX& v_free, VecX& g, optimization::SparseMatrix& H,
                                    materials::PsdProjection projection)
{
    const fem::HessianPattern& pattern = *m_system.pattern;
    if (H.rows() != num_variables() || H.nonZeros() != pattern.num_nonzeros()) H = pattern.make_matrix();
    std::span<double> values(H.valuePtr(), static_cast<std::size_t>(H.nonZeros()));
    m_mass.assign_to(values);

    const VecX& v = full_velocity(v_free);
    m_x = m_q0 + m_c * v;
    // ∇_v V(q₀ + c v) = c ∇V and ∇²_v = c² ∇²V: one assembly pass with weights w c (gradient)
    // and w c² (Hessian) would need two weights; scale the gradient afterwards instead.
    VecX g_full;
    if (part_sums() != nullptr) {
        // c times the process's part of the gradient, summed over the processes at once.
        VecX part = VecX::Zero(v.size());
        m_system.mass->add_part_momentum(v, &m_v_tilde, m_c, *m_system.counted_vertices, *m_system.pattern, part);
        m_system.potential->add_part_gradient_hessian(m_x, m_w * m_c * m_c, part, pattern, values, projection);
        if (m_system.damping != nullptr) m_system.damping->add_part_gradient(v, m_w * m_c * m_c, part);
        g_full = VecX::Zero(v.size());
        add_part_sums(m_system, part, g_full);
        g_full /= m_c;
    } else {
        g_full = m_system.mass->multiply(v - m_v_tilde);
        VecX g_potential = VecX::Zero(g_full.size());
        m_system.potential->add_gradient_hessian(m_x, m_w * m_c * m_c, g_potential, pattern, values, projection);
        g_full += g_potential / m_c;
        if (m_system.damping != nullptr) m_system.damping->add_gradient(v, m_w * m_c, g_full);
    }
    if (m_system.damping != nullptr) m_system.damping->add_hessian(m_w * m_c, values);
    g = m_system.dofs().restrict_to_free(g_full);
}

double IncrementalPotential::max_step_size(const VecX& v_free, const VecX& dv_free)
{
    const VecX x = positions(v_free);
    VecX dx = VecX::Zero(x.size());
    m_system.dofs().scatter_free(m_c * dv_free, dx);
    return m_system.potential->max_step_size(x, dx);
}

double IncrementalPotential::stopping_measure(const VecX&, const VecX& g)
{
    return residual_measure(m_system, g, m_c);
}

double IncrementalPotential::value_scale(const VecX& v_free, double value)
{
    const VecX& v = full_velocity(v_free);
    m_x = m_q0 + m_c * v;
    double scale = 0;
    if (const energies::PartSums* sums = part_sums()) {
        // The inertia's part and the terms' parts, summed over the processes at once.
        // The terms' parts, then the inertia's and the damping's (both ≥ 0).
        std::vector<double> parts = m_system.potential->part_term_values(m_x);
        const std::size_t terms = parts.size();
        double non_negative = m_system.mass->part_kinetic_energy(v, &m_v_tilde, *m_system.counted_vertices, *m_system.pattern);
        if (m_system.damping != nullptr) non_negative += m_system.damping->part_value(v, m_w * m_c);
        parts.push_back(non_negative);
        sums->sum(parts);
        scale = parts[terms];
        for (std::size_t t = 0; t < terms; ++t) scale += m_w * std::abs(parts[t]);
    } else {
        const VecX dv = v - m_v_tilde;
        scale = 0.5 * dv.dot(m_system.mass->multiply(dv));
        for (double term : m_system.potential->term_values(m_x)) scale += m_w * std::abs(term);
        if (m_system.damping != nullptr) scale += m_system.damping->value(v, m_w * m_c);
    }
    return std::max(scale, std::abs(value));
}

}  // namespace sinew::time_integration
