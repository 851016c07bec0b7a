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

double Potential::part_value(const VecX& x) const
{
    double sum = 0;
    for (const auto& term : m_terms) sum += term->value(x);
    return sum;
}

std::vector<double> Potential::part_term_values(const VecX& x) const
{
    std::vector<double> values;
    values.reserve(m_terms.size());
    for (const auto& term : m_terms) values.push_back(term->value(x));
    return values;
}

void Potential::add_part_gradient(const VecX& x, double weight, VecX& part) const
{
    for (const auto& term : m_terms) term->add_gradient(x, weight, part);
}

void Potential::add_part_gradient_hessian(const VecX& x, double weight, VecX& part, const fem::HessianPattern& pattern,
                                          std::span<double> values, PsdProjection projection) const
{
    for (const auto& term : m_terms) term->add_gradient_hessian(x, weight, part, pattern, values, projection);
}

double Potential::value(const VecX& x) const
{
    double sum = part_value(x);
    if (m_part_sums != nullptr) m_part_sums->sum(std::span(&sum, 1));
    return sum;
}

std::vector<double> Potential::term_values(const VecX& x) const
{
    std::vector<double> values = part_term_values(x);
    if (m_part_sums != nullptr) m_part_sums->sum(values);
    return values;
}

void Potential::add_gradient(const VecX& x, double weight, VecX& gradient) const
{
    if (m_part_sums == nullptr) {
        add_part_gradient(x, weight, gradient);
        return;
    }
    // The terms' parts land on zeros, so the sum adds each contribution once.
    VecX part = VecX::Zero(gradient.size());
    add_part_gradient(x, weight, part);
    m_part_sums->add(part, gradient);
}

void Potential::add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                     const fem::HessianPattern& pattern, std::span<double> values,
                                     PsdProjection projection) const
{
    if (m_part_sums == nullptr) {
        add_part_gradient_hessian(x, weight, gradient, pattern, values, projection);
        return;
    }
    // The Hessian stays this process's part: the linear solver sums the processes' matrices.
    VecX part = VecX::Zero(gradient.size());
    add_part_gradient_hessian(x, weight, part, pattern, values, projection);
    m_part_sums->add(part, gradient);
}

double Potential::max_step_size(const VecX& x, const VecX& dx) const
{
    double alpha = 1.0;
    for (const auto& term : m_terms) alpha = std::min(alpha, term->max_step_size(x, dx));
    return m_part_sums != nullptr ? m_part_sums->min(alpha) : alpha;
}

}  // namespace sinew::energies
