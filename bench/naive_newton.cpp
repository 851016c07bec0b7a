#include "naive_newton.hpp"

#include <sinew/fem/element_kinematics.hpp>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace sinew::bench {

NaiveNewton::NaiveNewton(Body body, VecX q0, VecX v_tilde, double h)
    : m_body(std::move(body)), m_q0(std::move(q0)), m_v_tilde(std::move(v_tilde)), m_h(h)
{
    const fem::RestShape rest = fem::rest_shape(m_body.X, m_body.T);
    m_Dm_inv = rest.Dm_inv;
    m_volume = rest.volume;
    m_vertex_mass = VecX::Zero(m_body.X.rows());
    for (Eigen::Index e = 0; e < m_body.T.rows(); ++e)
        for (int a = 0; a < 4; ++a)
            m_vertex_mass[m_body.T(e, a)] += m_body.density * m_volume[e] / 4;
    m_full_to_free.assign(m_body.fixed.size(), -1);
    for (std::size_t i = 0; i < m_body.fixed.size(); ++i)
        if (!m_body.fixed[i]) {
            m_full_to_free[i] = static_cast<int>(m_free_to_full.size());
            m_free_to_full.push_back(static_cast<int>(i));
        }
}

VecX NaiveNewton::positions(const VecX& v_free) const
{
    // Fixed DOFs have v = 0: they stay at q0.
    VecX x = m_q0;
    for (int k = 0; k < num_free(); ++k) x[m_free_to_full[k]] += m_h * v_free[k];
    return x;
}

double NaiveNewton::energy(const VecX& v_free) const
{
    const VecX x = positions(v_free);
    double kinetic = 0;
    for (int k = 0; k < num_free(); ++k) {
        const int i = m_free_to_full[k];
        const double dv = v_free[k] - m_v_tilde[i];
        kinetic += 0.5 * m_vertex_mass[i / 3] * dv * dv;
    }
    double elastic = 0;
    for (Eigen::Index e = 0; e < m_body.T.rows(); ++e) {
        const Mat3 F = fem::deformation_gradient(x, m_body.T.row(e).transpose(), m_Dm_inv[e]);
        elastic += m_volume[e] * m_body.material->psi(F, m_body.parameters);
    }
    double gravity = 0;
    for (Eigen::Index v = 0; v < m_body.X.rows(); ++v)
        gravity -= m_vertex_mass[v] * m_body.gravity.dot(x.segment<3>(3 * v));
    return kinetic + elastic + gravity;
}

NaiveNewton::Iteration NaiveNewton::iterate(VecX& v_free) const
{
    const int n = num_free();
    const double h = m_h;
    const VecX x = positions(v_free);

    // ∇E = M(v − ṽ) + h∇V, ∇²E = M + h²∇²V.
    VecX g(n);
    std::vector<Eigen::Triplet<double>> triplets;
    triplets.reserve(static_cast<std::size_t>(m_body.T.rows()) * 144 + n);
    for (int k = 0; k < n; ++k) {
        const int i = m_free_to_full[k];
        const double m = m_vertex_mass[i / 3];
        g[k] = m * (v_free[k] - m_v_tilde[i]) - h * m * m_body.gravity[i % 3];
        triplets.emplace_back(k, k, m);
    }
    for (Eigen::Index e = 0; e < m_body.T.rows(); ++e) {
        const Eigen::Vector4i tet = m_body.T.row(e).transpose();
        const Mat3 F = fem::deformation_gradient(x, tet, m_Dm_inv[e]);
        const Mat3 P = m_body.material->P(F, m_body.parameters);
        const Mat9 d2psi = m_body.material->d2psi_dF2(F, m_body.parameters);
        const Eigen::Matrix<double, 9, 12> B = fem::dF_dx(m_Dm_inv[e]);
        const double W = m_volume[e];
        const Vec12 ge = W * B.transpose() * vec(P);
        Mat12 Ke = W * B.transpose() * d2psi * B;
        // The 12×12 eigen-clamp: negative curvature set to zero.
        const Eigen::SelfAdjointEigenSolver<Mat12> eigen(Ke);
        Ke = eigen.eigenvectors() * eigen.eigenvalues().cwiseMax(0.0).asDiagonal() *
             eigen.eigenvectors().transpose();
        for (int a = 0; a < 12; ++a) {
            const int row = m_full_to_free[3 * tet[a / 3] + a % 3];
            if (row < 0) continue;
            g[row] += h * ge[a];
            for (int b = 0; b < 12; ++b) {
                const int column = m_full_to_free[3 * tet[b / 3] + b % 3];
                if (column >= 0) triplets.emplace_back(row, column, h * h * Ke(a, b));
            }
        }
    }
    Eigen::SparseMatrix<double> A(n, n);
    A.setFromTriplets(triplets.begin(), triplets.end());

    Iteration result;
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;
    ldlt.compute(A);
    result.factored = ldlt.info() == Eigen::Success;
    if (!result.factored) return result;
    result.direction = ldlt.solve(-g);

    // Armijo backtracking with c = 10⁻⁴, halving, as in the textbook.
    const double E0 = energy(v_free);
    const double slope = result.direction.dot(g);
    double alpha = 1.0;
    for (int k = 0; k < 30; ++k, alpha *= 0.5) {
        const VecX v_try = v_free + alpha * result.direction;
        if (energy(v_try) <= E0 + 1e-4 * alpha * slope) {
            v_free = v_try;
            result.alpha = alpha;
            return result;
        }
        ++result.backtracks;
    }
    return result;
}

}  // namespace sinew::bench
