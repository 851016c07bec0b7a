#pragma once
/// @file
/// The total potential V(x) = Σ terms, with per-term values for the stats.

#include <memory>
#include <vector>

#include <sinew/energies/potential_term.hpp>

namespace sinew::energies {

class Potential {
public:
    /// Adds a term; the potential owns it. Returns a reference for later changes (loads, handles).
    template <typename Term>
    Term& add(std::unique_ptr<Term> term)
    {
        Term& ref = *term;
        m_terms.push_back(std::move(term));
        return ref;
    }

    /// Puts `term` in the place of `old`, which it destroys; returns a reference to the new
    /// term. Throws Error when `old` is not one of this potential's terms.
    template <typename Term>
    Term& replace(const PotentialTerm& old, std::unique_ptr<Term> term)
    {
        Term& ref = *term;
        replace_term(old, std::move(term));
        return ref;
    }

    const std::vector<std::unique_ptr<PotentialTerm>>& terms() const { return m_terms; }

    /// V(x) (sum in term order, so the result is deterministic).
    double value(const VecX& x) const;
    /// Each term's value, in term order.
    std::vector<double> term_values(const VecX& x) const;
    /// gradient += weight·∇V(x).
    void add_gradient(const VecX& x, double weight, VecX& gradient) const;
    /// gradient += weight·∇V(x), values += weight·∇²V(x) (free DOFs, projected).
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                              const fem::HessianPattern& pattern, std::span<double> values,
                              PsdProjection projection) const;
    /// min over terms of max_step_size.
    double max_step_size(const VecX& x, const VecX& dx) const;

private:
    void replace_term(const PotentialTerm& old, std::unique_ptr<PotentialTerm> term);

    std::vector<std::unique_ptr<PotentialTerm>> m_terms;
};

}  // namespace sinew::energies
