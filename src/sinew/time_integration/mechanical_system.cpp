#include <sinew/time_integration/mechanical_system.hpp>

#include <cmath>

namespace sinew::time_integration {

double MechanicalSystem::frequency_scale_squared() const
{
    return stiffness_scale / (density_scale * length_scale * length_scale);
}

double residual_measure(const MechanicalSystem& system, const VecX& g, double factor)
{
    const fem::DofMap& dofs = system.dofs();
    const VecX& m = system.mass->vertex_masses();
    double sum = 0;
    for (int k = 0; k < dofs.num_free(); ++k) sum += g[k] * g[k] / m[dofs.full_index(k) / 3];
    return std::abs(factor) * std::sqrt(sum / system.mass->total()) / system.length_scale;
}

}  // namespace sinew::time_integration
