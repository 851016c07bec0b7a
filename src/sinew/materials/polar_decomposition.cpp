#include <sinew/materials/polar_decomposition.hpp>

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <Eigen/SVD>

namespace sinew::materials {

RotationVariantSvd rotation_variant_svd(const Mat3& F)
{
    const Eigen::JacobiSVD<Mat3> svd(F, Eigen::ComputeFullU | Eigen::ComputeFullV);
    RotationVariantSvd result{svd.matrixU(), svd.singularValues(), svd.matrixV()};
    // Reflections move to the smallest singular value (Irving et al. 2004): flipping
    // a column of U or of V flips the sign of det and of σ₂ together, so F is unchanged.
    if (result.U.determinant() < 0.0) {
        result.U.col(2) *= -1.0;
        result.sigma[2] *= -1.0;
    }
    if (result.V.determinant() < 0.0) {
        result.V.col(2) *= -1.0;
        result.sigma[2] *= -1.0;
    }
    return result;
}

Mat9 polar_rotation_derivative(const RotationVariantSvd& svd)
{
    const Mat3& U = svd.U;
    const Mat3& V = svd.V;
    const Vec3& sigma = svd.sigma;
    constexpr int pairs[3][2] = {{1, 2}, {0, 2}, {0, 1}};
    Mat9 dR_dF = Mat9::Zero();
    for (const auto& pair : pairs) {
        const int x = pair[0];
        const int y = pair[1];
        // T here is √2 T_xy: the 1/2 of vec(T_xy) vec(T_xy)ᵀ cancels the 2 of the eigenvalue.
        const Mat3 T = U.col(x) * V.col(y).transpose() - U.col(y) * V.col(x).transpose();
        const Eigen::Map<const Vec9> t(T.data());
        const double sigma_sum = std::max(sigma[x] + sigma[y], MIN_SINGULAR_VALUE_SUM);
        dR_dF.noalias() += (1.0 / sigma_sum) * t * t.transpose();
    }
    return dR_dF;
}

}  // namespace sinew::materials
