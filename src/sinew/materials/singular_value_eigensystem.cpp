#include <sinew/materials/singular_value_eigensystem.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace sinew::materials {

namespace {

// vec((u_x v_yᵀ + sign u_y v_xᵀ) / √2): sign −1 for twist_k, +1 for flip_k.
Vec9 pair_mode(const RotationVariantSvd& svd, int k, double sign)
{
    const int x = SINGULAR_VALUE_PAIRS[k][0];
    const int y = SINGULAR_VALUE_PAIRS[k][1];
    const Mat3 Q = (svd.U.col(x) * svd.V.col(y).transpose() +
                    sign * (svd.U.col(y) * svd.V.col(x).transpose())) *
                   (0.5 * std::numbers::sqrt2);
    return Eigen::Map<const Vec9>(Q.data());
}

// vec(Σ_a e[a] u_a v_aᵀ) = vec(U diag(e) Vᵀ): unit norm for a unit e.
Vec9 scaling_mode(const RotationVariantSvd& svd, const Vec3& e)
{
    const Mat3 Q = svd.U * e.asDiagonal() * svd.V.transpose();
    return Eigen::Map<const Vec9>(Q.data());
}

// Sylvester's criterion: a symmetric 3×3 matrix is positive definite iff its leading principal
// minors are positive. Cheaper than the eigensolver, which is then needed only when it fails.
bool positive_definite(const Mat3& A)
{
    if (!(A(0, 0) > 0.0)) return false;
    if (!(A(0, 0) * A(1, 1) - A(0, 1) * A(0, 1) > 0.0)) return false;
    return A.determinant() > 0.0;
}

// max(λ, 0) for CLAMP, |λ| for ABS.
double projected(double lambda, PsdProjection how)
{
    return how == PsdProjection::ABS ? std::abs(lambda) : std::max(lambda, 0.0);
}

}  // namespace

SingularValueSpectrum invariant_spectrum(const Vec3& sigma, const InvariantDerivatives& d)
{
    const Vec3& s = sigma;
    const Vec3 h(s[1] * s[2], s[0] * s[2], s[0] * s[1]);  // ∂J/∂σ
    const Vec3 g = 2.0 * s;                               // ∂I_C/∂σ
    SingularValueSpectrum spectrum;
    Mat3& A = spectrum.scaling;
    A.noalias() = d.psi_II * g * g.transpose();
    A.noalias() += d.psi_IJ * (g * h.transpose() + h * g.transpose());
    A.noalias() += d.psi_JJ * h * h.transpose();
    A.diagonal().array() += 2.0 * d.psi_I;
    for (int k = 0; k < 3; ++k) {
        const int x = SINGULAR_VALUE_PAIRS[k][0];
        const int y = SINGULAR_VALUE_PAIRS[k][1];
        // ∂²J/∂σ_x∂σ_y = σ_k.
        A(x, y) += d.psi_J * s[k];
        A(y, x) += d.psi_J * s[k];
        // Ψ_x ± Ψ_y = (σ_x ± σ_y)(2ψ_I ± σ_k ψ_J).
        spectrum.twist[k] = 2.0 * d.psi_I + s[k] * d.psi_J;
        spectrum.flip[k] = 2.0 * d.psi_I - s[k] * d.psi_J;
    }
    return spectrum;
}

SingularValueSpectrum singular_value_spectrum(const Vec3& sigma, const Vec3& dpsi_dsigma,
                                              const Mat3& d2psi_dsigma2)
{
    const Vec3& g = dpsi_dsigma;
    const Mat3& A = d2psi_dsigma2;
    SingularValueSpectrum spectrum;
    spectrum.scaling = A;
    for (int k = 0; k < 3; ++k) {
        const int x = SINGULAR_VALUE_PAIRS[k][0];
        const int y = SINGULAR_VALUE_PAIRS[k][1];
        const double width = DIVIDED_DIFFERENCE_WIDTH * (std::abs(sigma[x]) + std::abs(sigma[y]));
        const double mean_diagonal = 0.5 * (A(x, x) + A(y, y));
        const double difference = sigma[x] - sigma[y];
        spectrum.flip[k] =
            std::abs(difference) > width ? (g[x] - g[y]) / difference : mean_diagonal - A(x, y);
        const double sum = sigma[x] + sigma[y];
        spectrum.twist[k] = std::abs(sum) > width ? (g[x] + g[y]) / sum : mean_diagonal + A(x, y);
    }
    return spectrum;
}

HessianEigensystem hessian_eigensystem(const RotationVariantSvd& svd,
                                       const SingularValueSpectrum& spectrum)
{
    HessianEigensystem result;
    const Eigen::SelfAdjointEigenSolver<Mat3> scaling(spectrum.scaling);
    for (int i = 0; i < 3; ++i) {
        result.eigenvalues[i] = scaling.eigenvalues()[i];
        result.eigenvectors.col(i) = scaling_mode(svd, scaling.eigenvectors().col(i));
        result.eigenvalues[3 + i] = spectrum.twist[i];
        result.eigenvectors.col(3 + i) = pair_mode(svd, i, -1.0);
        result.eigenvalues[6 + i] = spectrum.flip[i];
        result.eigenvectors.col(6 + i) = pair_mode(svd, i, +1.0);
    }
    return result;
}

void project_psd(const RotationVariantSvd& svd, const SingularValueSpectrum& spectrum, Mat9& H,
                 PsdProjection how)
{
    if (how == PsdProjection::NONE) return;
    const bool pairs_psd = spectrum.twist.minCoeff() >= 0.0 && spectrum.flip.minCoeff() >= 0.0;
    const bool scaling_pd = positive_definite(spectrum.scaling);
    if (pairs_psd && scaling_pd) return;
    // The scaling modes together contribute D f(A) Dᵀ, D = [vec(u_a v_aᵀ)] (9×3), f applied to
    // the eigenvalues of A = ∂²Ψ/∂σ²: the 3×3 eigensolver is needed only when A is not PD.
    Mat3 f_A = spectrum.scaling;
    if (!scaling_pd) {
        const Eigen::SelfAdjointEigenSolver<Mat3> scaling(spectrum.scaling);
        const Vec3& alpha = scaling.eigenvalues();
        if (alpha.minCoeff() < 0.0) {
            const Vec3 f_alpha = alpha.unaryExpr([how](double a) { return projected(a, how); });
            f_A.noalias() =
                scaling.eigenvectors() * f_alpha.asDiagonal() * scaling.eigenvectors().transpose();
        } else if (pairs_psd) {
            return;
        }
    }
    // Rebuilt from the modes rather than corrected in place (H − Σ_{λ<0} λ q qᵀ): a dropped
    // mode can be much larger than what remains (corotated near σ_x + σ_y = 0, the barrier
    // Neo-Hookeans near J = 0), and subtracting it would cost accuracy relative to the result.
    Eigen::Matrix<double, 9, 3> D;
    for (int a = 0; a < 3; ++a) {
        const Mat3 D_a = svd.U.col(a) * svd.V.col(a).transpose();
        D.col(a) = Eigen::Map<const Vec9>(D_a.data());
    }
    H.noalias() = D * f_A * D.transpose();
    for (int k = 0; k < 3; ++k) {
        const double twist = projected(spectrum.twist[k], how);
        const double flip = projected(spectrum.flip[k], how);
        if (twist > 0.0) {
            const Vec9 q = pair_mode(svd, k, -1.0);
            H.noalias() += twist * q * q.transpose();
        }
        if (flip > 0.0) {
            const Vec9 q = pair_mode(svd, k, +1.0);
            H.noalias() += flip * q * q.transpose();
        }
    }
    // Exactly symmetric, whatever the rounding of the products above.
    for (int j = 1; j < 9; ++j) {
        for (int i = 0; i < j; ++i) H(i, j) = H(j, i);
    }
}

}  // namespace sinew::materials
