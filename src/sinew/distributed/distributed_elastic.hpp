#pragma once
/// @file
/// The elastic energy of a rank's own elements, as a term of the rank's part of the potential:
/// its value and gradient are the rank's part, which the potential sums over the ranks with
/// its other terms' (energies::PartSums: every rank gets the whole, bit-identical), and its
/// Hessian is the rank's share (the rank's Hessian pattern, hessian_share()), which the
/// distributed matrix sums over the ranks (DistributedHessian::prepare). The serial ElasticEnergy of the
/// rank's elements (the model's, built to keep only those: BodySplit::across_ranks) does
/// the element work (material batches, kinematics, PSD projection), so every material works as
/// in a serial run.

#include <sinew/energies/elastic_energy.hpp>

namespace sinew::distributed {

class DistributedElastic final : public energies::PotentialTerm {
public:
    /// @param own  the elastic energy of the rank's elements, in the order of the pattern's
    /// @param pattern  the rank's share of the Hessian pattern (its elements: hessian_share())
    /// Both must outlive the term. Throws Error when they have different numbers of elements.
    DistributedElastic(const energies::ElasticEnergy& own, const fem::HessianPattern& pattern);

    std::string_view name() const override { return "elastic"; }
    /// The rank's elements' energy.
    double value(const VecX& x) const override;
    /// gradient += weight·∇ of the rank's elements' energy (on their vertices).
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    /// As add_gradient; the weighted Hessian of the rank's elements is added into `values`,
    /// which must be laid out by the rank's share pattern (the one given at construction; any
    /// other is refused).
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient, const fem::HessianPattern& pattern,
                              std::span<double> values, materials::PsdProjection projection) const override;

    /// The rank's elements (rows of the whole mesh's T, whole-mesh vertex numbers).
    const Tets& local_tets() const { return m_pattern.tets(); }
    /// The elastic energy of the rank's elements alone (no communication).
    const energies::ElasticEnergy& local_energy() const { return m_local; }
    /// The rank's share of the free-DOF Hessian pattern (whole-mesh free numbering).
    const fem::HessianPattern& local_pattern() const { return m_pattern; }
    /// Seconds spent in this rank's element loops (energy, gradient, Hessian).
    double element_seconds() const { return m_element_seconds; }

private:
    const fem::HessianPattern& m_pattern;
    const energies::ElasticEnergy& m_local;
    mutable double m_element_seconds = 0;
};

}  // namespace sinew::distributed
