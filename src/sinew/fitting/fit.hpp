#pragma once
/// @file
/// Fitting Young's moduli to probe measurements: Levenberg–Marquardt on the residuals of a
/// ProbeProblem in θ = log E (moduli stay positive), with the exact Jacobian, Gauss–Newton
/// uncertainties and a leave-one-measurement-out validation (docs/fitting.md).

#include <filesystem>
#include <vector>

#include <sinew/fitting/probe_problem.hpp>

namespace sinew::fitting {

struct FitOptions {
    int max_iterations = 30;
    double step_tolerance = 1e-5;   ///< stop when max |Δθ| < this (relative change of E)
    double cost_tolerance = 1e-8;   ///< stop when an accepted step lowers the cost by less than this fraction
    bool leave_one_out = true;      ///< also fit with each measurement left out and predict it
};

struct FitIteration {
    int iteration = 0;
    double cost = 0;    ///< ½‖r‖² after the iteration
    double lambda = 0;  ///< Levenberg–Marquardt damping used
    bool accepted = false;
    VecX youngs_modulus;
    int simulations = 0;  ///< equilibrium solves so far
};

/// A leave-one-out prediction: fitted without measurement `measurement`, then compared with it.
struct Validation {
    int measurement = 0;
    VecX youngs_modulus;           ///< fitted without it
    double rms_marker_error = 0;   ///< RMS distance simulated − measured of its markers (length)
    double force_error = 0;        ///< simulated − measured force (N), 0 without a force
};

struct FitResult {
    VecX theta;                    ///< log E per group
    VecX youngs_modulus;           ///< exp(θ)
    VecX youngs_modulus_std;       ///< Gauss–Newton standard deviation of E (delta method)
    MatX theta_covariance;         ///< s² (JᵀJ)⁻¹, s² = ‖r‖²/(m − p)
    double residual_variance = 0;  ///< s²
    double cost = 0;
    bool converged = false;
    std::vector<FitIteration> history;
    ProbeEvaluation final_evaluation;  ///< residuals at the fit, with results per measurement
    std::vector<Validation> validation;
    int simulations = 0;           ///< equilibrium solves of the whole fit, validation included
    double wall_seconds = 0;
};

/// Fits the problem's Young's moduli starting from its initial_theta(). `which` restricts the
/// fit to some measurements (all when empty).
FitResult fit(ProbeProblem& problem, const FitOptions& options, const std::vector<int>& which = {});

/// Writes the fit into `directory` (atomically, file by file): summary.json, parameters.csv,
/// cost_history.csv, residuals.csv (per marker, in the scene's length unit), validation.csv,
/// fitted_parameters.vtu (cell fields youngs_modulus, youngs_modulus_std, group) and the fitted
/// equilibrium of each measurement as fitted_<name>.vtu (point field displacement).
void write_fit(const std::filesystem::path& directory, const ProbeProblem& problem, const FitResult& result);

}  // namespace sinew::fitting
