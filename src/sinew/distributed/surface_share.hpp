#pragma once
/// @file
/// A term of the potential that lives on surface vertices (contact, friction), evaluated by
/// each rank on the surface vertices it owns instead of by every rank on the whole surface:
/// the term's per-iterate work (proximity queries, the collision check) is then divided over
/// the ranks like the elements' is. The model's term, restricted to the rank's vertices
/// (ContactPotential::keep_terms_of, FrictionPotential::keep_pairs_of), does the evaluation;
/// what this wrapper gives is the rank's part, which the potential sums over the ranks with
/// its other terms' (energies::PartSums), so every rank still sees the whole body's value,
/// gradient and step bound, bit-identical:
/// - value and gradient: the rank's vertices' (a vertex's block comes from its owner alone);
/// - Hessian: the rank's vertex blocks go into its share (it owns them: hessian_share());
/// - max_step_size: the rank's bound, of which the potential takes the ranks' smallest.
/// For the contact term, the records of its evaluations (the smallest distance seen, the
/// infeasible trial points) are combined at every value, so the stats are the whole body's.

#include <vector>

#include <sinew/contact/contact_potential.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/energies/potential_term.hpp>

namespace sinew::distributed {

class SurfaceShare final : public energies::PotentialTerm {
public:
    /// @param session  the run's session
    /// @param term  the model's term, restricted to the rank's vertices
    /// @param own_vertices  the surface vertices this rank owns: the only ones where the
    ///        term's part of the gradient may be nonzero
    /// @param contact  `term` itself when it is the contact term (its records are combined),
    ///        else null
    /// The references must outlive the term.
    SurfaceShare(const Session& session, const energies::PotentialTerm& term, std::vector<int> own_vertices,
                 const contact::ContactPotential* contact);

    std::string_view name() const override { return m_term.name(); }
    /// The rank's vertices' part. Collective for the contact term (its records).
    double value(const VecX& x) const override;
    /// gradient += weight·∇(term) on the rank's vertices.
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    /// As add_gradient; the rank's vertex blocks go into `values`.
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient, const fem::HessianPattern& pattern,
                              std::span<double> values, materials::PsdProjection projection) const override;
    /// The bound of the rank's vertices' motion.
    double max_step_size(const VecX& x, const VecX& dx) const override;
    bool acts_on_step_end() const override { return m_term.acts_on_step_end(); }

    /// The surface vertices this rank evaluates.
    std::size_t own_vertices() const { return m_own.size(); }
    /// Seconds this rank spent evaluating its part (no communication), and in the exchanges of
    /// the contact records.
    double evaluation_seconds() const { return m_evaluation_seconds; }
    double exchange_seconds() const { return m_exchange_seconds; }

private:
    const Session& m_session;
    const energies::PotentialTerm& m_term;
    std::vector<int> m_own;
    const contact::ContactPotential* m_contact;
    mutable double m_evaluation_seconds = 0;
    mutable double m_exchange_seconds = 0;
};

}  // namespace sinew::distributed
