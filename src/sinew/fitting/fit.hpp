#pragma once
/// @file
/// Fitting Young's moduli to probe measurements: Levenberg–Marquardt on the residuals of a
/// ProbeProblem in θ = log E (moduli stay positive), with the exact Jacobian, Gauss–Newton
/// uncertainties and a leave-one-measurement-out validation (docs/fitting.md).

#include <filesystem>
#include <memory>
#include <vector>

#include <Eigen/SparseCore>

#include <sinew/fitting/probe_problem.hpp>
#include <sinew/fitting/regularizer.hpp>

namespace sinew::fitting {

struct FitOptions {
    int max_iterations = 30;
    double step_tolerance = 1e-5;   ///< stop when max |Δθ| < this (relative change of E)
    double cost_tolerance = 1e-8;   ///< stop when an accepted step lowers the cost by less than this fraction
    bool leave_one_out = true;      ///< also fit with each measurement left out and predict it
    /// β and α of the Regularizer over the tets with a parameter of their own (PER_ELEMENT);
    /// without such tets there is no regularization.
    double smoothness = scene::FitSettings{}.smoothness;
    double prior = scene::FitSettings{}.prior;
};

/// The least-squares residuals a fit minimizes at one θ: the problem's data residuals, then the
/// regularizer's; cost ½‖residuals‖².
struct FitObjective {
    VecX residuals;
    ProbeEvaluation data;  ///< its residuals are the first rows; its jacobian ∂/∂θ of them
    const Eigen::SparseMatrix<double>* regularizer_jacobian = nullptr;  ///< the other rows' (null: none)
    /// The whole Jacobian, dense (residuals × parameters); empty without the data Jacobian.
    MatX jacobian() const;
};

/// Evaluates the objective of a fit over the measurements `which` (all when empty).
/// @param regularizer  the regularization term, or null
FitObjective evaluate_objective(ProbeProblem& problem, const Regularizer* regularizer, const VecX& theta,
                                bool with_jacobian, const std::vector<int>& which = {});

/// The regularizer a fit with `options` uses on `problem` (none without per-element
/// parameters). Throws Error for β or α < 0.
std::unique_ptr<Regularizer> make_regularizer(const ProbeProblem& problem, const FitOptions& options);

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
    VecX youngs_modulus;           ///< exp(θ); ν itself for a Poisson's ratio parameter (parameter_values)
    VecX youngs_modulus_std;       ///< Gauss–Newton standard deviation of each (delta method)
    MatX theta_covariance;         ///< s² (JᵀJ + R)⁻¹, s² = ‖r‖²/(m − p_eff), J and r of the data
    double residual_variance = 0;  ///< s²
    double cost = 0;               ///< data_cost + regularization_cost
    double data_cost = 0;          ///< ½‖r‖² of the data residuals
    double regularization_cost = 0;
    /// p_eff = tr((JᵀJ + R)⁻¹ JᵀJ): the parameters the data determine (p without regularization).
    double effective_parameters = 0;
    int back_solves = 0;           ///< triangular solves for Jacobians (the fit, validation included)
    double smoothness = 0;         ///< β used (0 without a regularizer)
    double prior = 0;              ///< α used (0 without a regularizer)
    bool converged = false;
    std::vector<FitIteration> history;
    ProbeEvaluation final_evaluation;  ///< residuals at the fit, with results per measurement
    std::vector<Validation> validation;
    int simulations = 0;           ///< equilibrium solves of the whole fit, validation included
    double wall_seconds = 0;
};

/// Fits the problem's Young's moduli starting from its initial_theta(). `which` restricts the
/// fit to some measurements (all when empty). Per-element parameters are regularized
/// (make_regularizer) toward smoothness and, weakly, toward the initial moduli.
FitResult fit(ProbeProblem& problem, const FitOptions& options, const std::vector<int>& which = {});

/// Writes the fit into `directory` (atomically, file by file): summary.json, parameters.csv,
/// cost_history.csv, residuals.csv (per marker, in the scene's length unit), validation.csv,
/// fitted_parameters.vtu (cell fields youngs_modulus, youngs_modulus_std, group) and the fitted
/// equilibrium of each measurement as fitted_<name>.vtu (point field displacement).
void write_fit(const std::filesystem::path& directory, const ProbeProblem& problem, const FitResult& result);

}  // namespace sinew::fitting
