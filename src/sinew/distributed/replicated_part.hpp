#pragma once
/// @file
/// A term that every rank evaluates on the whole body alike (springs, nodal forces, gravity:
/// O(their vertices), with no geometric queries, so not worth dividing), made a part of the
/// ranks' sum (energies::PartSums) so that it counts once: its value on the first rank alone,
/// its gradient on the vertices each rank owns. Its Hessian is 3×3 blocks on a vertex's own
/// DOFs (springs; nodal forces and gravity have none), which the rank's share pattern keeps for
/// the vertices the rank owns (hessian_share()), so each block counts once as it is.

#include <vector>

#include <sinew/energies/potential_term.hpp>

namespace sinew::distributed {

class ReplicatedPart final : public energies::PotentialTerm {
public:
    /// @param term  the model's term, whole; outlives this
    /// @param first_rank  whether this is the rank that counts the value
    /// @param own_vertices  the vertices this rank owns (DofOwnership::owner_of_vertex)
    ReplicatedPart(const energies::PotentialTerm& term, bool first_rank, std::vector<int> own_vertices);

    std::string_view name() const override { return m_term.name(); }
    /// The term's value on the first rank, 0 on the others.
    double value(const VecX& x) const override;
    /// gradient += weight·∇(term) on the vertices the rank owns.
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    /// As add_gradient; the Hessian's blocks go into `values` as the rank's share keeps them.
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient, const fem::HessianPattern& pattern,
                              std::span<double> values, materials::PsdProjection projection) const override;
    /// The term's own bound (the same on every rank).
    double max_step_size(const VecX& x, const VecX& dx) const override { return m_term.max_step_size(x, dx); }
    bool acts_on_step_end() const override { return m_term.acts_on_step_end(); }

private:
    /// gradient += the own vertices' entries of `whole`.
    void add_own(const VecX& whole, VecX& gradient) const;

    const energies::PotentialTerm& m_term;
    bool m_first_rank;
    std::vector<int> m_own;
};

}  // namespace sinew::distributed
