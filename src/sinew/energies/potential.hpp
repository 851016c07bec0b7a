#pragma once
/// @file
/// The total potential V(x) = Σ terms, with per-term values for the stats. A body spread over
/// processes has a potential whose terms each process evaluates in part (its elements, the
/// vertices it owns); PartSums then makes the potential's values, gradients and step bounds
/// the whole body's, with one exchange per evaluation whatever the number of terms.

#include <memory>
#include <span>
#include <vector>

#include <sinew/energies/potential_term.hpp>

namespace sinew::energies {

/// How the processes' parts of a potential become the whole: every result the same bits on
/// every process, so that each takes the same line-search and stopping decisions. All
/// collective.
class PartSums {
public:
    virtual ~PartSums() = default;
    /// Each entry of `values` replaced by its sum over the processes.
    virtual void sum(std::span<double> values) const = 0;
    /// total += Σ over the processes of each one's `part` (3#V, a gradient's contributions).
    virtual void add(const VecX& part, VecX& total) const = 0;
    /// The same on the entries of this process's own vertices and its neighbours' (those its
    /// elements hold), its other entries left as they are: for an objective that reads no
    /// others (a step objective whose every reduction counts owned entries). Default: add().
    virtual void add_to_own_vertices(const VecX& part, VecX& total) const { add(part, total); }
    /// The smallest of the processes' `value`s.
    virtual double min(double value) const = 0;
};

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

    /// From now on the terms give this process's part of each value, gradient and step bound,
    /// which `sums` (outlives this potential; null: the terms are whole) makes whole.
    void sum_parts_with(const PartSums* sums) { m_part_sums = sums; }
    /// What sum_parts_with() set: a potential made from this one's terms passes it on.
    const PartSums* part_sums() const { return m_part_sums; }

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

    /// This process's part of V(x), of each term's value, of the gradient and Hessian: the
    /// terms' alone, not summed over the processes (the whole where the terms are whole). For
    /// an objective with parts of its own (a step's inertia), which it sums together with these
    /// through part_sums() in one exchange.
    double part_value(const VecX& x) const;
    std::vector<double> part_term_values(const VecX& x) const;
    /// part += weight·(this process's part of ∇V(x)).
    void add_part_gradient(const VecX& x, double weight, VecX& part) const;
    /// part += weight·(the part of ∇V(x)), values += weight·(the part of ∇²V(x)).
    void add_part_gradient_hessian(const VecX& x, double weight, VecX& part, const fem::HessianPattern& pattern,
                                   std::span<double> values, PsdProjection projection) const;

private:
    void replace_term(const PotentialTerm& old, std::unique_ptr<PotentialTerm> term);

    std::vector<std::unique_ptr<PotentialTerm>> m_terms;
    const PartSums* m_part_sums = nullptr;
};

}  // namespace sinew::energies
