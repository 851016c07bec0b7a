#pragma once
/// @file
/// What the optimizer minimizes. The optimization module knows nothing of meshes or physics:
/// an Objective is a smooth function of n variables with a sparse Hessian.

#include <Eigen/SparseCore>

#include <sinew/common/types.hpp>

namespace sinew::optimization {

/// Sparse symmetric matrices are passed with their upper triangle stored (row ≤ column).
using SparseMatrix = Eigen::SparseMatrix<double>;

/// A function E: Rⁿ → R ∪ {+∞} to minimize.
class Objective {
public:
    virtual ~Objective() = default;

    /// n, the number of variables.
    virtual int num_variables() const = 0;

    /// E(x); +∞ outside the domain (the line search then backtracks).
    virtual double value(const VecX& x) = 0;

    /// ∇E(x), n entries.
    virtual void gradient(const VecX& x, VecX& g) = 0;

    /// ∇E(x) and a positive semi-definite approximation of ∇²E(x) (upper triangle). H keeps
    /// the sparsity pattern of the previous call unless pattern_version() changed, so a solver
    /// may reuse its symbolic analysis.
    virtual void gradient_hessian(const VecX& x, VecX& g, SparseMatrix& H) = 0;

    /// A positive semi-definite Hessian at x when the one gradient_hessian() gave does not
    /// factorize (e.g. the exact Hessian first, then one with each element's Hessian projected
    /// to PSD). Same pattern as gradient_hessian(). Returns false when there is nothing safer.
    virtual bool convexified_hessian(const VecX& /*x*/, SparseMatrix& /*H*/) { return false; }

    /// Changes whenever the Hessian's sparsity pattern changes.
    virtual int pattern_version() const { return 0; }

    /// Largest α ∈ (0, 1] such that x + α·dx is admissible (e.g. a collision-free step); the
    /// line search starts at min(α_max, this).
    virtual double max_step_size(const VecX& /*x*/, const VecX& /*dx*/) { return 1.0; }

    /// Dimensionless size of the gradient for the stopping test (default: ‖g‖₂). An objective
    /// built from physics scales it so a tolerance means the same at every mesh size and in
    /// any units (see docs/solver.md).
    virtual double stopping_measure(const VecX& /*x*/, const VecX& g) { return g.norm(); }

    /// Magnitude against which round-off in E(x) is judged (default |E(x)|). Objectives whose
    /// terms cancel (a large gravity potential against a small elastic energy) return the sum
    /// of the terms' magnitudes.
    virtual double value_scale(const VecX& x, double value) { (void)x; return std::abs(value); }

    /// aᵀb of two n-vectors (the minimizer's slopes). An objective of a body spread over
    /// processes, each holding its vectors current only on its own variables and their
    /// neighbours' (its gradients and directions are its part's), sums its processes' owned
    /// entries' products, so every process sees the same number.
    virtual double dot(const VecX& a, const VecX& b) { return a.dot(b); }
    /// Whether every entry of an n-vector is finite (for such an objective, on every process).
    virtual bool all_finite(const VecX& a) { return a.allFinite(); }
    /// Called with the minimizer's last iterate, whatever its status: such an objective marks
    /// the entries its process does not hold, which no iterate made current there.
    virtual void end_minimization(VecX& /*x*/) {}
};

}  // namespace sinew::optimization
