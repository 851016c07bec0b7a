#pragma once
/// @file
/// What a time integrator advances: the potential, the mass, the free/fixed DOFs with their
/// Hessian pattern, prescribed motion, and the scales that make tolerances dimensionless.

#include <functional>
#include <memory>

#include <sinew/energies/potential.hpp>
#include <sinew/fem/hessian_pattern.hpp>
#include <sinew/fem/mass_matrix.hpp>

namespace sinew::optimization {
class LinearSolver;
}

namespace sinew::time_integration {

class Damping;

/// Non-owning view of a discretized body. Every pointer must outlive the integrator's use.
struct MechanicalSystem {
    const energies::Potential* potential = nullptr;
    const fem::Mass* mass = nullptr;
    const fem::HessianPattern* pattern = nullptr;  ///< also holds the DofMap
    const VecX* rest_positions = nullptr;          ///< 3#V rest positions X
    /// L, the diagonal of the rest shape's bounding box (m).
    double length_scale = 1.0;
    /// E_ref, the largest small-strain P-wave modulus K + 4G/3 over the elements (Pa).
    double stiffness_scale = 1.0;
    /// ρ̄, the mean density (total mass / rest volume, kg/m³).
    double density_scale = 1.0;
    /// How element Hessians are made PSD when the exact Hessian does not factorize.
    materials::PsdProjection projection = materials::PsdProjection::CLAMP;
    /// True: Newton uses the exact Hessian while it is positive definite (quadratic
    /// convergence) and projects only on iterations where it is not. False: always project.
    bool project_on_demand = true;

    /// The projection for a first Hessian evaluation (NONE when projecting on demand).
    materials::PsdProjection first_projection() const
    {
        return project_on_demand ? materials::PsdProjection::NONE : projection;
    }
    /// Whether a convexified retry can differ from the first evaluation.
    bool can_convexify() const
    {
        return project_on_demand && projection != materials::PsdProjection::NONE;
    }
    /// Writes the positions prescribed at time t into the fixed DOFs of q (others untouched).
    /// A process of a body spread over processes whose DOF map fixes what it does not hold
    /// writes NaN there: no position of those is known to it.
    std::function<void(double t, VecX& q)> prescribe;
    /// Scales the external loads (gravity, nodal forces) for quasi-static load increments.
    std::function<void(double scale)> set_load_scale;
    /// Moves the positions at the start of a step out of the way of obstacles that move into
    /// them during the step (the vertices in their path ride along with them), so the solve
    /// can start from a feasible point; null or a no-op without moving obstacles.
    std::function<void(VecX& q)> make_feasible_start;
    /// Puts the moving obstacles where they are at time t (null or a no-op without them). A
    /// step's potential holds them at the step's end, where its solve must keep the body away
    /// (Model::begin_step); what belongs to the step's start is evaluated with them at its
    /// start, and they are then put back.
    std::function<void(double t)> place_obstacles;
    /// Where the potential gives a process's part of a body spread over processes (its
    /// part_sums() set): the vertices whose inertia this process counts, which the processes'
    /// lists partition (its owned vertices). The step objectives then sum their inertia's part
    /// with the potential's in one exchange. Null for a whole body.
    const std::vector<int>* counted_vertices = nullptr;
    /// The free DOFs of counted_vertices, ascending: the entries of a free vector (a gradient,
    /// a direction) that this process counts in the step objectives' dot products and
    /// stopping measures. Set with counted_vertices.
    const std::vector<int>* counted_free_dofs = nullptr;
    /// Where set (a body spread over processes): the free DOFs this process holds, ascending,
    /// those of its elements' vertices. Its step objectives' gradients and directions are
    /// current there alone, the same on every process that holds them (the sums over the
    /// processes reach no others), and so is every solve's result: nothing in a step reads
    /// the other entries, which forget_unheld() then marks NaN instead of receiving them.
    /// Where the DOF map itself fixes the DOFs the process does not hold (DistributedSystem:
    /// its free vectors have the length of what it holds), these are all its free DOFs.
    /// Outputs that need the whole state gather each vertex from its owner.
    const std::vector<int>* held_free_dofs = nullptr;
    /// Where the pattern is a process's share (a body spread over processes): makes a solver
    /// of the matrix the processes' shares sum to, for a consistent mass's accelerations
    /// (AccelerationSolver factorizes M_ff's share in the pattern's layout with it, once; its
    /// solutions are current on the process's held DOFs, held_free_dofs).
    /// Null: the whole M_ff, factorized by CHOLMOD.
    std::function<std::unique_ptr<optimization::LinearSolver>()> make_mass_solver;
    /// Damping, a dissipation term of the implicit step objectives (null: none). Whoever steps
    /// the system calls its begin_step(qₙ) at the start of every step (Simulation::advance).
    Damping* damping = nullptr;

    const fem::DofMap& dofs() const { return pattern->dofs(); }
    /// ω² = E_ref / (ρ̄ L²): the squared angular frequency scale of the body (1/s²).
    double frequency_scale_squared() const;
};

/// Dimensionless size of a residual: the mass-weighted RMS of the position correction it
/// implies, over the body size L. With g a gradient with respect to free velocities (units of
/// momentum) and c the step's dx/dv (s), the correction is c·M⁻¹g; for a quasi-static
/// gradient (force), it is M⁻¹g/ω². See docs/solver.md.
/// @param g  gradient over the free DOFs;  @param factor  c (dynamic) or 1/ω² (quasi-static)
/// Where the potential is a process's part, the sum over the processes of their counted DOFs.
double residual_measure(const MechanicalSystem& system, const VecX& g, double factor);

/// aᵀb of two free vectors; where the potential is a process's part, summed over the
/// processes' counted DOFs (MechanicalSystem::counted_free_dofs), the same on every process.
double free_dot(const MechanicalSystem& system, const VecX& a, const VecX& b);
/// Whether a free vector is finite; where the potential is a process's part, on the DOFs the
/// processes count (held entries are their owners'), the same answer on every process.
bool free_all_finite(const MechanicalSystem& system, const VecX& a);
/// total += the processes' sum of each one's `part` (3#V) of a step objective's gradient, where
/// the potential is a process's part: on the entries the process holds where it holds some
/// alone (held_free_dofs), everywhere otherwise.
void add_part_sums(const MechanicalSystem& system, const VecX& part, VecX& total);
/// Marks the entries of a free vector that the process does not hold NaN (held_free_dofs; a
/// no-op where it holds them all): a solve's result, whose other entries are not current.
void forget_unheld(const MechanicalSystem& system, VecX& free);
/// Whether a state (3#V positions and velocities) is finite and within `limit` of the rest
/// positions (no limit where rest_positions is null); where the potential is a process's part,
/// on the vertices the processes count, the same answer on every process.
bool state_within(const MechanicalSystem& system, const VecX& q, const VecX& v, double limit);
/// The RMS of a 3#V vector's entries; where the potential is a process's part, over the
/// vertices the processes count, summed over them (the same on every process).
double full_rms(const MechanicalSystem& system, const VecX& a);

}  // namespace sinew::time_integration
