#pragma once
/// @file
/// The objective of an implicit step, in velocity form:
///
///     E(v) = ½ (v − ṽ)ᵀ M (v − ṽ) + w·V(q₀ + c·v),   x = q₀ + c·v
///     ∇E   = M (v − ṽ) + w c ∇V(x),                  ∇²E = M + w c² ∇²V(x)
///
/// Backward Euler is (q₀, ṽ, c, w) = (qᵗ, q̇ᵗ, h, 1); BDF2 and Newmark change only these four
/// (docs/architecture.md). The unknowns are the free velocities; fixed DOFs move to their
/// prescribed positions. Multiplying E by 1/c² gives the position form ½‖x − x̃‖²_M/c² + w·V(x)
/// with x̃ = q₀ + c·ṽ: the same minimizer and the same Newton iterates.
///
/// With Rayleigh damping (system.damping, rayleigh_damping.hpp) E gains D(v) = ½ w c vᵀ C v,
/// C = αM + βK(qₙ) fixed during the step: a quadratic, so E stays one convex-plus-V function.

#include <span>
#include <vector>

#include <sinew/optimization/objective.hpp>
#include <sinew/time_integration/mechanical_system.hpp>

namespace sinew::time_integration {

/// M's free-DOF entries among the nonzeros of pattern.make_matrix(): only those M fills, as
/// (position, value) pairs. A lumped mass fills one entry per free DOF and a consistent one the
/// diagonals of its 3×3 blocks, a small part of a pattern that also holds every elastic
/// coupling, so the pairs cost a fraction of a value per nonzero, which every Newton iteration
/// would copy and a distributed rank would hold for its share.
struct MassEntries {
    std::vector<int> positions;  ///< increasing indices into the nonzeros
    std::vector<double> values;  ///< M's entry at each

    /// Sets `hessian_values` (the nonzeros of the pattern's matrix) to M's entries, zero elsewhere.
    void assign_to(std::span<double> hessian_values) const;
};
MassEntries mass_hessian_entries(const MechanicalSystem& system);

class IncrementalPotential final : public optimization::Objective {
public:
    /// @param system  the body
    /// @param q0  3#V base positions;  @param v_tilde  3#V predicted velocities ṽ
    /// @param c  dx/dv (s), > 0;  @param w  weight of the potential, > 0
    /// @param q_target  3#V positions whose fixed entries are prescribed at the step's end
    /// @param mass  M's free-DOF entries in the pattern's layout (cached by the caller; outlives this)
    IncrementalPotential(const MechanicalSystem& system, const VecX& q0, const VecX& v_tilde, double c,
                         double w, const VecX& q_target, const MassEntries& mass);

    int num_variables() const override { return m_system.dofs().num_free(); }
    double value(const VecX& v_free) override;
    void gradient(const VecX& v_free, VecX& g) override;
    void gradient_hessian(const VecX& v_free, VecX& g, optimization::SparseMatrix& H) override;
    bool convexified_hessian(const VecX& v_free, optimization::SparseMatrix& H) override;
    double max_step_size(const VecX& v_free, const VecX& dv_free) override;
    double stopping_measure(const VecX& v_free, const VecX& g) override;
    double value_scale(const VecX& v_free, double value) override;
    /// Where the potential is a process's part: over the DOFs it counts, summed over the
    /// processes (MechanicalSystem::counted_free_dofs); end_minimization() marks the
    /// entries the process does not hold (forget_unheld).
    double dot(const VecX& a, const VecX& b) override { return free_dot(m_system, a, b); }
    bool all_finite(const VecX& a) override { return free_all_finite(m_system, a); }
    void end_minimization(VecX& x) override { forget_unheld(m_system, x); }

    /// 3#V velocities: the free entries from v_free, the fixed ones prescribed.
    const VecX& full_velocity(const VecX& v_free);
    /// 3#V positions q₀ + c·v.
    VecX positions(const VecX& v_free);

private:
    void assemble(const VecX& free, VecX& g, optimization::SparseMatrix& H, materials::PsdProjection projection);
    /// Where the potential is a process's part (part_sums()): the sums over the processes, and
    /// the vertices whose inertia this one counts; null for a whole body.
    const energies::PartSums* part_sums() const;

    const MechanicalSystem& m_system;
    const VecX& m_q0;
    const VecX& m_v_tilde;
    double m_c;
    double m_w;
    const MassEntries& m_mass;
    VecX m_v;  // full velocity work vector, fixed entries prescribed
    VecX m_x;  // full positions work vector
};

}  // namespace sinew::time_integration
