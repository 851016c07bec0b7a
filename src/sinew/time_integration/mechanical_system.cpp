#include <sinew/time_integration/mechanical_system.hpp>

#include <cmath>
#include <limits>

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
    if (sums == nullptr) return a.allFinite();
    double not_finite = 0;
    for (int k : *system.counted_free_dofs) not_finite += std::isfinite(a[k]) ? 0.0 : 1.0;
    sums->sum(std::span(&not_finite, 1));
    return not_finite == 0;
}

void add_part_sums(const MechanicalSystem& system, const VecX& part, VecX& total)
{
    const energies::PartSums* sums = part_sums(system);
    if (sums == nullptr) fail("add_part_sums: the potential is the whole body's");
    if (system.held_free_dofs != nullptr)
        sums->add_to_own_vertices(part, total);
    else
        sums->add(part, total);
}

void forget_unheld(const MechanicalSystem& system, VecX& free)
{
    const std::vector<int>* held = system.held_free_dofs;
    if (held == nullptr) return;
    // The held entries, ascending, and NaN in the gaps between them.
    const double unknown = std::numeric_limits<double>::quiet_NaN();
    Eigen::Index next = 0;
    for (int k : *held) {
        for (; next < k; ++next) free[next] = unknown;
        next = k + 1;
    }
    for (; next < free.size(); ++next) free[next] = unknown;
}

bool state_within(const MechanicalSystem& system, const VecX& q, const VecX& v, double limit)
{
    const VecX* rest = system.rest_positions;
    const energies::PartSums* sums = system.potential->part_sums();
    if (sums == nullptr || system.counted_vertices == nullptr) {
        if (!q.allFinite() || !v.allFinite()) return false;
        return rest == nullptr || (q - *rest).cwiseAbs().maxCoeff() <= limit;
    }
    double bad = 0;
    for (int vertex : *system.counted_vertices)
        for (int c = 0; c < 3; ++c) {
            const auto i = static_cast<Eigen::Index>(3 * vertex + c);
            // Written so that NaN fails.
            const bool good = std::isfinite(q[i]) && std::isfinite(v[i]) &&
                              (rest == nullptr || std::abs(q[i] - (*rest)[i]) <= limit);
            bad += good ? 0.0 : 1.0;
        }
    sums->sum(std::span(&bad, 1));
    return bad == 0;
}

double full_rms(const MechanicalSystem& system, const VecX& a)
{
    const energies::PartSums* sums = system.potential->part_sums();
    if (sums == nullptr || system.counted_vertices == nullptr)
        return std::sqrt(a.squaredNorm() / static_cast<double>(a.size()));
    double sum = 0;
    for (int vertex : *system.counted_vertices) sum += a.segment<3>(3 * vertex).squaredNorm();
    sums->sum(std::span(&sum, 1));
    return std::sqrt(sum / static_cast<double>(a.size()));
}

}  // namespace sinew::time_integration
