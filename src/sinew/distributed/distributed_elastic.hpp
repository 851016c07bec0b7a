#pragma once
/// @file
/// The elastic energy of a rank's own elements, as a term of the serial potential: value and
/// gradient are summed over the ranks (every rank gets the whole, bit-identical), the Hessian
/// goes into the distributed matrix instead of the serial `values`. The serial ElasticEnergy
/// does the element work (material batches, kinematics, PSD projection) on the rank's
/// elements, so every material works as in a serial run.

#include <memory>

#include <sinew/distributed/distributed_hessian.hpp>
#include <sinew/distributed/partition.hpp>
#include <sinew/distributed/session.hpp>
#include <sinew/distributed/vertex_sum.hpp>
#include <sinew/energies/elastic_energy.hpp>

namespace sinew::distributed {

class DistributedElastic final : public energies::PotentialTerm {
public:
    /// @param session  the run's session;  @param body  the whole body's elastic energy
    /// @param X  #V×3 rest positions;  @param T  #T×4 tets of the whole mesh
    /// @param partition, ownership  from partition.hpp;  @param dofs  free/fixed DOFs
    /// @param hessian  receives the Hessian of the rank's elements
    /// All references must outlive the term.
    DistributedElastic(const Session& session, const energies::ElasticEnergy& body, const Points& X, const Tets& T,
                       const ElementPartition& partition, const DofOwnership& ownership, const fem::DofMap& dofs,
                       DistributedHessian& hessian);

    std::string_view name() const override { return "elastic"; }
    /// Σ over ranks. Collective.
    double value(const VecX& x) const override;
    /// gradient += weight·∇V_el(x), the whole gradient on every rank. Collective.
    void add_gradient(const VecX& x, double weight, VecX& gradient) const override;
    /// As add_gradient; the weighted Hessian of the rank's elements becomes the distributed
    /// matrix's element part (DistributedHessian::clear_element_part, add_element_part), which
    /// other element-wise terms evaluated after it (the damping's stiffness part) add to;
    /// `values` is left as it is. Collective.
    void add_gradient_hessian(const VecX& x, double weight, VecX& gradient, const fem::HessianPattern& pattern,
                              std::span<double> values, materials::PsdProjection projection) const override;

    int num_local_elements() const { return static_cast<int>(m_local_T.rows()); }
    /// The rank's elements (rows of the whole mesh's T, whole-mesh vertex numbers).
    const Tets& local_tets() const { return m_local_T; }
    /// The elastic energy of the rank's elements alone (no communication).
    const energies::ElasticEnergy& local_energy() const { return *m_local; }
    /// The free-DOF Hessian pattern of the rank's elements (whole-mesh free numbering).
    const fem::HessianPattern& local_pattern() const { return *m_local_pattern; }
    /// Seconds spent in this rank's element loops (energy, gradient, Hessian).
    double element_seconds() const { return m_element_seconds; }

private:
    const Session& m_session;
    VertexSum m_vertex_sum;
    DistributedHessian& m_hessian;
    Tets m_local_T;
    std::unique_ptr<energies::ElasticEnergy> m_local;
    std::unique_ptr<fem::HessianPattern> m_local_pattern;
    mutable optimization::SparseMatrix m_local_H;
    mutable double m_element_seconds = 0;
};

}  // namespace sinew::distributed
