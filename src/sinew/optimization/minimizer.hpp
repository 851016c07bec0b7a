#pragma once
/// @file
/// The optimizer of the course, made robust: Newton's method (or gradient descent) with a
/// backtracking line search. A Minimizer keeps the linear solver's symbolic analysis between
/// calls, so consecutive time steps of one mesh pay only numeric factorizations.
///
/// Example:
///     optimization::OptimizerSettings settings;      // Newton, tol 1e-8, CHOLMOD
///     optimization::Minimizer minimizer(settings);
///     VecX x = initial_guess;
///     optimization::MinimizeReport report = minimizer.minimize(objective, x);
///     if (!report.converged()) warn("{}", report.message);

#include <memory>

#include <sinew/optimization/linear_solver.hpp>
#include <sinew/optimization/objective.hpp>
#include <sinew/optimization/report.hpp>
#include <sinew/optimization/settings.hpp>

namespace sinew::optimization {

class Minimizer {
public:
    /// Throws Error if a setting is out of range (named in the message).
    explicit Minimizer(OptimizerSettings settings = {});

    /// Minimizes `objective` starting from x; x holds the last accepted iterate on return.
    MinimizeReport minimize(Objective& objective, VecX& x);

    const OptimizerSettings& settings() const { return m_settings; }
    /// Replaces the settings; a new linear solver drops the cached analysis.
    void set_settings(OptimizerSettings settings);

private:
    /// minimize() but for handing the last iterate to Objective::end_minimization.
    MinimizeReport iterate(Objective& objective, VecX& x);
    /// Newton direction d from H d = −g, by the configured solver; convexifies or regularizes
    /// H when it is not positive definite. Returns false when no usable direction came out
    /// (the caller then uses −g).
    bool newton_direction(Objective& objective, const VecX& x, const VecX& g, double eta, VecX& d,
                          IterationRecord& record, MinimizeReport& report);
    /// Direct path: numeric factorization (with convexification and regularization on failure).
    bool factorize_and_solve(Objective& objective, const VecX& x, const VecX& g, VecX& d,
                             IterationRecord& record, MinimizeReport& report);
    /// Iterative path: CG with block Jacobi.
    bool iterative_solve(Objective& objective, const VecX& x, const VecX& g, double eta, VecX& d,
                         IterationRecord& record, MinimizeReport& report);

    OptimizerSettings m_settings;
    std::string m_solver_name;  // the resolved solver ("auto" decided by problem size)
    std::unique_ptr<LinearSolver> m_solver;
    bool m_factor_valid = false;  // m_solver holds a factorization of an earlier H
    SparseMatrix m_H;
    int m_analyzed_version = -1;
    Eigen::Index m_analyzed_size = -1;
    Eigen::Index m_analyzed_nonzeros = -1;
};

/// Checks every setting (positive tolerances, 0 < c < 1, 0 < p < 1, α_min < α_max, ...);
/// throws Error naming the first bad one.
void validate(const OptimizerSettings& settings);

}  // namespace sinew::optimization
