#pragma once
/// @file
/// Rayleigh damping C = αM + βK (time_integration/rayleigh_damping.hpp) on the distributed
/// path. The mass part is replicated like the mass itself: every rank evaluates it on the
/// whole body alike, its Hessian going into the serial `values` (added once, by the column
/// owners). The stiffness part is spread like the elastic energy: each rank holds K of its own
/// elements only (assembled at the start of each step, with no communication), vᵀKv is summed
/// over the ranks in rank order, K v is summed per vertex like the elastic gradient
/// (VertexSum), and βK's free-DOF entries join the distributed matrix's element part. So no
/// rank assembles or stores the whole body's K, and the per-step cost of K falls with the
/// rank count as the element work does.

#include <sinew/distributed/distributed_elastic.hpp>
#include <sinew/distributed/distributed_hessian.hpp>
#include <sinew/distributed/vertex_sum.hpp>
#include <sinew/time_integration/rayleigh_damping.hpp>

namespace sinew::distributed {

class DistributedDamping final : public time_integration::Damping {
public:
    /// @param alpha, beta  the body's Rayleigh coefficients (≥ 0)
    /// @param mass  the body's mass;  @param T  #T×4 tets of the whole mesh
    /// @param pattern  the serial free-DOF Hessian pattern (the replicated `values`' layout)
    /// @param elastic  the rank's elastic term: its elements, their energy and pattern give K
    /// @param hessian  receives βK's entries; elastic must be evaluated before this term's
    ///        Hessian in each evaluation (it clears the element part), as the step objectives
    ///        do (potential terms first, then damping)
    /// All references must outlive this object.
    DistributedDamping(const Session& session, double alpha, double beta, const fem::Mass& mass, const Tets& T,
                       const fem::HessianPattern& pattern, const DistributedElastic& elastic,
                       const DofOwnership& ownership, DistributedHessian& hessian);

    /// K of the rank's elements at q (clamped). Not collective.
    void begin_step(const VecX& q) override;
    /// The whole body's D(v) on every rank. Collective.
    double value(const VecX& v, double s) const override;
    /// g += s C v, the whole body's, on every rank. Collective.
    void add_gradient(const VecX& v, double s, VecX& g) const override;
    /// The mass part into `values`, the rank's s βK into the distributed element part.
    /// Not collective.
    void add_hessian(double s, std::span<double> values) const override;

    /// Seconds this rank spent assembling its K (begin_step), for the rank report.
    double stiffness_seconds() const { return m_stiffness_seconds; }

private:
    const Session& m_session;
    VertexSum m_vertex_sum;
    DistributedHessian& m_hessian;
    time_integration::RayleighDamping m_mass_part;       // αM, the whole body
    time_integration::RayleighDamping m_stiffness_part;  // βK, the rank's elements
    int m_num_dofs;
    mutable optimization::SparseMatrix m_local_H;  // the rank's s βK, elastic.local_pattern()'s layout
    double m_stiffness_seconds = 0;
};

}  // namespace sinew::distributed
