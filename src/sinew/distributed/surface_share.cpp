#include <sinew/distributed/surface_share.hpp>

#include <algorithm>
#include <chrono>

#include <sinew/distributed/petsc_support.hpp>

namespace sinew::distributed {

using detail::seconds_since;
using Clock = std::chrono::steady_clock;

SurfaceShare::SurfaceShare(const Session& session, const energies::PotentialTerm& term, std::vector<int> own_vertices,
                           const contact::ContactPotential* contact)
    : m_session(session), m_term(term), m_own(std::move(own_vertices)), m_contact(contact)
{
}

double SurfaceShare::value(const VecX& x) const
{
    auto start = Clock::now();
    const long infeasible_before = m_contact != nullptr ? m_contact->infeasible_evaluations() : 0;
    const double local = m_term.value(x);
    m_evaluation_seconds += seconds_since(start);
    if (m_contact == nullptr) return local;
    // Each rank's records: every rank ends with the whole body's.
    start = Clock::now();
    const double mine[] = {m_contact->min_distance_seen(),
                           static_cast<double>(m_contact->infeasible_evaluations() - infeasible_before)};
    const std::vector<int> counts(static_cast<std::size_t>(m_session.size()), 2);
    const std::vector<double> all = m_session.gather_all(mine, counts);
    double min_seen = mine[0];
    bool infeasible = false;
    for (int r = 0; r < m_session.size(); ++r) {
        min_seen = std::min(min_seen, all[static_cast<std::size_t>(2 * r)]);
        infeasible = infeasible || all[static_cast<std::size_t>(2 * r + 1)] > 0;
    }
    m_contact->adopt_records(min_seen, infeasible_before + (infeasible ? 1 : 0));
    m_exchange_seconds += seconds_since(start);
    return local;
}

void SurfaceShare::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    const auto start = Clock::now();
    m_term.add_gradient(x, weight, gradient);
    m_evaluation_seconds += seconds_since(start);
}

void SurfaceShare::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                        const fem::HessianPattern& pattern, std::span<double> values,
                                        materials::PsdProjection projection) const
{
    const auto start = Clock::now();
    m_term.add_gradient_hessian(x, weight, gradient, pattern, values, projection);
    m_evaluation_seconds += seconds_since(start);
}

double SurfaceShare::max_step_size(const VecX& x, const VecX& dx) const
{
    const auto start = Clock::now();
    const double bound = m_term.max_step_size(x, dx);
    m_evaluation_seconds += seconds_since(start);
    return bound;
}

}  // namespace sinew::distributed
