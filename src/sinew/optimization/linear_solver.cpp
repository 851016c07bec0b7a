#include <sinew/optimization/linear_solver.hpp>

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCholesky>

#include <algorithm>
#include <cmath>
#include <map>

#include <fmt/ranges.h>

#include <sinew/common/error.hpp>
#include <sinew/common/resources.hpp>

namespace sinew::optimization {
namespace {

/// CHOLMOD's supernodal Cholesky (the supernodes run on BLAS, so its speed is the BLAS's).
class CholmodSolver final : public LinearSolver {
public:
    CholmodSolver()
    {
        m_solver.setMode(Eigen::CholmodSupernodalLLt);
        // Not-positive-definite is an expected outcome here (handled by the caller), not
        // something CHOLMOD should print.
        m_solver.cholmod().print = 0;
    }
    std::string_view name() const override { return "cholmod"; }
    void analyze_pattern(const SparseMatrix& A) override
    {
        m_solver.analyzePattern(A);
        // The analysis knows the factor's size before any of it is allocated: a factor that
        // cannot fit fails here, with the figure, not in an allocation mid-run. Supernodes
        // store a little more than nnz(L) (relaxed amalgamation): 25% margin.
        const double nonzeros = m_solver.cholmod().lnz;
        check_memory(1.25 * sizeof(double) * nonzeros,
                     fmt::format("the Cholesky factor of the {0}×{0} Hessian ({1:.3g} nonzeros)", A.rows(), nonzeros),
                     "solver.linear_solver = \"pcg\" needs no factor, or use a coarser mesh");
    }
    bool factorize(const SparseMatrix& A) override
    {
        m_solver.factorize(A);
        return m_solver.info() == Eigen::Success;
    }
    VecX solve(const VecX& b) const override { return m_solver.solve(b); }

private:
    Eigen::CholmodDecomposition<SparseMatrix, Eigen::Upper> m_solver;
};

/// Eigen's simplicial LDLᵀ: no BLAS, the fallback when CHOLMOD is unavailable or unwanted.
class SimplicialLdltSolver final : public LinearSolver {
public:
    std::string_view name() const override { return "eigen_ldlt"; }
    void analyze_pattern(const SparseMatrix& A) override { m_solver.analyzePattern(A); }
    bool factorize(const SparseMatrix& A) override
    {
        m_solver.factorize(A);
        // LDLᵀ also factors indefinite matrices; Newton needs positive definite.
        return m_solver.info() == Eigen::Success && m_solver.vectorD().size() > 0 &&
               m_solver.vectorD().minCoeff() > 0;
    }
    VecX solve(const VecX& b) const override { return m_solver.solve(b); }

private:
    Eigen::SimplicialLDLT<SparseMatrix, Eigen::Upper> m_solver;
};

/// Solvers that optional components provide (register_linear_solver).
std::map<std::string, LinearSolverFactory>& registered_solvers()
{
    static std::map<std::string, LinearSolverFactory> solvers;
    return solvers;
}

}  // namespace

double LinearSolver::mean_abs_diagonal(const SparseMatrix& A) const
{
    double sum = 0;
    for (Eigen::Index j = 0; j < A.outerSize(); ++j) sum += std::abs(A.coeff(j, j));
    return sum / static_cast<double>(std::max<Eigen::Index>(1, A.rows()));
}

// The diagonal is the last stored entry of each column of the upper triangle, where present.
void LinearSolver::add_to_diagonal(SparseMatrix& A, double delta)
{
    for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
        const int end = A.outerIndexPtr()[j + 1];
        if (end > A.outerIndexPtr()[j] && A.innerIndexPtr()[end - 1] == j)
            A.valuePtr()[end - 1] += delta;
        else
            A.coeffRef(j, j) += delta;  // rare: inserts and changes the pattern
    }
}

std::vector<std::string> available_linear_solvers() { return {"cholmod", "eigen_ldlt", "pcg", "auto"}; }

std::vector<std::string> registrable_linear_solvers() { return {"petsc"}; }

void register_linear_solver(const std::string& name, LinearSolverFactory factory)
{
    if (name != "petsc") fail("register_linear_solver: '{}' is not a registrable solver name (petsc)", name);
    if (factory)
        registered_solvers()[name] = std::move(factory);
    else
        registered_solvers().erase(name);
}

bool is_direct_solver(std::string_view name) { return name == "cholmod" || name == "eigen_ldlt"; }

std::unique_ptr<LinearSolver> make_linear_solver(std::string_view name)
{
    if (name == "cholmod") return std::make_unique<CholmodSolver>();
    if (name == "eigen_ldlt") return std::make_unique<SimplicialLdltSolver>();
    if (auto found = registered_solvers().find(std::string(name)); found != registered_solvers().end())
        return found->second();
    if (name == "petsc")
        fail("linear solver 'petsc' runs only on the distributed path (sinew run under mpirun, or with "
             "solver.linear_solver = \"petsc\"; docs/distributed.md), in a build with PETSc "
             "(-DSINEW_WITH_PETSC=ON)");
    if (name == "pcg" || name == "auto")
        fail("'{}' is not a direct solver: the minimizer runs it (make_linear_solver makes direct ones)", name);
    fail("unknown linear solver '{}'; available: {}", name, fmt::join(available_linear_solvers(), ", "));
}

}  // namespace sinew::optimization
