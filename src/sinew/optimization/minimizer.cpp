#include <sinew/optimization/minimizer.hpp>

#include <chrono>
#include <algorithm>
#include <cmath>

#include <fmt/ranges.h>

#include <sinew/common/error.hpp>
#include <sinew/optimization/conjugate_gradient.hpp>
#include <sinew/optimization/line_search.hpp>

namespace sinew::optimization {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point start)
{
    return std::chrono::duration<double>(Clock::now() - start).count();
}

}  // namespace

const char* to_string(MinimizeStatus status)
{
    switch (status) {
    case MinimizeStatus::CONVERGED: return "converged";
    case MinimizeStatus::ROUNDOFF_LIMITED: return "roundoff_limited";
    case MinimizeStatus::MAX_ITERATIONS: return "max_iterations";
    case MinimizeStatus::LINE_SEARCH_FAILED: return "line_search_failed";
    case MinimizeStatus::NOT_FINITE: return "not_finite";
    }
    return "unknown";
}

void validate(const OptimizerSettings& s)
{
    auto require = [](bool ok, const char* name, double value, const char* rule) {
        if (!ok || std::isnan(value)) fail("solver setting {} = {} is invalid: {}", name, value, rule);
    };
    require(s.tolerance > 0, "tolerance", s.tolerance, "must be > 0");
    require(s.relative_tolerance >= 0 && s.relative_tolerance < 1, "relative_tolerance",
            s.relative_tolerance, "must be in [0, 1)");
    require(s.max_iterations >= 1, "max_iterations", s.max_iterations, "must be ≥ 1");
    require(s.roundoff_stall_iterations >= 1, "roundoff_stall_iterations", s.roundoff_stall_iterations, "must be ≥ 1");
    const LineSearchSettings& ls = s.line_search;
    require(ls.alpha_max > 0, "line_search.alpha_max", ls.alpha_max, "must be > 0");
    require(ls.sufficient_decrease > 0 && ls.sufficient_decrease < 1,
            "line_search.sufficient_decrease", ls.sufficient_decrease, "must be in (0, 1)");
    require(ls.shrink > 0 && ls.shrink < 1, "line_search.shrink", ls.shrink, "must be in (0, 1)");
    require(ls.alpha_min > 0 && ls.alpha_min < ls.alpha_max, "line_search.alpha_min", ls.alpha_min,
            "must be in (0, alpha_max)");
    require(ls.roundoff_factor >= 0, "line_search.roundoff_factor", ls.roundoff_factor, "must be ≥ 0");
    require(s.reuse_max_cg_iterations >= 1, "reuse_max_cg_iterations", s.reuse_max_cg_iterations, "must be ≥ 1");
    require(s.forcing_max > 0 && s.forcing_max < 1, "forcing_max", s.forcing_max, "must be in (0, 1)");
    require(s.cg_max_iterations >= 1, "cg_max_iterations", s.cg_max_iterations, "must be ≥ 1");
    auto names = available_linear_solvers();
    for (std::string& name : registrable_linear_solvers()) names.push_back(std::move(name));
    if (std::find(names.begin(), names.end(), s.linear_solver) == names.end())
        fail("unknown linear solver '{}'; available: {}", s.linear_solver, fmt::join(names, ", "));
}

Minimizer::Minimizer(OptimizerSettings settings) { set_settings(std::move(settings)); }

void Minimizer::set_settings(OptimizerSettings settings)
{
    validate(settings);
    m_settings = std::move(settings);
    m_solver_name.clear();
    m_solver.reset();
    m_factor_valid = false;
    m_analyzed_version = -1;
}

bool Minimizer::factorize_and_solve(Objective& objective, const VecX& x, const VecX& g, VecX& d,
                                    IterationRecord& record, MinimizeReport& report)
{
    if (!m_solver) m_solver = make_linear_solver(m_solver_name);
    if (objective.pattern_version() != m_analyzed_version || m_H.rows() != m_analyzed_size ||
        m_H.nonZeros() != m_analyzed_nonzeros) {
        m_solver->analyze_pattern(m_H);
        m_analyzed_version = objective.pattern_version();
        m_analyzed_size = m_H.rows();
        m_analyzed_nonzeros = m_H.nonZeros();
    }
    // Factors m_H and solves with it: a solver may learn only while solving that m_H is not
    // positive definite.
    const auto factorize = [&] {
        ++report.factorizations;
        if (!m_solver->factorize(m_H)) return false;
        d = m_solver->solve(-g);
        return !m_solver->solve_found_indefinite();
    };
    bool factored = factorize();
    record.direction = DirectionKind::NEWTON;
    if (!factored && objective.convexified_hessian(x, m_H)) {
        factored = factorize();
        record.direction = DirectionKind::CONVEXIFIED_NEWTON;
        ++report.convexified;
    }
    if (!factored) {
        // Not positive definite even so (a free rigid mode in a quasi-static solve): shift the
        // spectrum by δ·I, growing δ from a tiny fraction of the mean diagonal until the
        // factorization succeeds.
        const double mean_diagonal = std::max(m_solver->mean_abs_diagonal(m_H), 1e-300);
        double delta = 1e-10 * mean_diagonal;
        double added = 0;
        for (int attempt = 0; attempt < 6 && !factored; ++attempt) {
            m_solver->add_to_diagonal(m_H, delta - added);
            added = delta;
            factored = factorize();
            delta *= 100;
        }
        record.direction = DirectionKind::REGULARIZED_NEWTON;
        ++report.solve_fallbacks;
    }
    m_factor_valid = factored;
    if (!factored) return false;
    return objective.all_finite(d) && objective.dot(d, g) < 0;
}

bool Minimizer::iterative_solve(Objective& objective, const VecX& x, const VecX& g, double eta, VecX& d,
                                IterationRecord& record, MinimizeReport& report)
{
    record.direction = DirectionKind::ITERATIVE;
    for (int attempt = 0; attempt < 2; ++attempt) {
        const BlockJacobi preconditioner(m_H);
        d.setZero(g.size());
        const CgResult cg = preconditioned_cg(
            m_H, -g, [&](const VecX& r, VecX& z) { preconditioner.apply(r, z); }, d, eta,
            m_settings.cg_max_iterations);
        record.cg_iterations += cg.iterations;
        report.cg_iterations += cg.iterations;
        // CG from zero gives descent directions at every iterate of an SPD system, so even an
        // unconverged direction is usable; negative curvature means H is not SPD.
        if (!cg.negative_curvature) return cg.iterations > 0 && objective.all_finite(d) && objective.dot(d, g) < 0;
        if (attempt > 0 || !objective.convexified_hessian(x, m_H)) break;
        record.direction = DirectionKind::CONVEXIFIED_NEWTON;
        ++report.convexified;
    }
    return false;
}

bool Minimizer::newton_direction(Objective& objective, const VecX& x, const VecX& g, double eta, VecX& d,
                                 IterationRecord& record, MinimizeReport& report)
{
    const auto start = Clock::now();
    bool usable = false;
    if (m_solver_name == "pcg") {
        usable = iterative_solve(objective, x, g, eta, d, record, report);
    } else {
        bool solved = false;
        if (m_settings.reuse_factorization && m_factor_valid && m_H.rows() == m_analyzed_size &&
            m_H.nonZeros() == m_analyzed_nonzeros && objective.pattern_version() == m_analyzed_version) {
            // The last factorization, of an earlier H, preconditions CG on this H.
            d.setZero(g.size());
            const CgResult cg = preconditioned_cg(
                m_H, -g, [&](const VecX& r, VecX& z) { z = m_solver->solve(r); }, d, eta,
                m_settings.reuse_max_cg_iterations);
            record.cg_iterations += cg.iterations;
            report.cg_iterations += cg.iterations;
            if (cg.converged && objective.all_finite(d) && objective.dot(d, g) < 0) {
                record.direction = DirectionKind::REUSED_FACTORIZATION;
                solved = usable = true;
            }
        }
        if (!solved) usable = factorize_and_solve(objective, x, g, d, record, report);
    }
    report.solve_seconds += seconds_since(start);
    return usable;
}

MinimizeReport Minimizer::minimize(Objective& objective, VecX& x)
{
    MinimizeReport report = iterate(objective, x);
    objective.end_minimization(x);
    return report;
}

MinimizeReport Minimizer::iterate(Objective& objective, VecX& x)
{
    MinimizeReport report;
    const int n = objective.num_variables();
    if (x.size() != n) fail("minimize: x has {} entries, the objective has {} variables", x.size(), n);

    if (m_solver_name.empty()) {
        m_solver_name = m_settings.linear_solver;
        if (m_solver_name == "auto") m_solver_name = n >= AUTO_ITERATIVE_THRESHOLD ? "pcg" : "cholmod";
    }
    VecX g(n), d(n), x_new(n);
    double E = objective.value(x);
    double threshold = m_settings.tolerance;
    int stalled = 0;  // consecutive round-off-regime iterations without real progress
    for (int iteration = 0;; ++iteration) {
        const auto assembly_start = Clock::now();
        if (m_settings.method == DescentMethod::NEWTON)
            objective.gradient_hessian(x, g, m_H);
        else
            objective.gradient(x, g);
        report.assembly_seconds += seconds_since(assembly_start);

        const double measure = objective.stopping_measure(x, g);
        report.energy = E;
        report.measure = measure;
        if (iteration == 0) {
            report.initial_measure = measure;
            threshold = std::max(m_settings.tolerance, m_settings.relative_tolerance * measure);
            if (!std::isfinite(E) || !std::isfinite(measure)) {
                report.status = MinimizeStatus::NOT_FINITE;
                report.message = fmt::format("objective is not finite at the initial guess "
                                             "(energy {}, gradient measure {})", E, measure);
                return report;
            }
        }
        if (measure <= threshold) {
            report.status = MinimizeStatus::CONVERGED;
            return report;
        }
        // Newton converges quadratically until round-off stops it; a run of steps judged on the
        // gradient that no longer halve the measure means it has stopped. (Gradient descent
        // converges linearly, so slow progress is normal there.)
        if (m_settings.method == DescentMethod::NEWTON && !report.history.empty()) {
            const IterationRecord& last = report.history.back();
            stalled = (last.accepted_on_gradient && measure > 0.5 * last.measure) ? stalled + 1 : 0;
            if (stalled >= m_settings.roundoff_stall_iterations) {
                report.status = MinimizeStatus::ROUNDOFF_LIMITED;
                report.message = fmt::format("stalled at the round-off level: gradient measure {:.3e} does not "
                                             "fall below the tolerance {:.3e} in double precision",
                                             measure, threshold);
                return report;
            }
        }
        if (iteration >= m_settings.max_iterations) {
            report.status = MinimizeStatus::MAX_ITERATIONS;
            report.message = fmt::format("not converged after {} iterations: gradient measure {:.3e} "
                                         "> tolerance {:.3e}", iteration, measure, threshold);
            return report;
        }

        IterationRecord record;
        record.energy = E;
        record.measure = measure;
        bool have_direction = false;
        if (m_settings.method == DescentMethod::NEWTON) {
            const double ratio = report.initial_measure > 0 ? measure / report.initial_measure : 1.0;
            const double eta = std::clamp(std::sqrt(ratio), 1e-10, m_settings.forcing_max);
            have_direction = newton_direction(objective, x, g, eta, d, record, report);
        }
        if (!have_direction) {
            if (m_settings.method == DescentMethod::NEWTON) ++report.solve_fallbacks;
            d = -g;
            record.direction = DirectionKind::GRADIENT;
        }

        const auto search_start = Clock::now();
        LineSearchResult step =
            backtracking_line_search(objective, x, E, g, measure, d, m_settings.line_search, x_new);
        if (!step.accepted && record.direction != DirectionKind::GRADIENT) {
            // A Newton step no α accepts: try steepest descent before giving up.
            d = -g;
            record.direction = DirectionKind::GRADIENT;
            ++report.solve_fallbacks;
            const int earlier = step.backtracks;
            step = backtracking_line_search(objective, x, E, g, measure, d, m_settings.line_search, x_new);
            step.backtracks += earlier;
        }
        report.line_search_seconds += seconds_since(search_start);
        record.backtracks = step.backtracks;
        report.backtracks += step.backtracks;
        if (!step.accepted) {
            report.history.push_back(record);
            report.status = MinimizeStatus::LINE_SEARCH_FAILED;
            report.message = fmt::format("line search found no acceptable step at iteration {} "
                                         "(α < {:.1e}; energy {:.6e}, gradient measure {:.3e})",
                                         iteration, m_settings.line_search.alpha_min, E, measure);
            return report;
        }
        record.alpha = step.alpha;
        record.accepted_on_gradient = step.accepted_on_gradient;
        report.history.push_back(record);
        x.swap(x_new);
        E = step.energy;
        report.iterations = iteration + 1;
    }
}

}  // namespace sinew::optimization
