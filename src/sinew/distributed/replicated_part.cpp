#include <sinew/distributed/replicated_part.hpp>

namespace sinew::distributed {

ReplicatedPart::ReplicatedPart(const energies::PotentialTerm& term, bool first_rank, std::vector<int> own_vertices)
    : m_term(term), m_first_rank(first_rank), m_own(std::move(own_vertices))
{
}

double ReplicatedPart::value(const VecX& x) const { return m_first_rank ? m_term.value(x) : 0.0; }

void ReplicatedPart::add_own(const VecX& whole, VecX& gradient) const
{
    for (int v : m_own) gradient.segment<3>(3 * v) += whole.segment<3>(3 * v);
}

void ReplicatedPart::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    VecX whole = VecX::Zero(gradient.size());
    m_term.add_gradient(x, weight, whole);
    add_own(whole, gradient);
}

void ReplicatedPart::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                          const fem::HessianPattern& pattern, std::span<double> values,
                                          materials::PsdProjection projection) const
{
    VecX whole = VecX::Zero(gradient.size());
    m_term.add_gradient_hessian(x, weight, whole, pattern, values, projection);
    add_own(whole, gradient);
}

}  // namespace sinew::distributed
