#pragma once
/// @file
/// A dissipation term of the implicit step objectives: D(v) = ½ s vᵀ C v over the full
/// velocity v (3#V, prescribed DOFs included), C positive semi-definite and fixed during a
/// step, s the weight of the step's potential forces (Backward Euler: s = h). The step stays
/// the minimization of one function (docs/solver.md, "Damping"). RayleighDamping is the serial
/// one; the distributed module has one whose stiffness part is spread over the ranks.

#include <span>

#include <sinew/common/types.hpp>

namespace sinew::time_integration {

class Damping {
public:
    virtual ~Damping() = default;

    /// Called by the stepper at the start of every step, before the step's objective is
    /// evaluated, with the positions qₙ there (C may depend on them).
    /// @param q  3#V positions
    virtual void begin_step(const VecX& q) = 0;
    /// D(v) = ½ s vᵀ C v for 3#V velocities v.
    virtual double value(const VecX& v, double s) const = 0;
    /// g += s C v (3#V).
    virtual void add_gradient(const VecX& v, double s, VecX& g) const = 0;
    /// Adds s C restricted to the free DOFs into `values`, the nonzeros of the step
    /// objective's free pattern (MechanicalSystem::pattern, make_matrix()).
    virtual void add_hessian(double s, std::span<double> values) const = 0;

    /// This process's part of D(v) and of s C v (part += it), where the step's potential is a
    /// process's part (MechanicalSystem::counted_vertices): the step objective sums it with the
    /// potential's and the inertia's parts in one exchange. A damping that knows no processes
    /// gives the whole, as a potential term does.
    virtual double part_value(const VecX& v, double s) const { return value(v, s); }
    virtual void add_part_gradient(const VecX& v, double s, VecX& part) const { add_gradient(v, s, part); }
};

}  // namespace sinew::time_integration
