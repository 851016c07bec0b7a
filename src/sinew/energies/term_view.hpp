#pragma once
/// @file
/// A term of another potential, used as it is and not owned: for a potential made from another
/// one's terms with some of them replaced (the implicit midpoint's step potential, a
/// distributed run's, whose elastic and contact terms are the ranks' shares).

#include <sinew/energies/potential_term.hpp>

namespace sinew::energies {

class TermView final : public PotentialTerm {
public:
    /// @param term  outlives this
    explicit TermView(const PotentialTerm& term) : m_term(term) {}
    std::string_view name() const override { return m_term.name(); }
    double value(const VecX& x) const override { return m_term.value(x); }
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override
    {
        m_term.add_gradient(x, weight, gradient);
    }
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient, const fem::HessianPattern& pattern,
                              std::span<double> values, PsdProjection projection) const override
    {
        m_term.add_gradient_hessian(x, weight, gradient, pattern, values, projection);
    }
    double max_step_size(const VecX& x, const VecX& dx) const override { return m_term.max_step_size(x, dx); }
    bool acts_on_step_end() const override { return m_term.acts_on_step_end(); }

private:
    const PotentialTerm& m_term;
};

}  // namespace sinew::energies
