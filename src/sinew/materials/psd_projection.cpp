#include <sinew/materials/psd_projection.hpp>

#include <cmath>

#include <Eigen/Eigenvalues>

namespace sinew::materials {

void project_psd(Mat9& H, PsdProjection how)
{
    if (how == PsdProjection::NONE) return;
    const Eigen::SelfAdjointEigenSolver<Mat9> eigen(H);
    Vec9 lambda = eigen.eigenvalues();
    // Eigenvalues come sorted increasingly: nothing to do when the smallest is non-negative,
    // which keeps an already-PSD Hessian exact instead of rebuilding it with round-off.
    if (lambda[0] >= 0.0) return;
    for (int i = 0; i < 9; ++i) {
        if (lambda[i] < 0.0) lambda[i] = (how == PsdProjection::ABS) ? -lambda[i] : 0.0;
    }
    const Mat9& Q = eigen.eigenvectors();
    H.noalias() = Q * lambda.asDiagonal() * Q.transpose();
}

}  // namespace sinew::materials
