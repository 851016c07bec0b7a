#include <sinew/distributed/surface_share.hpp>

#include <algorithm>
#include <chrono>

#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::seconds_since;
using Clock = std::chrono::steady_clock;

SurfaceShare::SurfaceShare(const Session& session, const energies::PotentialTerm& term, std::vector<int> own_vertices,
                           const contact::ContactPotential* contact)
    : m_session(session), m_term(term), m_own(std::move(own_vertices)), m_contact(contact),
      m_saved(3 * m_own.size())
{
}

double SurfaceShare::value(const VecX& x) const
{
    auto start = Clock::now();
    const long infeasible_before = m_contact != nullptr ? m_contact->infeasible_evaluations() : 0;
    const double local = m_term.value(x);
    m_evaluation_seconds += seconds_since(start);
    start = Clock::now();
    double total = 0;
    if (m_contact == nullptr) {
        total = m_session.sum(local);
    } else {
        // With the value, each rank's records: every rank ends with the whole body's.
        const double mine[] = {local, m_contact->min_distance_seen(),
                               static_cast<double>(m_contact->infeasible_evaluations() - infeasible_before)};
        const std::vector<int> counts(static_cast<std::size_t>(m_session.size()), 3);
        const std::vector<double> all = m_session.gather_all(mine, counts);
        double min_seen = mine[1];
        bool infeasible = false;
        for (int r = 0; r < m_session.size(); ++r) {
            total += all[static_cast<std::size_t>(3 * r)];
            min_seen = std::min(min_seen, all[static_cast<std::size_t>(3 * r + 1)]);
            infeasible = infeasible || all[static_cast<std::size_t>(3 * r + 2)] > 0;
        }
        m_contact->adopt_records(min_seen, infeasible_before + (infeasible ? 1 : 0));
    }
    m_exchange_seconds += seconds_since(start);
    return total;
}

void SurfaceShare::clear_own(VecX& gradient) const
{
    for (std::size_t i = 0; i < m_own.size(); ++i)
        for (int k = 0; k < 3; ++k) {
            double& entry = gradient[3 * m_own[i] + k];
            m_saved[3 * i + static_cast<std::size_t>(k)] = entry;
            entry = 0;
        }
}

void SurfaceShare::add_every_ranks_part(VecX& gradient) const
{
    const auto start = Clock::now();
    std::vector<double> blocks;  // (vertex, g_x, g_y, g_z) per nonzero block
    for (std::size_t i = 0; i < m_own.size(); ++i) {
        const int v = m_own[i];
        const Vec3 part = gradient.segment<3>(3 * v);
        gradient.segment<3>(3 * v) = Vec3(m_saved[3 * i], m_saved[3 * i + 1], m_saved[3 * i + 2]);
        if (part[0] == 0 && part[1] == 0 && part[2] == 0) continue;  // out of every obstacle's reach
        blocks.insert(blocks.end(), {static_cast<double>(v), part[0], part[1], part[2]});
    }
    std::vector<int> counts;
    for (double count : m_session.gather_all(static_cast<double>(blocks.size())))
        counts.push_back(static_cast<int>(count));
    const std::vector<double> all = m_session.gather_all(blocks, counts);
    for (std::size_t at = 0; at < all.size(); at += 4)
        gradient.segment<3>(3 * static_cast<Eigen::Index>(all[at])) += Vec3(all[at + 1], all[at + 2], all[at + 3]);
    m_exchange_seconds += seconds_since(start);
}

void SurfaceShare::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    const auto start = Clock::now();
    clear_own(gradient);
    m_term.add_gradient(x, weight, gradient);
    m_evaluation_seconds += seconds_since(start);
    add_every_ranks_part(gradient);
}

void SurfaceShare::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                        const fem::HessianPattern& pattern, std::span<double> values,
                                        materials::PsdProjection projection) const
{
    const auto start = Clock::now();
    clear_own(gradient);
    m_term.add_gradient_hessian(x, weight, gradient, pattern, values, projection);
    m_evaluation_seconds += seconds_since(start);
    add_every_ranks_part(gradient);
}

double SurfaceShare::max_step_size(const VecX& x, const VecX& dx) const
{
    auto start = Clock::now();
    const double local = m_term.max_step_size(x, dx);
    m_evaluation_seconds += seconds_since(start);
    start = Clock::now();
    const double bound = m_session.min(local);
    m_exchange_seconds += seconds_since(start);
    return bound;
}

}  // namespace sinew::distributed
