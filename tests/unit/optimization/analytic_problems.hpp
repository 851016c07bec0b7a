#pragma once
/// @file
/// Objectives with known minima for testing every descent method × line search × solver.

#include <cmath>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include <sinew/optimization/objective.hpp>

namespace sinew::testing {

/// Upper triangle of a dense symmetric matrix as the sparse layout objectives return.
inline optimization::SparseMatrix upper_sparse(const MatX& A)
{
    // Every upper entry stored (zeros included), as a fixed FEM pattern would be.
    std::vector<Eigen::Triplet<double>> triplets;
    for (Eigen::Index j = 0; j < A.cols(); ++j)
        for (Eigen::Index i = 0; i <= j; ++i) triplets.emplace_back(i, j, A(i, j));
    optimization::SparseMatrix S(A.rows(), A.cols());
    S.setFromTriplets(triplets.begin(), triplets.end());
    return S;
}

/// An objective given by lambdas over dense Hessians (small n).
class LambdaObjective : public optimization::Objective {
public:
    std::function<double(const VecX&)> f;
    std::function<VecX(const VecX&)> df;
    std::function<MatX(const VecX&)> d2f;
    int n = 0;
    VecX minimizer;     ///< the known solution
    VecX start;         ///< the initial guess
    std::string label;
    double scale = -1;  ///< value_scale override when ≥ 0

    int num_variables() const override { return n; }
    double value(const VecX& x) override { return f(x); }
    void gradient(const VecX& x, VecX& g) override { g = df(x); }
    void gradient_hessian(const VecX& x, VecX& g, optimization::SparseMatrix& H) override
    {
        g = df(x);
        H = upper_sparse(d2f(x));
    }
    double value_scale(const VecX& x, double value) override
    {
        return scale >= 0 ? scale : Objective::value_scale(x, value);
    }
};

/// ½xᵀAx − bᵀx with a random SPD A (condition number ~100).
inline LambdaObjective quadratic_problem(int n, unsigned seed)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1, 1);
    MatX Q = MatX::NullaryExpr(n, n, [&] { return u(rng); });
    MatX A = Q * Q.transpose() / n + 0.05 * MatX::Identity(n, n);
    VecX b = VecX::NullaryExpr(n, [&] { return u(rng); });
    LambdaObjective p;
    p.label = "quadratic";
    p.n = n;
    p.f = [A, b](const VecX& x) { return 0.5 * x.dot(A * x) - b.dot(x); };
    p.df = [A, b](const VecX& x) { return VecX(A * x - b); };
    p.d2f = [A](const VecX&) { return A; };
    p.minimizer = A.ldlt().solve(b);
    p.start = VecX::Zero(n);
    return p;
}

/// Extended Rosenbrock Σ 100(x_{2i} − x_{2i−1}²)² + (1 − x_{2i−1})²: minimum at 1, indefinite
/// Hessian away from it (exercises regularization and the gradient fallback).
inline LambdaObjective rosenbrock_problem(int n)
{
    LambdaObjective p;
    p.label = "rosenbrock";
    p.n = n;
    p.f = [](const VecX& x) {
        double s = 0;
        for (Eigen::Index i = 0; i + 1 < x.size(); i += 2)
            s += 100 * std::pow(x[i + 1] - x[i] * x[i], 2) + std::pow(1 - x[i], 2);
        return s;
    };
    p.df = [](const VecX& x) {
        VecX g = VecX::Zero(x.size());
        for (Eigen::Index i = 0; i + 1 < x.size(); i += 2) {
            const double r = x[i + 1] - x[i] * x[i];
            g[i] = -400 * r * x[i] - 2 * (1 - x[i]);
            g[i + 1] = 200 * r;
        }
        return g;
    };
    p.d2f = [](const VecX& x) {
        MatX H = MatX::Zero(x.size(), x.size());
        for (Eigen::Index i = 0; i + 1 < x.size(); i += 2) {
            H(i, i) = 1200 * x[i] * x[i] - 400 * x[i + 1] + 2;
            H(i, i + 1) = H(i + 1, i) = -400 * x[i];
            H(i + 1, i + 1) = 200;
        }
        return H;
    };
    p.minimizer = VecX::Ones(n);
    p.start = VecX::NullaryExpr(n, [](Eigen::Index i) { return i % 2 == 0 ? -1.2 : 1.0; });
    return p;
}

/// Σ (xᵢ − log xᵢ)·wᵢ, +∞ for xᵢ ≤ 0: minimum at 1; full Newton steps leave the domain from
/// a start at 5 (exercises backtracking on +∞).
inline LambdaObjective barrier_problem(int n)
{
    LambdaObjective p;
    p.label = "log_barrier";
    p.n = n;
    auto w = [](Eigen::Index i) { return 1.0 + double(i); };
    p.f = [w](const VecX& x) {
        double s = 0;
        for (Eigen::Index i = 0; i < x.size(); ++i) {
            if (x[i] <= 0) return std::numeric_limits<double>::infinity();
            s += w(i) * (x[i] - std::log(x[i]));
        }
        return s;
    };
    p.df = [w](const VecX& x) {
        return VecX(VecX::NullaryExpr(x.size(), [&](Eigen::Index i) { return w(i) * (1 - 1 / x[i]); }));
    };
    p.d2f = [w](const VecX& x) {
        return MatX(VecX::NullaryExpr(x.size(), [&](Eigen::Index i) { return w(i) / (x[i] * x[i]); })
                        .asDiagonal());
    };
    p.minimizer = VecX::Ones(n);
    p.start = VecX::Constant(n, 5.0);
    return p;
}

/// Σ ½kᵢ(xᵢ − 1)² + (xᵢ − 1)⁴ with its value quantized to multiples of 1e-10 (value_scale
/// 1e4): below that the energy cannot resolve the decrease of a step, as a large gravity
/// potential hides the last digits of an elastic one, while the gradient stays exact.
inline LambdaObjective roundoff_problem(int n)
{
    std::vector<double> k(n);
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> u(0, 1);
    for (int i = 0; i < n; ++i) k[i] = 1 + u(rng);
    LambdaObjective p;
    p.label = "roundoff";
    p.n = n;
    p.scale = 1e4;
    p.f = [k](const VecX& x) {
        double s = 0.537e-10;  // the minimum lies inside a resolution band, not on its edge
        for (Eigen::Index i = 0; i < x.size(); ++i) {
            const double r = x[i] - 1;
            s += 0.5 * k[i] * r * r + r * r * r * r;
        }
        const double resolution = 1e-10;
        return resolution * std::ceil(s / resolution);
    };
    p.df = [k](const VecX& x) {
        return VecX(VecX::NullaryExpr(x.size(), [&](Eigen::Index i) {
            const double r = x[i] - 1;
            return k[i] * r + 4 * r * r * r;
        }));
    };
    p.d2f = [k](const VecX& x) {
        return MatX(VecX::NullaryExpr(x.size(), [&](Eigen::Index i) {
                        const double r = x[i] - 1;
                        return k[i] + 12 * r * r;
                    }).asDiagonal());
    };
    p.minimizer = VecX::Ones(n);
    p.start = VecX::Constant(n, 1.5);
    return p;
}

}  // namespace sinew::testing
