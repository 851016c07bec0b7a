#pragma once
/// @file
/// Every constant of the optimizer, with its default written beside its name.

#include <string>

namespace sinew::optimization {

/// How each iteration picks its search direction.
enum class DescentMethod {
    NEWTON,            ///< solve H d = −g (H PSD-projected per element), fall back to −g
    GRADIENT_DESCENT,  ///< d = −g
};

/// Backtracking line search: α = min(α_max, objective's max step); accept when
/// E(x + αd) ≤ E(x) + c·α·dᵀg, else α ← p·α, until α < α_min.
struct LineSearchSettings {
    double alpha_max = 1.0;
    double sufficient_decrease = 1e-4;  ///< c (Armijo constant)
    double shrink = 0.5;                ///< p
    double alpha_min = 1e-10;
    /// Energy changes below roundoff_factor·ε·scale(E) are round-off (ε = machine epsilon).
    /// When the sufficient-decrease test cannot be resolved there, the step is accepted if
    /// the gradient's stopping measure decreases instead.
    double roundoff_factor = 1e3;
};

/// "auto" picks "pcg" at or above this many unknowns, "cholmod" below (see bench/README.md
/// for the measured crossover).
inline constexpr int AUTO_ITERATIVE_THRESHOLD = 1'500'000;

struct OptimizerSettings {
    DescentMethod method = DescentMethod::NEWTON;
    /// Converged when stopping_measure(g) ≤ max(tolerance, relative_tolerance·initial measure).
    double tolerance = 1e-8;
    double relative_tolerance = 0.0;
    int max_iterations = 100;
    /// Newton: stop as ROUNDOFF_LIMITED after this many consecutive iterations in the round-off regime
    /// (steps judged on the gradient) that each shrink the stopping measure by less than half:
    /// the tolerance is below what floating point resolves for this problem.
    int roundoff_stall_iterations = 5;
    /// Newton: linear solver name (optimization::available_linear_solvers()): a direct
    /// factorization ("cholmod", "eigen_ldlt"), conjugate gradients with a block-Jacobi
    /// preconditioner ("pcg"), or "auto" (direct below AUTO_ITERATIVE_THRESHOLD unknowns).
    std::string linear_solver = "cholmod";
    /// Direct solvers: solve with CG preconditioned by the last numeric factorization (from an
    /// earlier iteration or step) and factorize anew only when CG needs more than
    /// reuse_max_cg_iterations. Same converged answer (the stopping test is unchanged).
    bool reuse_factorization = false;
    int reuse_max_cg_iterations = 12;
    /// Inexact Newton: CG stops at ‖H d + g‖ ≤ η‖g‖ with η = min(forcing_max, √(r/r₀)), r the
    /// stopping measure (Eisenstat–Walker-like: loose far from the solution, tight near it).
    double forcing_max = 0.1;
    /// "pcg": iteration cap per Newton direction.
    int cg_max_iterations = 2000;
    LineSearchSettings line_search;
};

}  // namespace sinew::optimization
