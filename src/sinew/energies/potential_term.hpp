#pragma once
/// @file
/// A term of the potential energy V(x) of the whole mesh: elastic energy, gravity, nodal loads,
/// springs, later contact barriers. Each gives value, gradient and Hessian over all vertices,
/// assembled from its local terms. Positions x are the full 3#V DOF vector (fixed DOFs hold
/// their prescribed values); Hessians go into the free-DOF pattern (fem::HessianPattern).

#include <span>
#include <string_view>

#include <sinew/common/types.hpp>
#include <sinew/fem/hessian_pattern.hpp>
#include <sinew/materials/material.hpp>

namespace sinew::energies {

using materials::PsdProjection;

class PotentialTerm {
public:
    virtual ~PotentialTerm() = default;

    /// Short name for stats and plots ("elastic", "gravity", ...).
    virtual std::string_view name() const = 0;

    /// V_term(x); +∞ where x is inadmissible (e.g. an inverted element of a model that forbids
    /// it), so a line search rejects the step.
    virtual double value(const VecX& x) const = 0;

    /// gradient += weight·∇V_term(x) (3#V, all DOFs).
    virtual void add_gradient(const VecX& x, double weight, VecX& gradient) const = 0;

    /// gradient += weight·∇V_term(x) and values += weight·∇²V_term(x) on the free DOFs, each
    /// local Hessian projected to PSD as asked. `values` are the nonzeros of
    /// pattern.make_matrix(). Terms with a zero Hessian add nothing there.
    virtual void add_gradient_hessian(const VecX& x, double weight, VecX& gradient,
                                      const fem::HessianPattern& pattern, std::span<double> values,
                                      PsdProjection projection) const = 0;

    /// Largest α ≤ 1 such that x + α·dx stays admissible for this term (contact barriers bound
    /// it with a collision check); 1 for terms with no such constraint.
    virtual double max_step_size(const VecX& /*x*/, const VecX& /*dx*/) const { return 1.0; }

    /// Whether the term belongs to the step's end positions whatever the scheme: a contact
    /// barrier, which keeps where it is evaluated clear of the obstacles, and lagged friction,
    /// whose sliding is the step's whole displacement. A scheme that evaluates its forces
    /// within the step (implicit midpoint) evaluates these at the step's end.
    virtual bool acts_on_step_end() const { return false; }
};

}  // namespace sinew::energies
