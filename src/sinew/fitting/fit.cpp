#include <sinew/fitting/fit.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <sinew/common/atomic_file.hpp>
#include <sinew/common/error.hpp>
#include <sinew/output/vtu_writer.hpp>

namespace sinew::fitting {
namespace {

namespace fs = std::filesystem;

double half_squared_norm(const VecX& r)
{
    return 0.5 * r.squaredNorm();
}

/// JᵀJ and Jᵀr of the whole objective: the data part dense, the regularizer's sparse.
void normal_equations(const FitObjective& objective, MatX& A, VecX& b)
{
    const ProbeEvaluation& data = objective.data;
    const Eigen::Index m = data.residuals.size();
    A = data.jacobian.transpose() * data.jacobian;
    b = data.jacobian.transpose() * data.residuals;
    if (objective.regularizer_jacobian != nullptr) {
        const Eigen::SparseMatrix<double>& R = *objective.regularizer_jacobian;
        A += MatX(R.transpose() * R);
        b += R.transpose() * objective.residuals.tail(objective.residuals.size() - m);
    }
}

/// Levenberg–Marquardt (Marquardt's diagonal scaling) from theta0 over the measurements `which`.
FitResult levenberg_marquardt(ProbeProblem& problem, const Regularizer* regularizer, const FitOptions& options,
                              const std::vector<int>& which, const VecX& theta0)
{
    FitResult result;
    VecX theta = theta0;
    FitObjective current = evaluate_objective(problem, regularizer, theta, true, which);
    result.back_solves += current.data.back_solves;
    double cost = half_squared_norm(current.residuals);
    double lambda = 1e-3;
    result.history.push_back({0, cost, 0, true, problem.parameter_values(theta), problem.simulations()});
    const int p = problem.num_parameters();
    MatX A;
    VecX b;
    normal_equations(current, A, b);
    for (int iteration = 1; iteration <= options.max_iterations; ++iteration) {
        MatX damped = A;
        for (int k = 0; k < p; ++k) damped(k, k) += lambda * std::max(A(k, k), 1e-12);
        VecX step = -damped.ldlt().solve(b);
        // A step of more than a factor e² in a modulus is cut back: the equilibria in between
        // are what the linearization was taken from.
        const double largest = step.cwiseAbs().maxCoeff();
        if (largest > 2) step *= 2 / largest;
        const VecX trial_theta = theta + step;
        FitObjective trial;
        bool solved = true;
        try {
            trial = evaluate_objective(problem, regularizer, trial_theta, true, which);
            result.back_solves += trial.data.back_solves;
        } catch (const Error&) {
            solved = false;  // a modulus too far off to find equilibrium: a shorter step
        }
        const double trial_cost = solved ? half_squared_norm(trial.residuals) : std::numeric_limits<double>::infinity();
        const bool accepted = trial_cost < cost;
        if (accepted) {
            const double decrease = cost - trial_cost;
            theta = trial_theta;
            current = std::move(trial);
            normal_equations(current, A, b);
            cost = trial_cost;
            lambda = std::max(lambda / 3, 1e-9);
            result.history.push_back({iteration, cost, lambda, true, problem.parameter_values(theta), problem.simulations()});
            if (step.cwiseAbs().maxCoeff() < options.step_tolerance || decrease <= options.cost_tolerance * cost) {
                result.converged = true;
                break;
            }
        } else {
            lambda *= 4;
            result.history.push_back({iteration, cost, lambda, false, problem.parameter_values(theta), problem.simulations()});
            if (step.cwiseAbs().maxCoeff() < options.step_tolerance) {
                result.converged = true;  // no lower cost within round-off of the minimum
                break;
            }
        }
    }
    result.theta = theta;
    result.youngs_modulus = problem.parameter_values(theta);
    result.cost = cost;
    const ProbeEvaluation& data = current.data;
    result.data_cost = half_squared_norm(data.residuals);
    result.regularization_cost = cost - result.data_cost;
    // Gauss–Newton: Cov(θ) = s² (JᵀJ + R)⁻¹, R the regularizer's JᵀJ. With R the data fix
    // p_eff = tr((JᵀJ + R)⁻¹ JᵀJ) parameters, the degrees of freedom the residual variance
    // loses.
    const Eigen::LDLT<MatX> factor(A);
    const MatX A_inverse = factor.solve(MatX::Identity(p, p));
    const MatX data_A = data.jacobian.transpose() * data.jacobian;
    result.effective_parameters = regularizer ? (A_inverse.cwiseProduct(data_A)).sum() : static_cast<double>(p);
    const double m = static_cast<double>(data.residuals.size());
    result.residual_variance =
        m > result.effective_parameters ? data.residuals.squaredNorm() / (m - result.effective_parameters) : 0.0;
    result.theta_covariance = result.residual_variance * A_inverse;
    result.youngs_modulus_std = problem.parameter_std(theta, result.theta_covariance.diagonal().array().max(0.0).sqrt());
    result.final_evaluation = std::move(current.data);
    return result;
}

std::string number(double value)
{
    return fmt::format("{:.10g}", value);
}

}  // namespace

MatX FitObjective::jacobian() const
{
    if (data.jacobian.size() == 0) return {};
    const Eigen::Index m = data.jacobian.rows();
    MatX J = MatX::Zero(residuals.size(), data.jacobian.cols());
    J.topRows(m) = data.jacobian;
    if (regularizer_jacobian != nullptr) J.bottomRows(residuals.size() - m) = MatX(*regularizer_jacobian);
    return J;
}

FitObjective evaluate_objective(ProbeProblem& problem, const Regularizer* regularizer, const VecX& theta,
                                bool with_jacobian, const std::vector<int>& which)
{
    FitObjective objective;
    objective.data = problem.evaluate(theta, with_jacobian, which);
    if (regularizer == nullptr || regularizer->num_residuals() == 0) {
        objective.residuals = objective.data.residuals;
        return objective;
    }
    const VecX r = regularizer->residuals(theta);
    objective.residuals.resize(objective.data.residuals.size() + r.size());
    objective.residuals << objective.data.residuals, r;
    objective.regularizer_jacobian = &regularizer->jacobian();
    return objective;
}

std::unique_ptr<Regularizer> make_regularizer(const ProbeProblem& problem, const FitOptions& options)
{
    const std::vector<int> own = problem.own_parameter_of_element();
    if (std::none_of(own.begin(), own.end(), [](int k) { return k >= 0; })) return nullptr;
    return std::make_unique<Regularizer>(problem.mesh(), own, problem.num_parameters(), problem.initial_theta(),
                                         options.smoothness, options.prior);
}

FitResult fit(ProbeProblem& problem, const FitOptions& options, const std::vector<int>& which)
{
    const auto start = std::chrono::steady_clock::now();
    const int first_simulation = problem.simulations();
    const std::unique_ptr<Regularizer> regularizer = make_regularizer(problem, options);
    FitResult result = levenberg_marquardt(problem, regularizer.get(), options, which, problem.initial_theta());
    const int num_measurements = static_cast<int>(problem.measurements().measurements.size());
    if (options.leave_one_out && num_measurements > 1) {
        for (int left_out = 0; left_out < num_measurements; ++left_out) {
            std::vector<int> others;
            for (int i = 0; i < num_measurements; ++i)
                if (i != left_out && (which.empty() || std::find(which.begin(), which.end(), i) != which.end()))
                    others.push_back(i);
            if (others.empty()) continue;
            FitOptions inner = options;
            inner.leave_one_out = false;
            const FitResult partial = levenberg_marquardt(problem, regularizer.get(), inner, others, result.theta);
            result.back_solves += partial.back_solves;
            const ProbeEvaluation prediction = problem.evaluate(partial.theta, false, {left_out});
            const Measurement& m = problem.measurements().measurements[static_cast<std::size_t>(left_out)];
            Validation v;
            v.measurement = left_out;
            v.youngs_modulus = partial.youngs_modulus;
            double sum = 0;
            for (std::size_t j = 0; j < m.markers.size(); ++j)
                sum += (prediction.results[0].marker_positions[j] - m.markers[j].measured).squaredNorm();
            v.rms_marker_error = m.markers.empty() ? 0.0 : std::sqrt(sum / static_cast<double>(m.markers.size()));
            v.force_error = (m.force && m.displacement) ? prediction.results[0].force - *m.force : 0.0;
            result.validation.push_back(v);
        }
    }
    if (regularizer) {
        result.smoothness = options.smoothness;
        result.prior = options.prior;
    }
    result.simulations = problem.simulations() - first_simulation;
    result.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return result;
}

void write_fit(const fs::path& directory, const ProbeProblem& problem, const FitResult& result)
{
    fs::create_directories(directory);
    const std::vector<ParameterGroup>& groups = problem.groups();
    const MeasurementSet& set = problem.measurements();
    using nlohmann::json;

    std::string parameters = "group,materials,elements,initial_youngs_modulus,youngs_modulus,youngs_modulus_std\n";
    json groups_json = json::array();
    for (std::size_t k = 0; k < groups.size(); ++k) {
        std::string materials;
        for (int i : groups[k].materials) materials += (materials.empty() ? "" : " ") + std::to_string(i);
        parameters += fmt::format("{},{},{},{},{},{}\n", groups[k].name, materials, groups[k].num_elements,
                                  number(groups[k].initial_youngs_modulus), number(result.youngs_modulus[static_cast<Eigen::Index>(k)]),
                                  number(result.youngs_modulus_std[static_cast<Eigen::Index>(k)]));
        groups_json.push_back({{"name", groups[k].name},
                               {"materials", groups[k].materials},
                               {"elements", groups[k].num_elements},
                               {"quantity", groups[k].poisson_ratio ? "poisson_ratio" : "youngs_modulus"},
                               {"initial_youngs_modulus", groups[k].initial_youngs_modulus},
                               {"youngs_modulus", result.youngs_modulus[static_cast<Eigen::Index>(k)]},
                               {"youngs_modulus_std", result.youngs_modulus_std[static_cast<Eigen::Index>(k)]}});
    }
    write_file_atomically(directory / "parameters.csv", parameters);

    std::string history = "iteration,cost,lambda,accepted,simulations";
    for (const ParameterGroup& g : groups) history += g.poisson_ratio ? ",nu" : ",E_" + g.name;
    history += "\n";
    json cost_history = json::array();
    for (const FitIteration& it : result.history) {
        history += fmt::format("{},{},{},{},{}", it.iteration, number(it.cost), number(it.lambda), it.accepted ? 1 : 0,
                               it.simulations);
        for (Eigen::Index k = 0; k < it.youngs_modulus.size(); ++k) history += "," + number(it.youngs_modulus[k]);
        history += "\n";
        if (it.accepted) cost_history.push_back(it.cost);
    }
    write_file_atomically(directory / "cost_history.csv", history);

    std::string residuals = "measurement,marker,x,y,z,measured_x,measured_y,measured_z,dx,dy,dz,distance,sigma\n";
    double sum_squared = 0;
    int count = 0;
    double max_distance = 0;
    const ProbeEvaluation& e = result.final_evaluation;
    for (std::size_t i = 0; i < e.measurements.size(); ++i) {
        const Measurement& m = set.measurements[static_cast<std::size_t>(e.measurements[i])];
        for (std::size_t j = 0; j < m.markers.size(); ++j) {
            const Vec3 x = e.results[i].marker_positions[j];
            const Vec3 d = x - m.markers[j].measured;
            residuals += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", m.name, m.markers[j].id, number(x.x()),
                                     number(x.y()), number(x.z()), number(m.markers[j].measured.x()),
                                     number(m.markers[j].measured.y()), number(m.markers[j].measured.z()), number(d.x()),
                                     number(d.y()), number(d.z()), number(d.norm()), number(m.markers[j].sigma));
            sum_squared += d.squaredNorm();
            max_distance = std::max(max_distance, d.norm());
            ++count;
        }
    }
    write_file_atomically(directory / "residuals.csv", residuals);

    std::string validation = "left_out,rms_marker_error,force_error";
    for (const ParameterGroup& g : groups) validation += g.poisson_ratio ? ",nu" : ",E_" + g.name;
    validation += "\n";
    json validation_json = json::array();
    double validation_sum = 0;
    for (const Validation& v : result.validation) {
        const std::string& name = set.measurements[static_cast<std::size_t>(v.measurement)].name;
        validation += fmt::format("{},{},{}", name, number(v.rms_marker_error), number(v.force_error));
        for (Eigen::Index k = 0; k < v.youngs_modulus.size(); ++k) validation += "," + number(v.youngs_modulus[k]);
        validation += "\n";
        validation_json.push_back({{"left_out", name},
                                   {"rms_marker_error", v.rms_marker_error},
                                   {"force_error", v.force_error}});
        validation_sum += v.rms_marker_error * v.rms_marker_error;
    }
    write_file_atomically(directory / "validation.csv", validation);

    const mesh::TetMesh& mesh = problem.mesh();
    const VecXi& group = problem.group_of_element();
    output::Field E{"youngs_modulus", 1, std::vector<double>(static_cast<std::size_t>(group.size()))};
    output::Field E_std{"youngs_modulus_std", 1, std::vector<double>(static_cast<std::size_t>(group.size()))};
    for (Eigen::Index t = 0; t < group.size(); ++t) {
        const bool fitted = group[t] >= 0;
        E.values[static_cast<std::size_t>(t)] = fitted ? result.youngs_modulus[group[t]] : std::nan("");
        E_std.values[static_cast<std::size_t>(t)] = fitted ? result.youngs_modulus_std[group[t]] : std::nan("");
    }
    output::write_vtu(directory / "fitted_parameters.vtu", mesh.X, mesh.T, {}, {E, E_std},
                      {output::IntField{"group", std::vector<int>(group.begin(), group.end())}});
    for (std::size_t i = 0; i < e.measurements.size(); ++i) {
        const Measurement& m = set.measurements[static_cast<std::size_t>(e.measurements[i])];
        const VecX& x = e.results[i].x;
        Points deformed(mesh.X.rows(), 3);
        output::Field u{"displacement", 3, std::vector<double>(static_cast<std::size_t>(x.size()))};
        for (Eigen::Index v = 0; v < mesh.X.rows(); ++v)
            for (int c = 0; c < 3; ++c) {
                deformed(v, c) = x[3 * v + c];
                u.values[static_cast<std::size_t>(3 * v + c)] = x[3 * v + c] - mesh.X(v, c);
            }
        output::write_vtu(directory / fmt::format("fitted_{}.vtu", m.name), deformed, mesh.T, {u}, {E},
                          {output::IntField{"group", std::vector<int>(group.begin(), group.end())}});
    }

    json summary = {
        {"measurements", set.source.string()},
        {"parameters", groups_json},
        {"cost", result.cost},
        {"data_cost", result.data_cost},
        {"regularization_cost", result.regularization_cost},
        {"smoothness", result.smoothness},
        {"prior", result.prior},
        {"parameter_count", static_cast<int>(groups.size())},
        {"effective_parameters", result.effective_parameters},
        {"cost_history", cost_history},
        {"converged", result.converged},
        {"iterations", static_cast<int>(result.history.size()) - 1},
        {"residual_variance", result.residual_variance},
        {"markers", count},
        {"rms_marker_residual", count > 0 ? std::sqrt(sum_squared / count) : 0.0},
        {"max_marker_residual", max_distance},
        {"leave_one_out_rms_marker_error",
         result.validation.empty() ? 0.0 : std::sqrt(validation_sum / static_cast<double>(result.validation.size()))},
        {"leave_one_out", validation_json},
        {"simulations", result.simulations},
        {"back_solves", result.back_solves},
        {"wall_seconds", result.wall_seconds},
    };
    write_file_atomically(directory / "summary.json", summary.dump(2) + "\n");
}

}  // namespace sinew::fitting
