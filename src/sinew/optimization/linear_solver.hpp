#pragma once
/// @file
/// Sparse symmetric positive-definite solvers with the three phases split, so the symbolic
/// analysis is done once per sparsity pattern and only the numeric factorization repeats.

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <sinew/optimization/objective.hpp>

namespace sinew::optimization {

class LinearSolver {
public:
    virtual ~LinearSolver() = default;

    virtual std::string_view name() const = 0;
    /// Symbolic analysis (ordering, elimination tree) of A's pattern (upper triangle stored).
    virtual void analyze_pattern(const SparseMatrix& A) = 0;
    /// Numeric factorization of A, whose pattern was analyzed. Returns false when A is not
    /// (numerically) positive definite.
    virtual bool factorize(const SparseMatrix& A) = 0;
    /// x = A⁻¹ b with the last successful factorization.
    virtual VecX solve(const VecX& b) const = 0;
};

/// Names accepted as OptimizerSettings::linear_solver, preferred first: the direct
/// "cholmod" and "eigen_ldlt", the iterative "pcg" and the size-based "auto".
std::vector<std::string> available_linear_solvers();

/// True for the names make_linear_solver() accepts.
bool is_direct_solver(std::string_view name);

/// "cholmod" (supernodal Cholesky, SuiteSparse) or "eigen_ldlt" (Eigen's simplicial LDLᵀ).
/// Throws Error naming the available direct solvers if unknown.
std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name);

}  // namespace sinew::optimization
