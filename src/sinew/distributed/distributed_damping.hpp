#pragma once
/// @file
/// Rayleigh damping C = αM + βK (time_integration/rayleigh_damping.hpp) on the distributed
/// path. The mass part is counted like the step's inertia: each rank's value and gradient are
/// the rows of αM of the vertices it owns (a consistent αM: its elements' blocks), and it adds
/// its share of αM to the Hessian (its elements' blocks, or the vertex blocks it owns with a
/// lumped mass). The stiffness part is spread like the elastic energy: each rank holds K of its
/// own elements only (assembled at the start of each step, with no communication), and its
/// vᵀKv and K v are its part. The step objective takes the rank's parts (part_value,
/// add_part_gradient) and sums them with the rest of its parts in one exchange (values in rank
/// order, gradients per vertex by VertexSum); βK's free-DOF entries join the rank's share of the
/// Hessian. So no rank assembles or stores the whole body's K, and the per-step cost of K falls
/// with the rank count as the element work does.

#include <sinew/distributed/distributed_elastic.hpp>
#include <sinew/distributed/vertex_sum.hpp>
#include <sinew/time_integration/rayleigh_damping.hpp>

namespace sinew::distributed {

class DistributedDamping final : public time_integration::Damping {
public:
    /// @param alpha, beta  the body's Rayleigh coefficients (≥ 0)
    /// @param mass  the body's mass
    /// @param elastic  the rank's elastic term: its elements, their energy and its share
    ///        pattern (the `values`' layout) give K and αM's share
    /// @param vertex_sum  the split's sum over the ranks (BodySplit::vertex_sum)
    /// @param own_vertices  the vertices the rank owns, whose rows of αM it counts
    /// @param held_vertices  the vertices of the rank's elements, where its velocities are current
    /// All references must outlive this object.
    DistributedDamping(const Session& session, double alpha, double beta, const fem::Mass& mass,
                       const DistributedElastic& elastic, const VertexSum& vertex_sum,
                       const std::vector<int>& own_vertices, const std::vector<int>& held_vertices);

    /// K of the rank's elements at q (clamped). Not collective.
    void begin_step(const VecX& q) override;
    /// The whole body's D(v) on every rank. Collective.
    double value(const VecX& v, double s) const override;
    /// g += s C v, the whole body's, on every rank. Collective.
    void add_gradient(const VecX& v, double s, VecX& g) const override;
    /// The rank's share of s αM and its s βK into `values` (the rank's share pattern).
    /// Not collective.
    void add_hessian(double s, std::span<double> values) const override;
    /// The rows of αM of the rank's vertices and the vT K v of its elements: its part of D(v).
    /// Not collective.
    double part_value(const VecX& v, double s) const override;
    /// part += the rank's part of s C v (αM's rows of its vertices, K v of its elements).
    void add_part_gradient(const VecX& v, double s, VecX& part) const override;

    /// Seconds this rank spent assembling its K (begin_step), for the rank report.
    double stiffness_seconds() const { return m_stiffness_seconds; }

private:
    const Session& m_session;
    const VertexSum& m_vertex_sum;
    double m_alpha;
    const fem::Mass& m_mass;
    const std::vector<int>& m_own_vertices;
    const std::vector<int>& m_held_vertices;
    const fem::HessianPattern& m_share;  // the rank's elements, whose blocks of a consistent αM it counts
    time_integration::RayleighDamping m_mass_share;      // αM's Hessian share
    time_integration::RayleighDamping m_stiffness_part;  // βK, the rank's elements
    int m_num_dofs;
    double m_stiffness_seconds = 0;
};

}  // namespace sinew::distributed
