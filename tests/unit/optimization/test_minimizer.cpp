#include <sinew/optimization/minimizer.hpp>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include <sinew/common/error.hpp>
#include <sinew/optimization/conjugate_gradient.hpp>
#include <sinew/optimization/linear_solver.hpp>

#include "unit/optimization/analytic_problems.hpp"

namespace sinew::optimization {
namespace {

using testing::LambdaObjective;

std::vector<LambdaObjective> problems()
{
    return {testing::quadratic_problem(12, 3), testing::rosenbrock_problem(8),
            testing::barrier_problem(6), testing::roundoff_problem(10)};
}

struct Configuration {
    DescentMethod method;
    std::string linear_solver;
    LineSearchSettings line_search;
    std::string label;
    bool reuse_factorization = false;
};

std::vector<Configuration> configurations()
{
    LineSearchSettings standard;
    LineSearchSettings aggressive;
    aggressive.shrink = 0.8;
    aggressive.sufficient_decrease = 0.3;
    LineSearchSettings long_steps;
    long_steps.alpha_max = 2.0;
    std::vector<Configuration> list;
    for (const std::string& solver : available_linear_solvers()) {
        list.push_back({DescentMethod::NEWTON, solver, standard, "newton/" + solver + "/standard"});
        list.push_back({DescentMethod::NEWTON, solver, aggressive, "newton/" + solver + "/aggressive"});
        list.push_back({DescentMethod::NEWTON, solver, long_steps, "newton/" + solver + "/alpha_max=2"});
        if (is_direct_solver(solver))
            list.push_back({DescentMethod::NEWTON, solver, standard, "newton/" + solver + "/reuse", true});
    }
    list.push_back({DescentMethod::GRADIENT_DESCENT, "cholmod", standard, "gradient/standard"});
    list.push_back({DescentMethod::GRADIENT_DESCENT, "cholmod", aggressive, "gradient/aggressive"});
    return list;
}

// Every descent method × line search × linear solver reaches the known minimum of every
// analytic problem.
TEST(Minimizer, EveryConfigurationFindsKnownMinima)
{
    for (const Configuration& config : configurations()) {
        for (LambdaObjective problem : problems()) {
            OptimizerSettings settings;
            settings.method = config.method;
            settings.linear_solver = config.linear_solver;
            settings.line_search = config.line_search;
            settings.reuse_factorization = config.reuse_factorization;
            settings.tolerance = 1e-9;
            const bool gradient = config.method == DescentMethod::GRADIENT_DESCENT;
            settings.max_iterations = gradient ? 200000 : 200;
            if (gradient && problem.label == "rosenbrock") continue;  // ~10⁶ iterations for GD
            Minimizer minimizer(settings);
            VecX x = problem.start;
            const MinimizeReport report = minimizer.minimize(problem, x);
            SCOPED_TRACE(config.label + " on " + problem.label);
            ASSERT_TRUE(report.converged()) << report.message;
            EXPECT_LT((x - problem.minimizer).norm(), 1e-6 * (1 + problem.minimizer.norm()));
            // Energy never rises across accepted steps (beyond the problem's own noise).
            for (std::size_t i = 1; i < report.history.size(); ++i)
                EXPECT_LE(report.history[i].energy, report.history[i - 1].energy + 1e-9);
        }
    }
}

// Reusing a factorization across minimizations (time steps) replaces factorizations by a few
// CG iterations and reaches the same minimizer.
TEST(Minimizer, FactorizationReuseSkipsFactorizationsAndKeepsTheAnswer)
{
    LambdaObjective problem = testing::barrier_problem(30);
    OptimizerSettings settings;
    settings.tolerance = 1e-12;
    Minimizer every_time(settings);
    settings.reuse_factorization = true;
    Minimizer reusing(settings);
    int factorizations_every = 0, factorizations_reuse = 0, cg = 0;
    for (double start : {5.0, 4.0, 3.0, 2.5}) {
        VecX a = VecX::Constant(30, start), b = a;
        const MinimizeReport r1 = every_time.minimize(problem, a);
        const MinimizeReport r2 = reusing.minimize(problem, b);
        ASSERT_TRUE(r1.converged() && r2.converged()) << r1.message << r2.message;
        EXPECT_LT((a - b).norm(), 1e-9);
        factorizations_every += r1.factorizations;
        factorizations_reuse += r2.factorizations;
        cg += r2.cg_iterations;
    }
    EXPECT_LT(factorizations_reuse, factorizations_every / 2);
    EXPECT_GT(cg, 0);
}

TEST(ConjugateGradient, SolvesAnSpdSystemAndDetectsNegativeCurvature)
{
    LambdaObjective problem = testing::quadratic_problem(40, 5);
    const SparseMatrix A = testing::upper_sparse(problem.d2f(problem.start));
    const VecX b = VecX::LinSpaced(40, -1, 1);
    VecX x;
    const BlockJacobi jacobi(A);
    const CgResult result = preconditioned_cg(A, b, [&](const VecX& r, VecX& z) { jacobi.apply(r, z); }, x, 1e-12, 200);
    ASSERT_TRUE(result.converged);
    VecX Ax;
    symmetric_multiply(A, x, Ax);
    EXPECT_LT((Ax - b).norm(), 1e-11 * b.norm());
    MatX indefinite = MatX::Identity(6, 6);
    indefinite(2, 2) = -1;
    VecX y;
    const CgResult bad = preconditioned_cg(testing::upper_sparse(indefinite), VecX::Ones(6),
                                           [](const VecX& r, VecX& z) { z = r; }, y, 1e-12, 20);
    EXPECT_TRUE(bad.negative_curvature);
}

TEST(Minimizer, NewtonOnAQuadraticTakesOneStep)
{
    LambdaObjective problem = testing::quadratic_problem(20, 11);
    Minimizer minimizer;
    VecX x = problem.start;
    const MinimizeReport report = minimizer.minimize(problem, x);
    ASSERT_TRUE(report.converged());
    EXPECT_EQ(report.iterations, 1);
    EXPECT_EQ(report.history[0].direction, DirectionKind::NEWTON);
    EXPECT_EQ(report.history[0].alpha, 1.0);
}

TEST(Minimizer, NewtonConvergesQuadraticallyNearTheSolution)
{
    LambdaObjective problem = testing::barrier_problem(5);
    problem.start = VecX::Constant(5, 1.6);  // inside the basin where full steps are taken
    OptimizerSettings settings;
    settings.tolerance = 1e-14;
    Minimizer minimizer(settings);
    VecX x = problem.start;
    const MinimizeReport report = minimizer.minimize(problem, x);
    ASSERT_TRUE(report.converged()) << report.message;
    std::vector<double> r;
    for (const auto& record : report.history) r.push_back(record.measure);
    r.push_back(report.measure);
    ASSERT_GE(r.size(), 4u);
    // r_{k+1} ≤ C r_k² with a modest C on the iterations above round-off.
    int quadratic_steps = 0;
    for (std::size_t k = 0; k + 1 < r.size(); ++k) {
        if (r[k] > 1e-1 || r[k + 1] < 1e-15) continue;  // pre-asymptotic, or exact
        EXPECT_LT(r[k + 1], 10 * r[k] * r[k]) << "step " << k << ": " << r[k] << " → " << r[k + 1];
        ++quadratic_steps;
    }
    EXPECT_GE(quadratic_steps, 2);
}

TEST(Minimizer, NewtonDirectionsAreDescentDirectionsAndEnergyDecreases)
{
    LambdaObjective problem = testing::rosenbrock_problem(10);
    problem.start = VecX::NullaryExpr(10, [](Eigen::Index i) { return i % 2 == 0 ? 0.0 : 1.0; });
    Minimizer minimizer;
    VecX x = problem.start;
    const MinimizeReport report = minimizer.minimize(problem, x);
    ASSERT_TRUE(report.converged()) << report.message;
    for (std::size_t i = 1; i < report.history.size(); ++i)
        EXPECT_LT(report.history[i].energy, report.history[i - 1].energy);
    // Rosenbrock's Hessian is indefinite at the start: the report must say it regularized.
    EXPECT_GT(report.solve_fallbacks, 0);
}

// A solver that learns only while solving whether the matrix is positive definite, and holds
// the matrix it solves with apart from the minimizer's (as PETSc's CG on the ranks' assembled
// shares does): shifts must go to its matrix, through it, and be tried on a failed solve as on
// a failed factorization.
class DefiniteOnlyWhenSolvedSolver final : public LinearSolver {
public:
    explicit DefiniteOnlyWhenSolvedSolver(int& shifts) : m_shifts(shifts) {}
    std::string_view name() const override { return "petsc"; }
    void analyze_pattern(const SparseMatrix& /*A*/) override {}
    bool factorize(const SparseMatrix& A) override
    {
        if (!m_shifted) m_held = MatX(SparseMatrix(A.selfadjointView<Eigen::Upper>()));
        m_shifted = false;
        return true;
    }
    VecX solve(const VecX& b) const override
    {
        const Eigen::LLT<MatX> cholesky(m_held);
        m_indefinite = cholesky.info() != Eigen::Success;
        return m_indefinite ? VecX::Zero(b.size()) : VecX(cholesky.solve(b));
    }
    bool solve_found_indefinite() const override { return m_indefinite; }
    double mean_abs_diagonal(const SparseMatrix& /*A*/) const override
    {
        return m_held.diagonal().cwiseAbs().mean();
    }
    void add_to_diagonal(SparseMatrix& /*A*/, double delta) override
    {
        m_held.diagonal().array() += delta;
        m_shifted = true;
        ++m_shifts;
    }

private:
    int& m_shifts;
    MatX m_held;
    bool m_shifted = false;
    mutable bool m_indefinite = false;
};

TEST(Minimizer, AMatrixFoundIndefiniteOnlyWhenSolvedIsShiftedAsAFailedFactorizationIs)
{
    LambdaObjective problem = testing::rosenbrock_problem(10);
    problem.start = VecX::NullaryExpr(10, [](Eigen::Index i) { return i % 2 == 0 ? 0.0 : 1.0; });
    const auto minimize_with = [&problem](const std::string& solver) {
        OptimizerSettings settings;
        settings.linear_solver = solver;
        Minimizer minimizer(settings);
        VecX x = problem.start;
        MinimizeReport report = minimizer.minimize(problem, x);
        EXPECT_TRUE(report.converged()) << solver << ": " << report.message;
        EXPECT_LT((x - VecX::Ones(x.size())).lpNorm<Eigen::Infinity>(), 1e-6) << solver;
        return report;
    };
    int shifts = 0;
    register_linear_solver("petsc", [&shifts] { return std::make_unique<DefiniteOnlyWhenSolvedSolver>(shifts); });
    const MinimizeReport deferred = minimize_with("petsc");
    register_linear_solver("petsc", nullptr);
    const MinimizeReport direct = minimize_with("cholmod");

    // Rosenbrock's Hessian is indefinite at the start: both regularize, the same iterations.
    ASSERT_GT(direct.solve_fallbacks, 0);
    EXPECT_EQ(deferred.solve_fallbacks, direct.solve_fallbacks);
    EXPECT_GE(shifts, deferred.solve_fallbacks);
    EXPECT_EQ(deferred.factorizations, direct.factorizations);
    ASSERT_EQ(deferred.history.size(), direct.history.size());
    for (std::size_t i = 0; i < direct.history.size(); ++i) {
        EXPECT_EQ(deferred.history[i].direction, direct.history[i].direction) << "iteration " << i;
        EXPECT_NEAR(deferred.history[i].energy, direct.history[i].energy, 1e-9 * (1 + direct.history[i].energy))
            << "iteration " << i;
    }
}

TEST(Minimizer, RoundoffRegimeDoesNotStall)
{
    LambdaObjective problem = testing::roundoff_problem(10);
    OptimizerSettings settings;
    settings.tolerance = 1e-13;
    settings.max_iterations = 60;
    {
        Minimizer minimizer(settings);
        VecX x = problem.start;
        const MinimizeReport report = minimizer.minimize(problem, x);
        ASSERT_TRUE(report.converged()) << report.message;
        bool used_gradient_test = false;
        for (const auto& record : report.history) used_gradient_test |= record.accepted_on_gradient;
        EXPECT_TRUE(used_gradient_test);
    }
    {
        // Without the round-off rule the same problem stalls: the test can tell.
        settings.line_search.roundoff_factor = 0;
        Minimizer minimizer(settings);
        VecX x = problem.start;
        EXPECT_FALSE(minimizer.minimize(problem, x).converged());
    }
}

TEST(Minimizer, BacktracksOutOfTheDomain)
{
    LambdaObjective problem = testing::barrier_problem(4);
    Minimizer minimizer;
    VecX x = problem.start;
    const MinimizeReport report = minimizer.minimize(problem, x);
    ASSERT_TRUE(report.converged());
    EXPECT_GT(report.backtracks, 0);  // full Newton steps from x = 5 leave x > 0
}

TEST(Minimizer, ReportsMaxIterationsHonestly)
{
    LambdaObjective problem = testing::rosenbrock_problem(4);
    OptimizerSettings settings;
    settings.max_iterations = 3;
    Minimizer minimizer(settings);
    VecX x = problem.start;
    const MinimizeReport report = minimizer.minimize(problem, x);
    EXPECT_EQ(report.status, MinimizeStatus::MAX_ITERATIONS);
    EXPECT_EQ(report.iterations, 3);
    EXPECT_NE(report.message.find("not converged after 3 iterations"), std::string::npos);
}

TEST(Minimizer, NonFiniteStartIsReported)
{
    LambdaObjective problem = testing::barrier_problem(3);
    Minimizer minimizer;
    VecX x = VecX::Constant(3, -1.0);
    const MinimizeReport report = minimizer.minimize(problem, x);
    EXPECT_EQ(report.status, MinimizeStatus::NOT_FINITE);
}

TEST(Minimizer, RejectsImpossibleSettings)
{
    auto expect_error = [](OptimizerSettings s, const std::string& name) {
        try {
            Minimizer minimizer(s);
            FAIL() << "accepted bad " << name;
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
        }
    };
    OptimizerSettings s;
    s.tolerance = -1;
    expect_error(s, "tolerance");
    s = {};
    s.line_search.shrink = 1.0;
    expect_error(s, "line_search.shrink");
    s = {};
    s.line_search.sufficient_decrease = 0;
    expect_error(s, "line_search.sufficient_decrease");
    s = {};
    s.max_iterations = 0;
    expect_error(s, "max_iterations");
    s = {};
    s.linear_solver = "magic";
    expect_error(s, "magic");
}

}  // namespace
}  // namespace sinew::optimization
