#pragma once
/// @file
/// Sparse symmetric positive-definite solvers with the three phases split, so the symbolic
/// analysis is done once per sparsity pattern and only the numeric factorization repeats.

#include <functional>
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

    // Matrices that are not positive definite. A direct solver learns that in factorize(); one
    // that solves iteratively on a matrix assembled from shares (PETSc's CG across ranks)
    // learns it only in solve(), and holds the assembled matrix, whose diagonal the minimizer
    // cannot read or shift through its own share. The defaults are a direct solver's.

    /// Whether the last solve() found A not positive definite (its result is then unusable).
    virtual bool solve_found_indefinite() const { return false; }
    /// Whether the last solve() gave no solution at all (an iterative solve that broke down
    /// returns zero; one stopped at its iteration cap gives its last iterate, a solution).
    virtual bool solve_broke_down() const { return false; }
    /// The mean |A_jj| of the matrix the last factorize() was given: the scale of the shifts δ·I
    /// tried on a matrix that is not positive definite.
    virtual double mean_abs_diagonal(const SparseMatrix& A) const;
    /// Adds δ to every diagonal entry of the matrix the next factorize(A) factors: of A itself
    /// by default, of the assembled matrix where A is a share of it.
    virtual void add_to_diagonal(SparseMatrix& A, double delta);
};

/// The built-in names accepted as OptimizerSettings::linear_solver, preferred first: the direct
/// "cholmod" and "eigen_ldlt", the iterative "pcg" and the size-based "auto".
std::vector<std::string> available_linear_solvers();

/// Names also accepted as OptimizerSettings::linear_solver whose solver an optional component
/// provides (register_linear_solver): "petsc", PETSc's KSP across MPI ranks (docs/distributed.md).
std::vector<std::string> registrable_linear_solvers();

/// Makes a solver of a registered name.
using LinearSolverFactory = std::function<std::unique_ptr<LinearSolver>()>;

/// Lets a component outside this module provide the solver of a name of
/// registrable_linear_solvers(); an empty factory removes it again. Throws Error for another name.
void register_linear_solver(const std::string& name, LinearSolverFactory factory);

/// True for the names make_linear_solver() accepts.
bool is_direct_solver(std::string_view name);

/// "cholmod" (supernodal Cholesky, SuiteSparse), "eigen_ldlt" (Eigen's simplicial LDLᵀ), or a
/// registered one ("petsc"). Throws Error naming the available direct solvers if unknown, and
/// saying how to get it when a registrable one is not registered.
std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name);

}  // namespace sinew::optimization
