#include "support/finite_difference.hpp"

#include <random>
#include <sstream>

#include <Eigen/Dense>

namespace sinew::testing {

VecX fd_gradient(const std::function<double(const VecX&)>& f, const VecX& x, double h)
{
    VecX g(x.size());
    VecX xp = x;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
        const double xi = x[i];
        xp[i] = xi + h;
        const double fp = f(xp);
        xp[i] = xi - h;
        const double fm = f(xp);
        xp[i] = xi;
        g[i] = (fp - fm) / (2 * h);
    }
    return g;
}

MatX fd_jacobian(const std::function<VecX(const VecX&)>& g, const VecX& x, double h)
{
    const VecX g0 = g(x);
    MatX J(g0.size(), x.size());
    VecX xp = x;
    for (Eigen::Index i = 0; i < x.size(); ++i) {
        const double xi = x[i];
        xp[i] = xi + h;
        const VecX gp = g(xp);
        xp[i] = xi - h;
        const VecX gm = g(xp);
        xp[i] = xi;
        J.col(i) = (gp - gm) / (2 * h);
    }
    return J;
}

double relative_error(const MatX& a, const MatX& b, double floor)
{
    const double scale = std::max({a.norm(), b.norm(), floor});
    return (a - b).norm() / scale;
}

Mat3 random_deformation_gradient(unsigned seed, double strain, bool near_inverted)
{
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> uniform(-1.0, 1.0);
    Mat3 A;
    for (int i = 0; i < 9; ++i) A.data()[i] = uniform(rng);
    const Mat3 R = Eigen::Quaterniond(Eigen::Vector4d::NullaryExpr([&] { return uniform(rng); }))
                       .normalized()
                       .toRotationMatrix();
    Mat3 F = R * (Mat3::Identity() + strain * A);
    if (near_inverted) {
        Eigen::JacobiSVD<Mat3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
        Vec3 sigma = svd.singularValues();
        sigma[2] = (seed % 2 == 0) ? 0.05 : -0.05;
        F = svd.matrixU() * sigma.asDiagonal() * svd.matrixV().transpose();
    }
    return F;
}

std::string describe(const MatX& A)
{
    std::ostringstream out;
    out.precision(17);
    out << A;
    return out.str();
}

}  // namespace sinew::testing
