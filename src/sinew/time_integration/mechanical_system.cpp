#include <sinew/time_integration/mechanical_system.hpp>

#include <cmath>

#include <sinew/common/error.hpp>

namespace sinew::time_integration {

double MechanicalSystem::frequency_scale_squared() const
{
    return stiffness_scale / (density_scale * length_scale * length_scale);
}

namespace {

/// The sums over the processes where the potential is a process's part (null: a whole body),
/// with the DOFs this process counts.
const energies::PartSums* part_sums(const MechanicalSystem& system)
{
    const energies::PartSums* sums = system.potential->part_sums();
    if (sums != nullptr && system.counted_free_dofs == nullptr)
        fail("MechanicalSystem: a potential of a process's part needs the free DOFs the process counts");
    return sums;
}

}  // namespace

double residual_measure(const MechanicalSystem& system, const VecX& g, double factor)
{
    const fem::DofMap& dofs = system.dofs();
    const VecX& m = system.mass->vertex_masses();
    double sum = 0;
    if (const energies::PartSums* sums = part_sums(system)) {
        for (int k : *system.counted_free_dofs) sum += g[k] * g[k] / m[dofs.full_index(k) / 3];
        sums->sum(std::span(&sum, 1));
    } else {
        for (int k = 0; k < dofs.num_free(); ++k) sum += g[k] * g[k] / m[dofs.full_index(k) / 3];
    }
    return std::abs(factor) * std::sqrt(sum / system.mass->total()) / system.length_scale;
}

double free_dot(const MechanicalSystem& system, const VecX& a, const VecX& b)
{
    const energies::PartSums* sums = part_sums(system);
    if (sums == nullptr) return a.dot(b);
    double sum = 0;
    for (int k : *system.counted_free_dofs) sum += a[k] * b[k];
    sums->sum(std::span(&sum, 1));
    return sum;
}

bool free_all_finite(const MechanicalSystem& system, const VecX& a)
{
    const energies::PartSums* sums = part_sums(system);
    double not_finite = a.allFinite() ? 0.0 : 1.0;
    if (sums != nullptr) sums->sum(std::span(&not_finite, 1));
    return not_finite == 0;
}

void add_part_sums(const MechanicalSystem& system, const VecX& part, VecX& total)
{
    const energies::PartSums* sums = part_sums(system);
    if (sums == nullptr) fail("add_part_sums: the potential is the whole body's");
    if (system.complete_free)
        sums->add_to_own_vertices(part, total);
    else
        sums->add(part, total);
}

}  // namespace sinew::time_integration
