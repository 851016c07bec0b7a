#pragma once
/// @file
/// Rayleigh damping as a dissipation term of an implicit step's objective, so that the step
/// stays the minimization of one function (docs/solver.md, "Damping"). The damping force is
/// f_d = −C v with C = αM + βK, K the (PSD-projected) elastic stiffness ∇²V_el at the start of
/// the step, held fixed during it. In the incremental potential of incremental_potential.hpp,
/// whose potential forces enter with the weight s = w·c (Backward Euler: s = h), the term is
///     D(v) = ½ s vᵀ C v,   ∇D = s C v,   ∇²D = s C
/// over the full velocity v (prescribed DOFs included, so a moving support drags the body
/// through C's coupling). Its stationarity condition is the scheme's momentum balance with the
/// force f_d added, e.g. for Backward Euler M (v − vₙ) = −h ∇V(qₙ + h v) − h C v.
///
/// K and its whole-body pattern are made at the first begin_step() with β > 0, so a damping
/// that is never stepped (the model's own, where the distributed path steps its own damping)
/// costs no memory.
///
/// Example:
///     RayleighDamping damping(0.5, 1e-3, mass, elastic, T, num_vertices, pattern);
///     system.damping = &damping;   // the stepper calls begin_step(qₙ); the step objectives add D(v)

#include <memory>

#include <Eigen/SparseCore>

#include <sinew/energies/potential_term.hpp>
#include <sinew/fem/hessian_pattern.hpp>
#include <sinew/fem/mass_matrix.hpp>
#include <sinew/time_integration/damping.hpp>

namespace sinew::time_integration {

class RayleighDamping final : public Damping {
public:
    /// @param alpha         mass-proportional coefficient α ≥ 0 (1/s)
    /// @param beta          stiffness-proportional coefficient β ≥ 0 (s)
    /// @param mass          the body's mass matrix M
    /// @param stiffness     the term whose Hessian is K (the elastic energy)
    /// @param T             #T×4 tets;  @param num_vertices  #V
    /// @param free_pattern  the step objective's Hessian pattern (free DOFs)
    /// All references must outlive this object. Throws Error if α or β is negative or not finite.
    RayleighDamping(double alpha, double beta, const fem::Mass& mass, const energies::PotentialTerm& stiffness,
                    const Tets& T, int num_vertices, const fem::HessianPattern& free_pattern);

    double alpha() const { return m_alpha; }
    double beta() const { return m_beta; }

    /// Sets K = ∇²V_el(q), element-wise PSD-projected (clamped) so that D is convex.
    /// @param q  3#V positions at the start of the step
    void begin_step(const VecX& q) override;

    /// Evaluating D with β > 0 before the first begin_step() throws Error.
    double value(const VecX& v, double s) const override;
    void add_gradient(const VecX& v, double s, VecX& g) const override;
    void add_hessian(double s, std::span<double> values) const override;
    /// The stiffness part of value(), ½·s·β·vᵀKv, reading v on `vertices` alone (ascending):
    /// for a process whose v is current on its elements' vertices only (its other entries
    /// NaN), whose K is its elements' and so has no entry coupling them to any other.
    double stiffness_value_on(const VecX& v, double s, const std::vector<int>& vertices) const;

private:
    /// K v (3#V); throws before the first begin_step().
    VecX stiffness_times(const VecX& v) const;

    double m_alpha;
    double m_beta;
    const fem::Mass& m_mass;
    const energies::PotentialTerm& m_stiffness;
    const Tets& m_T;
    int m_num_vertices;
    const fem::HessianPattern& m_free_pattern;
    std::unique_ptr<fem::HessianPattern> m_full_pattern;  // every DOF free: K over the whole body
    Eigen::SparseMatrix<double> m_K;                      // upper triangle, m_full_pattern's layout
    std::vector<Eigen::Index> m_free_to_full_entry;       // free-pattern nonzero → m_K nonzero
};

}  // namespace sinew::time_integration
