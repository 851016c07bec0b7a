#pragma once
/// @file
/// Isotropic invariants of F and their derivatives, in the vec(F) column-major convention of
/// docs/conventions.md (H(i + 3j, k + 3l) = ∂²(·)/∂F_ij ∂F_kl), and the chain rule that turns
/// the derivatives of ψ(I_C, J) into P and ∂²ψ/∂F².
///
/// With f = vec(F) and g = vec(∂J/∂F) (as in Smith, de Goes, Kim 2018, "Stable Neo-Hookean
/// Flesh Simulation", ACM TOG 37(2)):
///     I_C = tr(FᵀF) = ‖F‖²_F,  ∂I_C/∂F = 2F,       ∂²I_C/∂F² = 2 I₉
///     J   = det F,              ∂J/∂F  = cof(F),    ∂²J/∂F²   = the block matrix below.
/// All functions are inline and allocation-free: they run inside the per-element loops.

#include <Eigen/Geometry>

#include <sinew/common/types.hpp>

namespace sinew::materials {

/// I_C = tr(FᵀF) = ‖F‖²_F, the first invariant of the right Cauchy–Green tensor C = FᵀF.
inline double invariant_I_C(const Mat3& F) { return F.squaredNorm(); }

/// ∂J/∂F = cof(F) = J F⁻ᵀ, column by column: (f₁ × f₂, f₂ × f₀, f₀ × f₁) for the columns
/// f₀, f₁, f₂ of F. Well defined for singular F. J = f₀ · (f₁ × f₂) = F : cof(F) / 3.
inline Mat3 cofactor(const Mat3& F)
{
    Mat3 G;
    G.col(0) = F.col(1).cross(F.col(2));
    G.col(1) = F.col(2).cross(F.col(0));
    G.col(2) = F.col(0).cross(F.col(1));
    return G;
}

/// The matrix [a]× with [a]× b = a × b.
inline Mat3 cross_matrix(const Vec3& a)
{
    Mat3 A;
    A << 0.0, -a[2], a[1],
         a[2], 0.0, -a[0],
         -a[1], a[0], 0.0;
    return A;
}

/// ∂²J/∂F² (9×9, vec convention). Block (j, l) of 3×3 blocks is ∂ cof(F).col(j) / ∂ F.col(l),
/// so with f_j the columns of F (Smith, de Goes, Kim 2018, who write [f]× as f̂):
///     [    0    −[f₂]×   [f₁]× ]
///     [  [f₂]×    0     −[f₀]× ]
///     [ −[f₁]×  [f₀]×     0    ]
/// Symmetric, linear in F, zero diagonal.
inline Mat9 d2J_dF2(const Mat3& F)
{
    const Mat3 f0 = cross_matrix(F.col(0));
    const Mat3 f1 = cross_matrix(F.col(1));
    const Mat3 f2 = cross_matrix(F.col(2));
    Mat9 H = Mat9::Zero();
    H.block<3, 3>(0, 3) = -f2;
    H.block<3, 3>(0, 6) = f1;
    H.block<3, 3>(3, 0) = f2;
    H.block<3, 3>(3, 6) = -f0;
    H.block<3, 3>(6, 0) = -f1;
    H.block<3, 3>(6, 3) = f0;
    return H;
}

/// Derivatives of an energy density ψ(I_C, J) with respect to its two invariants.
struct InvariantDerivatives {
    double psi_I = 0.0;    ///< ∂ψ/∂I_C
    double psi_J = 0.0;    ///< ∂ψ/∂J
    double psi_II = 0.0;   ///< ∂²ψ/∂I_C²
    double psi_IJ = 0.0;   ///< ∂²ψ/∂I_C ∂J
    double psi_JJ = 0.0;   ///< ∂²ψ/∂J²
};

/// Chain rule over (I_C, J):
///     P = 2 ψ_I F + ψ_J cof(F)
///     ∂²ψ/∂F² = 2 ψ_I I₉ + 4 ψ_II f fᵀ + 2 ψ_IJ (f gᵀ + g fᵀ) + ψ_JJ g gᵀ + ψ_J ∂²J/∂F²
/// with f = vec(F), g = vec(cof F).
/// @param F  deformation gradient
/// @param G  cof(F) (as returned by cofactor(F))
/// @param d  ∂ψ/∂(I_C, J) and second derivatives at F
/// @param P  out (if non-null): first Piola–Kirchhoff stress
/// @param H  out (if non-null): ∂²ψ/∂F²
inline void invariant_chain_rule(const Mat3& F, const Mat3& G, const InvariantDerivatives& d,
                                 Mat3* P, Mat9* H)
{
    if (P != nullptr) *P = 2.0 * d.psi_I * F + d.psi_J * G;
    if (H != nullptr) {
        const Eigen::Map<const Vec9> f(F.data());
        const Eigen::Map<const Vec9> g(G.data());
        *H = d.psi_J * d2J_dF2(F);
        H->diagonal().array() += 2.0 * d.psi_I;
        H->noalias() += (4.0 * d.psi_II) * f * f.transpose();
        H->noalias() += (2.0 * d.psi_IJ) * (f * g.transpose() + g * f.transpose());
        H->noalias() += d.psi_JJ * g * g.transpose();
    }
}

}  // namespace sinew::materials
