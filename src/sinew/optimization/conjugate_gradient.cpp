#include <sinew/optimization/conjugate_gradient.hpp>

#include <cmath>

#include <Eigen/LU>

namespace sinew::optimization {

void symmetric_multiply(const SparseMatrix& A, const VecX& x, VecX& y)
{
    y.setZero(A.rows());
    const int* outer = A.outerIndexPtr();
    const int* inner = A.innerIndexPtr();
    const double* value = A.valuePtr();
    for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
        double column_sum = 0;
        const double xj = x[j];
        for (int p = outer[j]; p < outer[j + 1]; ++p) {
            const int i = inner[p];
            if (i == j) {
                column_sum += value[p] * xj;
            } else {
                y[i] += value[p] * xj;        // upper entry (i, j)
                column_sum += value[p] * x[i];  // its mirror (j, i)
            }
        }
        y[j] += column_sum;
    }
}

CgResult preconditioned_cg(const SparseMatrix& A, const VecX& b,
                           const std::function<void(const VecX& r, VecX& z)>& preconditioner, VecX& x,
                           double relative_tolerance, int max_iterations)
{
    CgResult result;
    const double b_norm = b.norm();
    if (b_norm == 0) {
        x.setZero(b.size());
        result.converged = true;
        return result;
    }
    if (x.size() != b.size()) x.setZero(b.size());
    VecX r(b.size()), z(b.size()), p(b.size()), Ap(b.size());
    symmetric_multiply(A, x, Ap);
    r = b - Ap;
    const double target = relative_tolerance * b_norm;
    double r_norm = r.norm();
    if (r_norm <= target) {
        result.converged = true;
        result.relative_residual = r_norm / b_norm;
        return result;
    }
    preconditioner(r, z);
    p = z;
    double rz = r.dot(z);
    for (int k = 0; k < max_iterations; ++k) {
        symmetric_multiply(A, p, Ap);
        const double curvature = p.dot(Ap);
        if (!(curvature > 0)) {
            result.negative_curvature = true;
            result.iterations = k;
            result.relative_residual = r_norm / b_norm;
            return result;
        }
        const double alpha = rz / curvature;
        x += alpha * p;
        r -= alpha * Ap;
        r_norm = r.norm();
        result.iterations = k + 1;
        if (r_norm <= target) {
            result.converged = true;
            break;
        }
        preconditioner(r, z);
        const double rz_next = r.dot(z);
        p = z + (rz_next / rz) * p;
        rz = rz_next;
    }
    result.relative_residual = r_norm / b_norm;
    return result;
}

BlockJacobi::BlockJacobi(const SparseMatrix& A) : m_size(A.rows())
{
    const Eigen::Index blocks = (m_size + 2) / 3;
    m_inverse.assign(static_cast<std::size_t>(blocks), Mat3::Identity());
    for (Eigen::Index b = 0; b < blocks; ++b) {
        const Eigen::Index first = 3 * b;
        const int size = static_cast<int>(std::min<Eigen::Index>(3, m_size - first));
        Mat3 block = Mat3::Identity();
        for (int c = 0; c < size; ++c) {
            const Eigen::Index j = first + c;
            for (int p = A.outerIndexPtr()[j]; p < A.outerIndexPtr()[j + 1]; ++p) {
                const Eigen::Index i = A.innerIndexPtr()[p];
                if (i < first) continue;
                block(i - first, c) = block(c, i - first) = A.valuePtr()[p];
            }
        }
        Mat3 inverse = Mat3::Identity();
        if (size == 3) {
            inverse = block.inverse();
        } else {
            inverse.topLeftCorner(size, size) = block.topLeftCorner(size, size).inverse();
        }
        if (!inverse.allFinite()) {  // a singular block: fall back to the diagonal
            inverse = Mat3::Identity();
            for (int c = 0; c < size; ++c) inverse(c, c) = block(c, c) != 0 ? 1 / block(c, c) : 1;
        }
        m_inverse[static_cast<std::size_t>(b)] = inverse;
    }
}

void BlockJacobi::apply(const VecX& r, VecX& z) const
{
    z.resize(m_size);
    const Eigen::Index full = m_size / 3;
    for (Eigen::Index b = 0; b < full; ++b) z.segment<3>(3 * b) = m_inverse[b] * r.segment<3>(3 * b);
    for (Eigen::Index i = 3 * full; i < m_size; ++i) z[i] = m_inverse[full](i - 3 * full, i - 3 * full) * r[i];
}

}  // namespace sinew::optimization
