#include <sinew/energies/potential.hpp>

#include <algorithm>

#include <sinew/common/error.hpp>

namespace sinew::energies {

void Potential::replace_term(const PotentialTerm& old, std::unique_ptr<PotentialTerm> term)
{
    for (std::unique_ptr<PotentialTerm>& t : m_terms)
        if (t.get() == &old) {
            t = std::move(term);
            return;
        }
    fail("Potential::replace: '{}' is not a term of this potential", old.name());
}

double Potential::value(const VecX& x) const
{
    double sum = 0;
    for (const auto& term : m_terms) sum += term->value(x);
    return sum;
}

std::vector<double> Potential::term_values(const VecX& x) const
{
    std::vector<double> values;
    values.reserve(m_terms.size());
    for (const auto& term : m_terms) values.push_back(term->value(x));
    return values;
}

void Potential::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    for (const auto& term : m_terms) term->add_gradient(x, weight, gradient);
}

void Potential::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                     const fem::HessianPattern& pattern, std::span<double> values,
                                     PsdProjection projection) const
{
    for (const auto& term : m_terms)
        term->add_gradient_hessian(x, weight, gradient, pattern, values, projection);
}

double Potential::max_step_size(const VecX& x, const VecX& dx) const
{
    double alpha = 1.0;
    for (const auto& term : m_terms) alpha = std::min(alpha, term->max_step_size(x, dx));
    return alpha;
}

}  // namespace sinew::energies
