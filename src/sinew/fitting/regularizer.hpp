#pragma once
/// @file
/// The smoothness term of per-element fits (docs/fitting.md): least-squares residuals, linear
/// in θ = log E, over the face-adjacent pairs of tets that carry parameters of their own,
///
///     r_ab = √β · w_ab · (θ_a − θ_b),   w_ab² = (L²/V) · A_ab / d_ab,
///
/// (A_ab the shared face's area, d_ab the distance of the two centroids, V the volume of the
/// tets with their own parameter, L the mesh's bounding-box diagonal), so that ½‖r‖² is the
/// two-point-flux discretization of (β/2) ⟨|L ∇θ|²⟩, the volume mean: the same β means the same
/// smoothness on a finer mesh. A weak prior adds r_e = √(α V_e/V) · (θ_e − θ0_e) per such tet,
/// (α/2) ⟨(θ − θ0)²⟩. Both vanish for θ = θ0 constant; the Laplacian part vanishes for any
/// constant θ.
///
///     Regularizer R(mesh, parameter_of_element, p, theta0, beta, alpha);
///     VecX r = R.residuals(theta);        // appended to the data residuals
///     const auto& J = R.jacobian();       // constant (r is linear in θ)

#include <vector>

#include <Eigen/SparseCore>

#include <sinew/mesh/tet_mesh.hpp>

namespace sinew::fitting {

class Regularizer {
public:
    /// A smoothness residual's pair: parameters a, b and w_ab.
    struct Pair {
        int a = 0;
        int b = 0;
        double weight = 0;
    };

    /// @param mesh  the rest mesh (face adjacency, areas, centroids, volumes)
    /// @param parameter_of_element  #T: the parameter a tet has on its own, or −1 (a tet that
    ///        shares its parameter with others, or is not fitted); each parameter at most once
    /// @param num_parameters  p, the length of θ
    /// @param theta0  p values the prior pulls toward
    /// @param smoothness  β ≥ 0;  @param prior  α ≥ 0
    /// Throws Error for β or α negative or not finite, or an index out of range.
    Regularizer(const mesh::TetMesh& mesh, const std::vector<int>& parameter_of_element, int num_parameters,
                const VecX& theta0, double smoothness, double prior);

    int num_residuals() const { return static_cast<int>(m_jacobian.rows()); }
    /// The residuals at θ (p values): the smoothness pairs, then the prior's.
    VecX residuals(const VecX& theta) const;
    /// ∂r/∂θ, num_residuals() × p.
    const Eigen::SparseMatrix<double>& jacobian() const { return m_jacobian; }
    const std::vector<Pair>& pairs() const { return m_pairs; }

private:
    std::vector<Pair> m_pairs;
    Eigen::SparseMatrix<double> m_jacobian;
    VecX m_offset;  ///< r = J θ − offset
};

}  // namespace sinew::fitting
