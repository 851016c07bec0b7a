#pragma once
/// @file
/// What a minimization did, iteration by iteration. Nothing is hidden: every fallback and
/// failure is recorded here and reported by the caller.

#include <string>
#include <vector>

namespace sinew::optimization {

enum class MinimizeStatus {
    CONVERGED,           ///< the stopping test passed
    ROUNDOFF_LIMITED,    ///< stalled in the round-off regime above the tolerance: as converged
                         ///< as double precision allows here (the tolerance is too tight)
    MAX_ITERATIONS,      ///< the iteration cap was reached first
    LINE_SEARCH_FAILED,  ///< no acceptable step down to α_min
    NOT_FINITE,          ///< the objective or its gradient was NaN/∞ at the start
};

const char* to_string(MinimizeStatus status);

/// Which direction an iteration used.
enum class DirectionKind {
    NEWTON,              ///< H d = −g solved as is
    CONVEXIFIED_NEWTON,  ///< the objective's convexified (projected) Hessian was needed
    REUSED_FACTORIZATION,  ///< CG preconditioned by an earlier factorization
    ITERATIVE,           ///< CG with the block-Jacobi preconditioner
    REGULARIZED_NEWTON,  ///< H + δI needed to factorize
    GRADIENT,            ///< −g (by choice, or because the solve failed)
};

struct IterationRecord {
    double energy = 0;           ///< E at the start of the iteration
    double measure = 0;          ///< stopping measure at the start of the iteration
    double alpha = 0;            ///< accepted step length
    int backtracks = 0;          ///< line-search halvings
    int cg_iterations = 0;
    DirectionKind direction = DirectionKind::NEWTON;
    bool accepted_on_gradient = false;  ///< round-off regime: accepted by the gradient test
};

struct MinimizeReport {
    MinimizeStatus status = MinimizeStatus::MAX_ITERATIONS;
    int iterations = 0;       ///< iterations taken (steps accepted)
    int backtracks = 0;       ///< total over iterations
    double energy = 0;        ///< E at the returned x
    double measure = 0;       ///< stopping measure at the returned x
    double initial_measure = 0;
    int convexified = 0;      ///< iterations that needed the convexified Hessian
    int factorizations = 0;   ///< numeric factorizations
    int cg_iterations = 0;    ///< conjugate-gradient iterations (reuse or "pcg")
    int solve_fallbacks = 0;  ///< iterations that regularized or fell back to −g
    double assembly_seconds = 0;
    double solve_seconds = 0;  ///< factorization and solves
    double line_search_seconds = 0;
    std::vector<IterationRecord> history;
    std::string message;      ///< what went wrong, in words, when not CONVERGED

    bool converged() const
    {
        return status == MinimizeStatus::CONVERGED || status == MinimizeStatus::ROUNDOFF_LIMITED;
    }
};

}  // namespace sinew::optimization
